//! One call of each guidance mode, direct (no `.so` boundary), on a vehicle 5 m starboard of
//! a 1 km northbound track, 5 m above its target depth.
//!
//! `cargo bench -p seahelm-guidance -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion};
use seahelm_guidance::*;
use seahelm_plugin_api::abi_stable::std_types::ROption;
use seahelm_plugin_api::*;
use std::hint::black_box;

fn input() -> GuidanceInput {
    let mut nav = NavState::AT_ORIGIN;
    nav.position_ned_m = [200.0, 5.0, 95.0];
    nav.euler_rad = [0.01, -0.05, 0.1];
    nav.velocity_body_mps = [1.1, 0.02, 0.01];
    let mut goal = Goal::IDLE;
    goal.destination_ne_m = [1000.0, 0.0];
    goal.target_depth_m = 100.0;
    goal.cruise_speed_mps = 1.1;
    goal.heading_rad = ROption::RSome(0.5);
    GuidanceInput {
        nav,
        goal,
        constraints: Constraints::DEFAULT,
        dt_s: 0.1,
    }
}

fn one<T: Guidance>(c: &mut Criterion, name: &str, params: &str) {
    let ctx = Context {
        log: Logger::new(HostServices::SILENT, "bench"),
    };
    let mut g =
        T::new(&Params::parse(params, T::PARAMS).expect("valid"), &ctx).expect("constructs");
    let i = input();
    let mut out = PlaneOutput::INACTIVE;
    c.bench_function(&format!("guidance_step/{name}"), |b| {
        b.iter(|| {
            g.step(black_box(&i), &mut out).expect("steps");
            black_box(&out);
        })
    });
}

fn bench(c: &mut Criterion) {
    one::<RollPassthrough>(c, "roll_passthrough", "");
    one::<FrontalDisabled>(c, "frontal_disabled", "");
    one::<FlightDepth>(c, "flight_depth", "");
    one::<HoverDepth>(c, "hover_depth", "");
    one::<VerticalDisabled>(c, "vertical_disabled", "");
    one::<TrackFollowing>(c, "track_following", r#"{"integral_gain_per_s": 0.01}"#);
    one::<TrackFollowingStrafe>(
        c,
        "track_following_strafe",
        r#"{"integral_gain_per_s": 0.01}"#,
    );
    one::<HorizontalDisabled>(c, "horizontal_disabled", "");
}

criterion_group!(benches, bench);
criterion_main!(benches);
