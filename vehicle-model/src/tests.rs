use super::*;
use approx::assert_relative_eq;

fn vehicles_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../vehicles")
}

fn load(name: &str) -> Vehicle {
    match Vehicle::load(vehicles_dir().join(name)) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn every_shipped_vehicle_loads_and_starts_with_the_modeline() {
    for f in ["alr.yaml", "autosub5.yaml", "ah1.yaml", "remus100.yaml"] {
        let text = std::fs::read_to_string(vehicles_dir().join(f)).unwrap();
        assert_eq!(text.lines().next(), Some(MODELINE), "{f}");
        load(f);
    }
}

#[test]
fn alr_selects_surge_pitch_and_yaw() {
    // The literal TCMs of the paper's vehicles are in tests/paper_vehicles.rs.
    assert_eq!(
        load("alr.yaml").dof_selected,
        [true, false, false, false, true, true]
    );
}

#[test]
fn autosub5_x_planes_are_at_radius_0_6_and_tangential() {
    let v = load("autosub5.yaml");
    assert_eq!(v.effectors.len(), 6);
    for (e, a_deg) in v.effectors[2..].iter().zip([-45.0f64, 45.0, 135.0, 225.0]) {
        let a = a_deg.to_radians();
        assert_relative_eq!(e.position_m[1], 0.6 * a.cos(), epsilon = 1e-12);
        assert_relative_eq!(e.position_m[2], 0.6 * a.sin(), epsilon = 1e-12);
        assert_relative_eq!(e.direction[1], -a.sin(), epsilon = 1e-12);
        assert_relative_eq!(e.direction[2], a.cos(), epsilon = 1e-12);
        let t = e.tcm_column();
        // K = y f_z − z f_y = 0.6 (cos²a + sin²a) = 0.6: every plane rolls the same way
        assert_relative_eq!(t[3], 0.6, epsilon = 1e-12);
        assert_relative_eq!(t[4], 2.6 * a.cos(), epsilon = 1e-12);
        assert_relative_eq!(t[5], 2.6 * a.sin(), epsilon = 1e-12);
    }
    // propellers at y = ∓0.25: differential thrust yaws, N = −y·f_x
    assert_relative_eq!(v.effectors[0].tcm_column()[5], 0.25);
    assert_relative_eq!(v.effectors[1].tcm_column()[5], -0.25);
}

#[test]
fn mass_and_buoyancy_follow_from_displacement() {
    let v = load("alr.yaml");
    // B = ρ g V = 1025 · 9.81 · 1.2
    assert_relative_eq!(v.buoyancy_n(), 12066.3, epsilon = 1e-9);
    assert!(
        v.buoyancy_n() > v.weight_n(),
        "ALR is trimmed positively buoyant"
    );
    assert!(v.cb_from_cg_m()[2] < 0.0, "CB above CG");
}

#[test]
fn steady_speed_solves_the_surge_balance() {
    let v = load("alr.yaml");
    // 0.1·30² = 90 N = 13.3 u + 65.21 u²  →  u = (−13.3 + √(13.3² + 4·65.21·90)) / (2·65.21)
    let u = v.steady_surge_speed(&[30.0, 0.0, 0.0]);
    let expected = (-13.3 + (13.3f64.powi(2) + 4.0 * 65.21 * 90.0).sqrt()) / (2.0 * 65.21);
    assert_relative_eq!(u, expected, epsilon = 1e-12);
    assert_relative_eq!(
        v.steady_surge_speed(&[-30.0, 0.0, 0.0]),
        -expected,
        epsilon = 1e-12
    );
}

#[test]
fn emergency_commands_are_converted_to_si() {
    let v = load("alr.yaml");
    let e = v.emergency_commands();
    assert_eq!(e[0], Some(0.0));
    assert_relative_eq!(e[2].unwrap(), 20f64.to_radians());
    assert_eq!(e[3], None);
}

fn alr_text() -> String {
    std::fs::read_to_string(vehicles_dir().join("alr.yaml")).unwrap()
}

#[test]
fn unknown_key_is_an_error_with_line_and_column() {
    let text = alr_text().replacen("  length_m: 3.6", "  lenght_m: 3.6", 1);
    let line = text.lines().position(|l| l.contains("lenght_m")).unwrap() + 1;
    let e = Vehicle::from_yaml(&text, "alr.yaml")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!("alr.yaml:{line}:3: unknown field `lenght_m`")),
        "{e}"
    );
    assert!(!e.contains("at line"), "position is given once: {e}");
}

