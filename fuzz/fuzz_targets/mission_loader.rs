//! Any bytes given to the mission loader give a mission or a located error — never a panic,
//! never unbounded memory. Valid missions are also built into a helm and ticked once.
#![no_main]

use libfuzzer_sys::fuzz_target;
use seahelm::helm::{Helm, HelmInputs};
use seahelm::mission::Mission;
use seahelm_plugin_api::NavState;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(m) = Mission::from_str(text, Path::new("fuzz.yaml")) {
        let mut h = Helm::new(&m);
        h.tick(&HelmInputs::nominal(0.0, NavState::AT_ORIGIN));
    }
});
