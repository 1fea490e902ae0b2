//! The plugin conformance suite (docs/CONFORMANCE.md): `seahelm conformance FILE`
//! and the same suite as a library call for a plugin author's `cargo test`:
//!
//! ```no_run
//! use seahelm_conformance::{run_suite, Options};
//! let report = run_suite("target/debug/libacme_guidance.so".as_ref(), &Options::default());
//! assert!(report.passed(), "{}", report.to_text());
//! ```
//!
//! Every plugin of the file is exercised in a child process (the `seahelm` executable,
//! re-run with a hidden subcommand), so that a segfault, an abort or a hang is a reported
//! failure and never ends the suite. [`CHECKS`] lists every check, in the order they run.

pub mod checks;
pub mod child;
pub mod describe;
pub mod probe;
pub mod report;
mod runner;
pub mod signals;
pub mod subject;
pub mod syscalls;

pub use report::{CheckResult, Outcome, PluginReport, Report, Verdict};
pub use runner::{locate_seahelm, run_suite};

use checks::{allocation, avoidance, common, effector, guidance, regulator};
use child::Ctx;
use seahelm_plugin_api::{PluginKind, PluginRole};
use std::path::PathBuf;
use std::time::Duration;
use subject::{
    AllocatorSubject, AvoidanceSubject, EffectorSubject, GuidanceSubject, RegulatorSubject,
};

/// How to run the suite.
#[derive(Debug, Clone)]
pub struct Options {
    /// Only this plugin id of the file (default: every plugin in it).
    pub plugin: Option<String>,
    /// 1..=10: sweep sizes are 50 × strictness calls, robustness checks run from 3, the time
    /// budget runs from 2: an overrun of more than 10× fails there, a smaller one fails
    /// (rather than warns) from 5.
    pub strictness: u8,
    /// Seed of every random input; `None` picks one (and the report prints it).
    pub seed: Option<u64>,
    /// A child that has not finished its checks after this long is killed and reported.
    pub timeout: Duration,
    /// The `seahelm` executable that runs the children (default: see [`locate_seahelm`]).
    pub seahelm: Option<PathBuf>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            plugin: None,
            strictness: DEFAULT_STRICTNESS,
            seed: None,
            timeout: Duration::from_secs(60),
            seahelm: None,
        }
    }
}

pub const DEFAULT_STRICTNESS: u8 = 5;

/// Which plugins a check applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Applies {
    /// The file as a whole.
    File,
    /// Every plugin.
    All,
    Kind(PluginKind),
    Role(PluginRole),
}

/// A check's function: `&Ctx` in, its result out.
pub type CheckFn = fn(&Ctx) -> CheckResult;

/// How a check runs. A check is listed with its function, so that it cannot be listed
/// without running.
#[derive(Debug, Clone, Copy)]
pub enum Run {
    /// In the parent, from the catalogue or from how the children ended.
    Parent,
    /// In a child, the same check for every plugin kind (generic over the kind's subject).
    EveryKind(PerKind),
    /// In a child, a check of one kind's behaviour (the kind of its [`Applies`]).
    Own(CheckFn),
}

/// One function per plugin kind.
#[derive(Debug, Clone, Copy)]
pub struct PerKind {
    pub guidance: CheckFn,
    pub regulator: CheckFn,
    pub avoidance: CheckFn,
    pub allocation: CheckFn,
    pub effector: CheckFn,
}

impl PerKind {
    pub fn get(&self, kind: PluginKind) -> CheckFn {
        match kind {
            PluginKind::Guidance => self.guidance,
            PluginKind::Regulator => self.regulator,
            PluginKind::Avoidance => self.avoidance,
            PluginKind::Allocation => self.allocation,
            PluginKind::Effector => self.effector,
        }
    }
}

/// [`Run::EveryKind`] of a check generic over the subject.
macro_rules! every_kind {
    ($($f:ident)::+) => {
        Run::EveryKind(PerKind {
            guidance: $($f)::+::<GuidanceSubject>,
            regulator: $($f)::+::<RegulatorSubject>,
            avoidance: $($f)::+::<AvoidanceSubject>,
            allocation: $($f)::+::<AllocatorSubject>,
            effector: $($f)::+::<EffectorSubject>,
        })
    };
}