#[test]
fn wrong_type_is_an_error_with_line_and_column() {
    let text = alr_text().replacen("mass_kg: 1226.0", "mass_kg: heavy", 1);
    let line = text
        .lines()
        .position(|l| l.contains("mass_kg: heavy"))
        .unwrap()
        + 1;
    let e = Vehicle::from_yaml(&text, "v.yaml").unwrap_err();
    match e {
        VehicleError::Parse {
            line: l, column, ..
        } => {
            assert_eq!(l as usize, line);
            assert_eq!(column, 12);
        }
        other => panic!("expected a parse error, got {other}"),
    }
}

#[test]
fn invalid_values_name_file_line_column_the_field_and_range() {
    // (from, to, expected message, line of the reported key relative to the changed line)
    let cases = [
        (
            "mass_kg: 1226.0",
            "mass_kg: -1.0",
            "`mass.mass_kg` must be in [0.1, 100000] kg, got -1",
            0,
        ),
        (
            "direction: [0.0, 1.0, 0.0]",
            "direction: [0.0, 2.0, 0.0]",
            "effectors[1] (rudder).direction",
            0,
        ),
        (
            "input_min_deg: -20.0",
            "input_min_deg: 30.0",
            "need input_min < input_max",
            0,
        ),
        (
            r#"e_dof: ["X", "M", "N"]"#,
            r#"e_dof: ["X", "M", "M"]"#,
            "`e_dof[2]` M is listed twice",
            0,
        ),
        (
            "complementary_gain: 0.9",
            "complementary_gain: 1.5",
            "must be in [0, 1]",
            0,
        ),
        (
            "{ effector: rudder, command_deg: 0.0 }",
            "{ effector: rudder, command_rad_s: 0.0 }",
            "give `command_rad_s` for a thruster",
            0,
        ),
        (
            "{ effector: rudder, command_deg: 0.0 }",
            "{ effector: rudderr, command_deg: 0.0 }",
            "no effector named `rudderr`; did you mean `rudder`",
            0,
        ),
        (
            "model: seahelm.effector.thruster",
            "model: acme.effector.jet",
            "not `acme.effector.jet`",
            0,
        ),
        // a sensor latency sizes the simulator's history buffer: bounded to 10 s
        (
            "latency_s: 0.05",
            "latency_s: 1.0e9",
            "`sensors.ahrs.latency_s` must be in [0, 10] s, got 1000000000",
            0,
        ),
        (
            "dead_zone_rad_s: 0.0",
            "dead_zone_rad_s: 1.0e5",
            "params.dead_zone_rad_s` must be in [0, 10000] rad/s",
            0,
        ),
        (
            "cross_flow_drag_coefficient: 1.1",
            "cross_flow_drag_coefficient: .inf",
            "`hull.cross_flow_drag_coefficient` must be in [0, 5], got inf",
            0,
        ),
        // a missing parameter points at its parent, `params:`, on the line above
        (
            "thrust_coefficient_n_s2: 0.1 ",
            "thrust_coefficient: 0.1 ",
            "missing parameter `thrust_coefficient_n_s2`",
            -1,
        ),
    ];
    for (from, to, needle, offset) in cases {
        let text = alr_text();
        assert!(text.contains(from), "{from}");
        let changed = text.replacen(from, to, 1);
        let e = Vehicle::from_yaml(&changed, "alr.yaml")
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{needle:?} not in {e:?}");
        let line = changed.lines().position(|l| l.contains(to)).unwrap() as i64 + 1 + offset;
        let prefix = format!("alr.yaml:{line}:");
        assert!(e.starts_with(&prefix), "{prefix} expected: {e}");
    }
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let e = Vehicle::load("/nonexistent/v.yaml")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("/nonexistent/v.yaml: cannot read"), "{e}");
}

