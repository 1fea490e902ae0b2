//! The allocation-under-saturation table: `seahelm_testkit::allocation::saturation_trial` —
//! the trial the WLS plugin's reference test asserts on — run through the real allocation
//! `.so` plugins on the AH-1 and Autosub5 geometries of their vehicle files.

use crate::config::Saturation;
use crate::fly::FlyError;
use seahelm::host::Registry;
use seahelm::vehicle::Vehicle;
use seahelm_plugin_api::AllocationResult;
use seahelm_testkit::allocation::{geometry, saturation_trial, vehicle_file, Rng, SaturationStats};

/// One row: a geometry, a solver, what the trial found.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub geometry: String,
    pub solver: String,
    pub stats: SaturationStats,
}

/// Runs every solver over every geometry. Each solver gets a generator seeded afresh and run
/// through the geometries in order, so every solver sees the same demands (and, with the
/// reference test's seed and order, the same ones the test checks). The plugin is reset
/// before each demand: every solve starts cold, as in the test.
pub fn run(cfg: &Saturation, registry: &Registry) -> Result<Vec<Row>, FlyError> {
    let mut rows = Vec::new();
    for solver in &cfg.solvers {
        let mut rng = Rng::new(cfg.seed, 0);
        for g in &cfg.geometries {
            let vehicle = Vehicle::load(vehicle_file(g))
                .map_err(|e| FlyError(format!("allocation_saturation: {e}")))?;
            let tcm = &vehicle.tcm_columns()[..vehicle.effectors.len()];
            let Some((base, amplitude)) = geometry(g, tcm) else {
                return Err(FlyError(format!("unknown geometry `{g}`")));
            };
            let mut a = registry
                .new_allocator(&solver.plugin, &solver.params)
                .map_err(|e| FlyError(format!("allocation_saturation: {e}")))?;
            let mut fault = None;
            let stats = saturation_trial(
                &base,
                amplitude,
                cfg.demands,
                seahelm_testkit::allocation::SATURATION_GAMMA,
                &mut rng,
                &mut |p| {
                    let mut out = AllocationResult::ZERO;
                    match a.reset().and_then(|()| a.solve(p, &mut out)) {
                        Ok(()) => Some(out),
                        Err(f) => {
                            fault.get_or_insert_with(|| f.to_string());
                            None
                        }
                    }
                },
            );
            if let Some(f) = fault {
                return Err(FlyError(format!(
                    "allocation_saturation: {} on {g}: {f}",
                    solver.plugin
                )));
            }
            rows.push(Row {
                geometry: g.clone(),
                solver: solver.plugin.clone(),
                stats,
            });
        }
    }
    Ok(rows)
}
