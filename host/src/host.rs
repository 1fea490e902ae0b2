//! The services the executive hands every plugin at construction.
//!
//! A `tracing` event emitted inside a `.so` is lost (each cdylib carries its own
//! tracing-core), so plugins log through [`HostServices::log`]; this host re-emits each line
//! through the executive's `tracing`, at the plugin's level, with the plugin id in the
//! `plugin` field and target `seahelm::plugin`.

use abi_stable::std_types::RStr;
use seahelm_plugin_api::{HostServices, LogLevel};

/// The services passed to every plugin this executive constructs.
pub fn host_services() -> HostServices {
    HostServices { log: log_line }
}

/// Called by plugins, from the thread that called into them. `tracing` checks the level
/// before formatting, so a disabled level costs a branch. Never unwinds: a panic in a
/// subscriber is caught here, because unwinding out of an `extern "C"` function aborts.
extern "C" fn log_line(level: LogLevel, plugin_id: RStr<'_>, message: RStr<'_>) {
    let (plugin, message) = (plugin_id.as_str(), message.as_str());
    let _ = std::panic::catch_unwind(|| match level {
        LogLevel::Error => tracing::error!(target: "seahelm::plugin", plugin, "{message}"),
        LogLevel::Warn => tracing::warn!(target: "seahelm::plugin", plugin, "{message}"),
        LogLevel::Info => tracing::info!(target: "seahelm::plugin", plugin, "{message}"),
        LogLevel::Debug => tracing::debug!(target: "seahelm::plugin", plugin, "{message}"),
        LogLevel::Trace => tracing::trace!(target: "seahelm::plugin", plugin, "{message}"),
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    #[derive(Clone, Default)]
    struct Capture(Arc<Mutex<Vec<u8>>>);

    impl std::io::Write for Capture {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(buf);
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_plugin_log_line_reaches_tracing_with_its_id_and_level() {
        let cap = Capture::default();
        let writer = cap.clone();
        let subscriber = tracing_subscriber::fmt()
            .with_max_level(tracing::Level::INFO)
            .with_ansi(false)
            .with_writer(move || writer.clone())
            .finish();
        let host = host_services();
        tracing::subscriber::with_default(subscriber, || {
            (host.log)(
                LogLevel::Warn,
                RStr::from_str("vendor.guidance.x"),
                RStr::from_str("integrator saturated"),
            );
            (host.log)(
                LogLevel::Debug,
                RStr::from_str("vendor.guidance.x"),
                RStr::from_str("filtered out"),
            );
        });
        let text = String::from_utf8(cap.0.lock().unwrap().clone()).unwrap();
        assert!(text.contains("WARN"), "{text}");
        assert!(text.contains("plugin=\"vendor.guidance.x\""), "{text}");
        assert!(text.contains("integrator saturated"), "{text}");
        assert!(!text.contains("filtered out"), "{text}");
    }
}