#[test]
fn schema_derives() {
    let s = schemars::schema_for!(VehicleSpec);
    let j = serde_json::to_string(&s).unwrap();
    assert!(j.contains("rate_limit_deg_s") && j.contains("e_dof"));
}

#[test]
fn tcm_and_plugin_params_for_the_chain() {
    let v = load("alr.yaml");
    let t = v.tcm_columns();
    assert_eq!(t[1], [0.0, 1.0, 0.0, 0.0, 0.0, -1.7]);
    assert_eq!(t[3], [0.0; 6]);
    let p: serde_json::Value = serde_json::from_str(&v.effector_params_json(0).unwrap()).unwrap();
    assert_eq!(p["thrust_coefficient_n_s2"], 0.1);
    assert_eq!(v.effector_params_json(3), None);
}

#[test]
fn remus100_reaches_fossens_top_speed_at_1525_rpm() {
    // MSS remus100.m: "The maximum speed of 2.5 m/s is obtained when the propeller runs at
    // 1525 rpm in zero currents." Its own balance, with K_T linear in the advance ratio
    // J = 0.944·U/(0.14·25.417 rps) = 0.2653·U: 0.9·ρD⁴·n²·(0.4566 − 0.4174·J) = 6.1089·U²,
    // i.e. 104.6 − 25.37·U = 6.1089·U², gives U = 2.553 m/s (the linear damping has faded).
    // The vehicle file's k·n² (K_T at J_max) balances X_u·e^(−3u)·u + X_uu·u² a little
    // faster, as at 1300 rpm (docs/VEHICLES.md).
    let v = load("remus100.yaml");
    let u = v.steady_surge_speed(&[1525.0 * std::f64::consts::TAU / 60.0]);
    assert!((u - 2.553).abs() < 0.025 * 2.553, "{u}");
}

/// Lamb's k-factors of a prolate spheroid (Fossen 2021, Sec. 8.4.2), recomputed here so the
/// vehicle files' added mass and inertia are checked against their stated derivation.
fn lamb(a: f64, b: f64) -> (f64, f64, f64) {
    let e = (1.0 - (b / a).powi(2)).sqrt();
    let l = ((1.0 + e) / (1.0 - e)).ln();
    let a0 = 2.0 * (1.0 - e * e) / e.powi(3) * (0.5 * l - e);
    let b0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e.powi(3)) * l;
    let kp = e.powi(4) * (b0 - a0) / ((2.0 - e * e) * (2.0 * e * e - (2.0 - e * e) * (b0 - a0)));
    (a0 / (2.0 - a0), b0 / (2.0 - b0), kp)
}

#[test]
fn torpedo_files_match_their_documented_derivation() {
    for f in ["alr.yaml", "autosub5.yaml"] {
        let s = load(f).spec;
        let (l, d, v) = (
            s.dimensions.length_m,
            s.dimensions.diameter_m,
            s.dimensions.displacement_m3,
        );
        let r = d / 2.0;
        let m = s.mass.mass_kg;
        let disp = s.water_density_kgpm3 * v;
        // solid cylinder inertia
        let i = s.mass.inertia_kgm2;
        assert!((i[0] - 0.5 * m * r * r).abs() < 0.06, "{f} Ix");
        assert!(
            (i[1] - m * (3.0 * r * r + l * l) / 12.0).abs() < 0.06,
            "{f} Iy"
        );
        // added mass from Lamb's k-factors on the displaced water
        let (k1, k2, kp) = lamb(l / 2.0, r);
        let iy_w = disp * (3.0 * r * r + l * l) / 12.0;
        let expect = [
            k1 * disp,
            k2 * disp,
            k2 * disp,
            0.3 * i[0],
            kp * iy_w,
            kp * iy_w,
        ];
        for (k, (got, want)) in s.added_mass.diagonal.iter().zip(expect).enumerate() {
            assert!(
                (got - want).abs() < 0.06,
                "{f} added mass [{k}]: {got} vs {want}"
            );
        }
        // surge drag ½ρC_D·πR² with the documented C_D
        let cd = if f == "alr.yaml" { 0.2 } else { 0.25 };
        let xuu = 0.5 * s.water_density_kgpm3 * cd * std::f64::consts::PI * r * r;
        assert!((s.damping.quadratic[0] - xuu).abs() < 0.006, "{f} X_uu");
        // hull lift slope from AR = D²/S, S = 0.7LD
        let h = s.hull.as_ref().unwrap();
        let sref = 0.7 * l * d;
        let ar = d * d / sref;
        let cla = std::f64::consts::PI * ar / (1.0 + (1.0 + (ar / 2.0).powi(2)).sqrt());
        assert!(
            (h.lift_area_m2 - sref).abs() < 6e-4 && (h.lift_slope_per_rad - cla).abs() < 6e-4,
            "{f} hull"
        );
    }
}