/// One check of the suite.
#[derive(Debug, Clone, Copy)]
pub struct CheckSpec {
    pub name: &'static str,
    pub applies: Applies,
    /// The lowest strictness it runs at.
    pub min_strictness: u8,
    /// What passing proves, in one line (docs/CONFORMANCE.md says more).
    pub proves: &'static str,
    /// Where and by what it runs.
    pub run: Run,
}

const fn check(
    name: &'static str,
    applies: Applies,
    min_strictness: u8,
    proves: &'static str,
    run: Run,
) -> CheckSpec {
    CheckSpec {
        name,
        applies,
        min_strictness,
        proves,
        run,
    }
}

const fn parent(name: &'static str, applies: Applies, proves: &'static str) -> CheckSpec {
    CheckSpec {
        name,
        applies,
        min_strictness: 1,
        proves,
        run: Run::Parent,
    }
}

/// The checks a link plugin (the sixth kind) is given, besides the file's. A link's behaviour
/// needs a vehicle at its other end, which the suite does not have: it is judged by flying a
/// mission through the link in lockstep (docs/PLUGIN_API.md, "Links").
pub const LINK_CHECKS: &[&str] = &["self_description"];

/// Every check, in the order it runs and is reported.
pub const CHECKS: &[CheckSpec] = &[
    parent("abi", Applies::File, "the file loads and its root module passes the ABI layout check for its API version"),
    parent("unique_ids", Applies::File, "no id exported twice by the file, and none clashing with a plugin installed beside the executable (the standard catalogue)"),
    parent("self_description", Applies::All, "id syntax, semantic version, a valid draft-07 parameter schema whose defaults satisfy it"),
    check("constructs_with_defaults", Applies::All, 1, "the plugin constructs from `{}`", every_kind!(common::constructs_with_defaults)),
    check("survives_isolation", Applies::All, 1, "constructed and swept in a sandboxed plugin host process, as a third party's plugin flies: no crash, no forbidden system call, outputs bit-identical to in-process", every_kind!(common::survives_isolation)),
    check("no_tick_syscalls", Applies::All, 1, "no write (stdout and stderr included), file, socket, sleep, blocking lock or spawn in tick-path calls", every_kind!(common::no_tick_syscalls)),
    check("time_budget", Applies::All, 2, "p99 of the tick-path call ≤ 50 µs; over 10× fails at every strictness from 2, otherwise advisory below strictness 5", every_kind!(common::time_budget)),
    check("rejects_invalid_parameters", Applies::All, 3, "out-of-range, wrong-type and unknown parameters are rejected with an error naming them", every_kind!(common::rejects_invalid_parameters)),
    check("deterministic", Applies::All, 3, "the same inputs after reset(), and on a fresh instance, give bit-identical outputs", every_kind!(common::deterministic)),
    check("finite_outputs", Applies::All, 1, "finite inputs give finite outputs over a seeded random sweep", every_kind!(common::finite_outputs)),
    check("non_finite_inputs", Applies::All, 3, "a NaN or ±inf input gives an error or a finite output, and the next valid call is finite", every_kind!(common::non_finite_inputs)),
    check("no_tick_allocation", Applies::All, 3, "no heap allocation or free in steady-state tick-path calls", every_kind!(common::no_tick_allocation)),
    check("guidance_heading_along_track", Applies::Role(PluginRole::GuidanceHorizontal), 1, "a vehicle on the track is given a course along it", Run::Own(guidance::heading_along_track)),
    check("guidance_range_to_go_falls", Applies::Role(PluginRole::GuidanceHorizontal), 1, "moving towards D the range to go falls, and equals ‖p_D − p̂‖ (3)", Run::Own(guidance::range_to_go_falls)),
    check("guidance_respects_limits", Applies::Kind(PluginKind::Guidance), 1, "pitch and heave demands stay within the behaviour's limits", Run::Own(guidance::respects_limits)),
    check("guidance_writes_own_plane", Applies::Kind(PluginKind::Guidance), 1, "a mode sets only the DOFs of its plane", Run::Own(guidance::writes_own_plane)),
    check("regulator_zero_error_zero_effort", Applies::Kind(PluginKind::Regulator), 1, "zero error with a zero integral gives zero effort", Run::Own(regulator::zero_error_zero_effort)),
    check("regulator_sign", Applies::Kind(PluginKind::Regulator), 1, "effort has the sign of the error on each DOF; inactive DOFs give 0; yaw error wrapped", Run::Own(regulator::sign)),
    check("regulator_integral_bounded", Applies::Kind(PluginKind::Regulator), 1, "under a sustained error the output settles (anti-windup)", Run::Own(regulator::integral_bounded)),
    check("avoidance_never_less_safe", Applies::Kind(PluginKind::Avoidance), 1, "the reactive output is never deeper, nor with a smaller minimum altitude", Run::Own(avoidance::never_less_safe)),
    check("avoidance_proposes_only_when_asked", Applies::Kind(PluginKind::Avoidance), 1, "deliberative: reactive pass unchanged, paths valid; reactive: never proposes", Run::Own(avoidance::proposes_only_when_asked)),
    check("allocation_feasible_reproduced", Applies::Kind(PluginKind::Allocation), 1, "a feasible demand on the AH-1 is reproduced within 1e-4 relative", Run::Own(allocation::feasible_reproduced)),
    check("allocation_infeasible_bounded", Applies::Kind(PluginKind::Allocation), 1, "an infeasible demand gives forces within bounds, flagged saturated", Run::Own(allocation::infeasible_bounded)),
    check("allocation_unavailable_zero", Applies::Kind(PluginKind::Allocation), 1, "an unavailable effector gets exactly 0; a DOF left without effectors is reported lost", Run::Own(allocation::unavailable_zero)),
    check("allocation_dof_selection", Applies::Kind(PluginKind::Allocation), 1, "unselected DOFs are ignored, selected ones reproduced (22)", Run::Own(allocation::dof_selection)),
    check("effector_inverse_roundtrip", Applies::Kind(PluginKind::Effector), 1, "h(h⁻¹(f)) = f across the force range (16)", Run::Own(effector::inverse_roundtrip)),
    check("effector_bounds", Applies::Kind(PluginKind::Effector), 1, "h over the input bounds stays in [h(u_min), h(u_max)], h⁻¹ of that range within the bounds", Run::Own(effector::bounds)),
    parent("no_panic", Applies::All, "no call panicked (a panic caught by the export layer is still a failure)"),
    parent("no_crash", Applies::All, "the child process was never killed by a signal nor timed out"),
];

