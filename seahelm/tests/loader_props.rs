//! The stable-toolchain twin of `fuzz/fuzz_targets/mission_loader.rs`: mutated real missions
//! and arbitrary text give a mission or a located error, never a panic.

use proptest::prelude::*;
use seahelm::helm::{Helm, HelmInputs};
use seahelm::mission::Mission;
use seahelm_plugin_api::NavState;
use std::path::Path;

fn as5() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../missions/as5m062.yaml"))
        .expect("as5m062.yaml")
}

fn load_and_tick(text: &str) {
    match Mission::from_str(text, Path::new("p.yaml")) {
        Ok(m) => {
            let mut h = Helm::new(&m);
            h.tick(&HelmInputs::nominal(0.0, NavState::AT_ORIGIN));
        }
        Err(e) => assert!(e.line >= 1, "unlocated error: {e}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn mutated_missions_never_panic(at in 0usize..4000, cut in 0usize..40, insert in "[ -~\n\t:{}\\[\\]&*!|>-]{0,12}") {
        let src = as5();
        let at = at.min(src.len());
        let at = (0..=at).rev().find(|i| src.is_char_boundary(*i)).unwrap_or(0);
        let end = (at + cut).min(src.len());
        let end = (end..=src.len()).find(|i| src.is_char_boundary(*i)).unwrap_or(src.len());
        let text = format!("{}{}{}", &src[..at], insert, &src[end..]);
        load_and_tick(&text);
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,300}") {
        if let Err(e) = Mission::from_str(&text, Path::new("p.yaml")) {
            prop_assert!(!e.message.is_empty());
        }
    }
}