#[test]
fn a_link_section_is_read_and_a_bad_one_is_refused_at_its_line() {
    let v = load("alr.yaml");
    assert_eq!(*v.spec.link, LinkSpec::default(), "no link: section");
    assert_eq!(v.spec.link.prefix(), "/seahelm");
    assert_eq!(v.spec.link.plugin, "seahelm.link.ros2");

    let with = |link: &str| format!("{}link:\n{link}", alr_text());
    let v = Vehicle::from_yaml(
        &with("  endpoint: tcp/10.0.0.7:7447\n  domain: 42\n  prefix: /alr_2\n"),
        "alr.yaml",
    )
    .unwrap();
    assert_eq!(v.spec.link.endpoint.as_deref(), Some("tcp/10.0.0.7:7447"));
    assert_eq!((v.spec.link.domain(), v.spec.link.prefix()), (42, "/alr_2"));
    assert_eq!(
        v.spec.link.plugin_params(Some("tcp/127.0.0.1:9000")),
        serde_json::json!({"endpoint": "tcp/127.0.0.1:9000", "domain": 42, "prefix": "/alr_2"}),
        "the command line's endpoint in place of the file's"
    );

    for (body, key, says) in [
        ("  endpoint: 10.0.0.7:7447\n", "endpoint", "tcp/HOST:PORT"),
        ("  domain: 233\n", "domain", "0–232"),
        (
            "  prefix: alr\n",
            "prefix",
            "fully qualified ROS topic name",
        ),
        (
            "  prefix: /alr-2\n",
            "prefix",
            "fully qualified ROS topic name",
        ),
    ] {
        let text = with(body);
        let line = text.lines().count();
        let e = Vehicle::from_yaml(&text, "alr.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!("alr.yaml:{line}:3:")) && e.contains(key) && e.contains(says),
            "{body}: {e}"
        );
    }
}

/// The place of each kind of error, as the parsed file keeps it: a key's error at the key,
/// a list item's at the item, a DOF at the DOF, a parameter left out at `params:`.
#[test]
fn each_error_is_at_the_key_item_or_value_the_parser_kept() {
    let cases = [
        ("mass_kg: 1226.0", "mass_kg: 0.0", (18, 3)),
        (
            r#"e_dof: ["X", "M", "N"]"#,
            r#"e_dof: ["X", "M", "M"]"#,
            (133, 19),
        ),
        (
            "{ effector: rudder, command_deg: 0.0 }",
            "{ effector: ruder, command_deg: 0.0 }",
            (176, 7),
        ),
        (
            "thrust_coefficient_n_s2: 0.1 ",
            "thrust_coefficient: 0.1 ",
            (57, 5),
        ),
    ];
    for (from, to, (line, column)) in cases {
        match Vehicle::from_yaml(&alr_text().replacen(from, to, 1), "alr.yaml") {
            Err(VehicleError::Invalid {
                line: l, column: c, ..
            }) => assert_eq!((l, c), (line, column), "{to}"),
            other => panic!("{to}: expected an invalid value, got {other:?}"),
        }
    }
}
