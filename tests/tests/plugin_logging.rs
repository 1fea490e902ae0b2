//! A plugin's log lines reach the executive's `tracing` log tagged with the plugin id, across
//! the real `.so` boundary (a `tracing` event inside a cdylib would be lost).

mod common;

use seahelm::host::{Registry, SearchPath};
use seahelm_plugin_api::{NavState, RegulatorInput, Setpoints};
use serde_json::json;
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
fn plugin_log_lines_are_re_emitted_with_the_plugin_id() {
    let dir = common::folder_with(&[
        &common::fixture("old-minor-plugin"),
        &common::fixture("panicking-plugin"),
    ]);
    let reg = Registry::load(&SearchPath::only(&[dir.path().to_path_buf()])).unwrap();
    let cap = Capture::default();
    let writer = cap.clone();
    let subscriber = tracing_subscriber::fmt()
        .with_max_level(tracing::Level::INFO)
        .with_ansi(false)
        .with_writer(move || writer.clone())
        .finish();
    tracing::subscriber::with_default(subscriber, || {
        // The 1.0 fixture logs at info in its constructor.
        reg.new_regulator("fixture.regulator.old_minor", &json!({}))
            .unwrap();
        // The export layer logs the caught panic at error level.
        let mut bad = reg
            .new_regulator("fixture.regulator.panicking", &json!({}))
            .unwrap();
        let input = RegulatorInput {
            nav: NavState::AT_ORIGIN,
            setpoints: Setpoints::INACTIVE,
            dt_s: 0.1,
        };
        assert!(bad.step(&input, &mut [0.0; 3]).is_err());
    });
    let log = String::from_utf8(cap.0.lock().unwrap().clone()).unwrap();
    let line = |needle: &str| {
        log.lines()
            .find(|l| l.contains(needle))
            .unwrap_or_else(|| panic!("no log line with {needle:?} in:\n{log}"))
            .to_string()
    };
    let info = line("constructed by a 1.0 plugin");
    assert!(
        info.contains("INFO") && info.contains("plugin=\"fixture.regulator.old_minor\""),
        "{info}"
    );
    let error = line("panicked in step");
    assert!(
        error.contains("ERROR") && error.contains("plugin=\"fixture.regulator.panicking\""),
        "{error}"
    );
}
