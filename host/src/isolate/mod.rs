//! Out-of-process plugins: a slot's plugin runs in a host process of its own, so that a
//! crash, a hang or a runaway of a third party's code is a fault of that slot and never takes
//! the executive down (docs/PLUGIN_API.md, "Isolation").
//!
//! - [`shm`]: the page shared with the host and the futex wake-ups (no serialisation);
//! - [`proxy`]: the executive's side, implementing the plugin API's `*Ffi` traits, so that an
//!   isolated instance is the same box as an in-process one;
//! - [`serve`]: the host process (`seahelm __plugin-host ...`);
//! - [`sandbox`]: the restrictions the host takes on before any of the plugin's code runs;
//! - [`logpipe`]: the plugin's log lines back to the executive;
//! - [`catalogue`]: a third-party file's catalogue read in a sandboxed child, for listing;
//! - [`status`]: why a host is gone, read by the checked wrapper as a typed fault;
//! - [`witness`]: what the executive establishes about the host's sandbox, from evidence the
//!   plugin cannot forge.

pub mod catalogue;
pub mod logpipe;
pub mod proxy;
pub mod sandbox;
pub mod serve;
pub mod shm;
pub mod status;
pub mod witness;

pub use proxy::{Isolated, SUBCOMMAND};
pub use status::{signal_name, HostStatus, TimeWatch, OVERRUN_FACTOR};

use std::path::{Path, PathBuf};
use std::time::Duration;

pub use seahelm_common::plugin_slot::Isolation;

/// The time budget every plugin call declares by contract: p99 ≤ 50 µs
/// (docs/PLUGIN_API.md, "Time budget").
pub const CALL_TIME_BUDGET: Duration = Duration::from_micros(50);

/// The deadline of one isolated call: max(100 × budget, 200 ms). Generous on purpose: the
/// deadline catches hangs and runaways, not slowness (tick time is watched for that), and a
/// host process can wait tens of milliseconds for a core on a loaded machine; a deadline
/// missed by a healthy plugin would make a lockstep run depend on the machine's load. The
/// fallback answers the same tick's call, two 10 Hz periods late at worst.
pub fn call_deadline(budget: Duration) -> Duration {
    (budget * 100).max(Duration::from_millis(200))
}

/// The executable that serves isolated plugins: the running `seahelm`, or, for a program
/// that embeds the host (a test, a tool), the `seahelm` beside it or one folder up (cargo
/// puts test executables in `target/<profile>/deps`).
pub fn host_program() -> Result<PathBuf, String> {
    let exe =
        std::env::current_exe().map_err(|e| format!("cannot find the running executable: {e}"))?;
    if exe.file_name().is_some_and(|n| n == "seahelm") {
        return Ok(exe);
    }
    let dir = exe.parent().unwrap_or(Path::new("."));
    [dir.join("seahelm"), dir.join("../seahelm")]
        .into_iter()
        .find(|p| p.is_file())
        .ok_or_else(|| {
            format!(
                "cannot find the `seahelm` executable beside {} to host an isolated plugin",
                exe.display()
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_deadline_is_a_hundred_budgets_with_a_200_ms_floor() {
        assert_eq!(call_deadline(CALL_TIME_BUDGET), Duration::from_millis(200));
        assert_eq!(
            call_deadline(Duration::from_millis(3)),
            Duration::from_millis(300)
        );
    }
}
