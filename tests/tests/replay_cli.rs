//! `seahelm replay` through the real binary: a trajectory that follows from its commands, and
//! bad commands files refused at their line and column with exit status 2.

mod common;

use common::{root, seahelm, stderr};
use std::path::Path;

fn alr() -> String {
    root().join("vehicles/alr.yaml").display().to_string()
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("a scratch file can be written");
    p.display().to_string()
}

fn rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).expect("the trajectory was written");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t,north_m,east_m,depth_m,roll_rad,pitch_rad,yaw_rad,u_mps,v_mps,w_mps,p_radps,q_radps,r_radps")
    );
    lines
        .map(|l| l.split(',').map(|x| x.parse().expect("a number")).collect())
        .collect()
}

#[test]
fn a_replay_heading_east_at_speed_coasts_east_at_its_rows() {
    // ALR heading 90° at 1.5 m/s at 10 m, propeller off: it coasts east, slowing down;
    // rows every 0.5 s from t = 2 to t = 5 (the command file's clock), the last at 5.
    let dir = tempfile::tempdir().unwrap();
    let cmds = write(dir.path(), "c.csv", "t,propeller\n2,0\n3.2,0\n5,0\n");
    let out = dir.path().join("traj.csv");
    let o = seahelm(&[
        "replay",
        &alr(),
        "--commands",
        &cmds,
        "--out",
        &out.display().to_string(),
        "--dt",
        "0.5",
        "--initial",
        "depth_m=10,heading_deg=90,u_mps=1.5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = rows(&out);
    let t: Vec<f64> = r.iter().map(|r| r[0]).collect();
    assert_eq!(t, vec![2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]);
    assert_eq!(r[0][3], 10.0);
    assert!((r[0][6] - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
    let last = r.last().unwrap();
    // Coasting on its surge damping: (m + X_u̇)·u̇ = −X_u·u − X_uu·u² with ALR's
    // m + X_u̇ = 1326.3 kg, X_u = 13.3 kg/s, X_uu = 65.21 kg/m; with k = X_u/(m + X_u̇) and
    // C = X_u/u₀ + X_uu, u(t) = X_u/(C·e^(kt) − X_uu) = 1.1951 m/s after 3 s, and it went
    // ((m + X_u̇)/X_uu)·ln((1 − X_uu·e^(−kt)/C)/(1 − X_uu/C)) = 4.010 m east.
    assert!((last[7] - 1.1951).abs() < 0.01, "u {}", last[7]);
    assert!((last[2] - 4.010).abs() < 0.03, "east {}", last[2]);
    assert!(last[1].abs() < 0.05, "north {}", last[1]);
    // speed falls monotonically
    assert!(r.windows(2).all(|w| w[1][7] < w[0][7]));
}

#[test]
fn bad_commands_files_are_located_errors_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("traj.csv").display().to_string();
    for (text, at, what) in [
        (
            "t,propeller,flaps\n0,1,0\n1,1,0\n",
            ":1:13: error: ",
            "unknown column `flaps`",
        ),
        ("propeller\n0\n1\n", ":1:1: error: ", "no column `t`"),
        (
            "t,propeller\n0,1\n2,1\n1,1\n",
            ":4:1: error: ",
            "does not increase",
        ),
        ("t,propeller\n0,1\n1,NaN\n", ":3:3: error: ", "finite"),
        ("t,propeller\n0,1\n1,inf\n", ":3:3: error: ", "finite"),
        (
            "t,propeller\n0,1\n1,1,2\n",
            ":3:5: error: ",
            "3 fields, but the header has 2",
        ),
    ] {
        let cmds = write(dir.path(), "bad.csv", text);
        let o = seahelm(&["replay", &alr(), "--commands", &cmds, "--out", &out]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{text:?}: {e}");
        assert!(e.contains(&format!("{cmds}{at}")), "{text:?}: {e}");
        assert!(e.contains(what), "{text:?}: {e}");
        assert!(!Path::new(&out).exists(), "no trajectory for a bad file");
    }
    // a bad option or vehicle is exit 2 as well
    let cmds = write(dir.path(), "ok.csv", "t,propeller\n0,0\n1,0\n");
    let o = seahelm(&[
        "replay",
        &alr(),
        "--commands",
        &cmds,
        "--out",
        &out,
        "--initial",
        "depth=3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown key `depth`"), "{}", stderr(&o));
    let o = seahelm(&[
        "replay",
        &alr(),
        "--commands",
        &cmds,
        "--out",
        &out,
        "--dt",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let bad_vehicle = write(dir.path(), "v.yaml", "name: X\n");
    let o = seahelm(&["replay", &bad_vehicle, "--commands", &cmds, "--out", &out]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(&format!("{bad_vehicle}:")),
        "{}",
        stderr(&o)
    );
    // a folder is not a commands file
    let o = seahelm(&[
        "replay",
        &alr(),
        "--commands",
        &dir.path().display().to_string(),
        "--out",
        &out,
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
}