impl CheckSpec {
    /// Run by the parent rather than inside a child.
    pub fn parent_side(&self) -> bool {
        matches!(self.run, Run::Parent)
    }

    /// Whether this check concerns a plugin of `role`.
    pub fn applies_to(&self, role: PluginRole) -> bool {
        match self.applies {
            Applies::File => false,
            Applies::All => true,
            Applies::Kind(k) => role.kind() == k,
            Applies::Role(r) => role == r,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_names_are_unique_snake_case_and_documented() {
        let doc = include_str!("../../docs/CONFORMANCE.md");
        for (i, c) in CHECKS.iter().enumerate() {
            assert!(
                CHECKS[..i].iter().all(|o| o.name != c.name),
                "duplicate {}",
                c.name
            );
            assert!(
                c.name.bytes().all(|b| b.is_ascii_lowercase() || b == b'_'),
                "{}",
                c.name
            );
            assert!(
                doc.contains(&format!("`{}`", c.name)),
                "docs/CONFORMANCE.md does not describe `{}`",
                c.name
            );
        }
    }

    #[test]
    fn every_kind_has_its_own_checks_and_the_common_ones() {
        for role in PluginRole::ALL {
            let mine: Vec<&str> = CHECKS
                .iter()
                .filter(|c| c.applies_to(role))
                .map(|c| c.name)
                .collect();
            let prefix = match role.kind() {
                PluginKind::Guidance => "guidance_",
                PluginKind::Regulator => "regulator_",
                PluginKind::Avoidance => "avoidance_",
                PluginKind::Allocation => "allocation_",
                PluginKind::Effector => "effector_",
            };
            assert!(
                mine.iter().any(|n| n.starts_with(prefix)),
                "{role:?}: {mine:?}"
            );
            for common in [
                "self_description",
                "deterministic",
                "no_tick_allocation",
                "no_crash",
            ] {
                assert!(mine.contains(&common), "{role:?} lacks {common}");
            }
            assert!(!mine.contains(&"abi"));
        }
    }
}
