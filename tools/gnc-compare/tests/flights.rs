//! The comparison's machinery on the real `.so` plugins (debug build: run `cargo build
//! --workspace` first, as for the other plugin-loading tests): the shortest row flown with
//! both allocators, and the allocation trial through the plugins.

use seahelm::host::{Registry, SearchPath};
use seahelm_gnc_compare::config::Loaded;
use seahelm_gnc_compare::{fly, saturation};
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The plugins beside the binary, where `cargo build --workspace` puts them.
fn registry() -> Registry {
    let exe = Path::new(env!("CARGO_BIN_EXE_gnc-compare"));
    Registry::load(&SearchPath::from_parts(&[], None, Some(exe))).expect("plugins built")
}

fn config() -> Loaded {
    Loaded::load(&root().join("docs/gnc-compare.yaml")).unwrap()
}

#[test]
fn ah1m007_flies_with_both_allocators_and_wls_holds_the_strafe_tracks_tighter() {
    let cfg = config();
    let reg = registry();
    let rows = cfg.rows();
    let mut figures = Vec::new();
    for variant in ["paper", "WLS"] {
        let (s, v) = rows
            .iter()
            .find(|(s, v)| s.name == "AH1M007" && v.name == variant)
            .expect("the row is configured");
        let (m, veh) = fly::load(&cfg, s, v).unwrap();
        let f = fly::fly(&m, &veh, &reg, cfg.config.seed).unwrap();
        assert_eq!(f.outcome, "completed", "{variant}: {f:?}");
        assert_eq!(f.reason, None);
        let alloc: Vec<&String> = f
            .plugins
            .iter()
            .filter(|p| p.starts_with("allocation="))
            .collect();
        let want = if variant == "WLS" {
            "allocation=seahelm.allocation.wls"
        } else {
            "allocation=seahelm.allocation.pseudo_inverse"
        };
        assert_eq!(alloc, [want], "{variant}");
        // Six thrusters, each moved; the figures are defined (a track and a depth were held).
        assert_eq!(f.activity.len(), 6);
        assert!(f.activity.iter().all(|(_, a)| *a > 0.0), "{f:?}");
        assert!(f.cross_track_rms_m.is_some() && f.depth_rms_m.is_some());
        assert!(f.cross_track_max_m >= f.cross_track_rms_m);
        figures.push(f);
    }
    let (paper, wls) = (&figures[0], &figures[1]);
    // AH-1 saturates often on the strafe tracks; WLS gives the lost share to the thrusters
    // that have room.
    assert!(paper.saturated_fraction > 0.1, "{paper:?}");
    assert!(
        wls.cross_track_rms_m.unwrap() < paper.cross_track_rms_m.unwrap(),
        "WLS {wls:?}\npaper {paper:?}"
    );
}

#[test]
fn the_pseudo_inverse_plugin_reproduces_the_independent_reference_and_wls_beats_it() {
    let cfg = config();
    let sat = cfg.config.allocation_saturation.as_ref().unwrap();
    let rows = saturation::run(sat, &registry()).unwrap();
    assert_eq!(rows.len(), sat.solvers.len() * sat.geometries.len());
    for r in &rows {
        let s = &r.stats;
        assert_eq!(s.demands, sat.demands);
        assert!(s.saturated > sat.demands / 2, "{r:?}");
        match r.solver.as_str() {
            "seahelm.allocation.pseudo_inverse" => {
                assert!(
                    (s.mean_error - s.mean_error_pinv_clamp).abs() < 1e-6,
                    "{r:?}"
                );
            }
            "seahelm.allocation.wls" => {
                assert!(s.worst_excess <= 1e-9, "{r:?}");
                assert!(s.mean_error < s.mean_error_pinv_clamp, "{r:?}");
            }
            other => panic!("unexpected solver {other}"),
        }
    }
}
