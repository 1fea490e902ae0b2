//! Frontal plane, Sec. 4.3.1: the roll demand passes through, φ_d = φ_des (rad, positive
//! starboard side down). Normally 0 (AH-1 keeps itself level with it).

use seahelm_plugin_api::*;

pub struct RollPassthrough;

impl Plugin for RollPassthrough {
    const ID: &'static str = "seahelm.guidance.roll_passthrough";
    const ROLE: PluginRole = PluginRole::GuidanceFrontal;
    const VERSION: &'static str = "1.0.0";
    const DESCRIPTION: &'static str =
        "Frontal plane: forwards the goal's roll demand as the roll set-point (Sec. 4.3.1)";
    const PARAMS: &'static [ParamSpec] = &[];

    fn new(_: &Params, _: &Context) -> Result<Self, PluginError> {
        Ok(RollPassthrough)
    }
}

impl Guidance for RollPassthrough {
    fn step(&mut self, input: &GuidanceInput, out: &mut PlaneOutput) -> Result<(), PluginError> {
        let roll = crate::finite("goal.roll_rad", input.goal.roll_rad)?;
        *out = PlaneOutput::INACTIVE;
        out.setpoints.angular[0] = Setpoint::active(roll);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::*;

    #[test]
    fn forwards_the_roll_demand_and_nothing_else() {
        let mut g = make::<RollPassthrough>("");
        let mut i = input();
        i.goal.roll_rad = 0.05;
        let mut out = PlaneOutput::INACTIVE;
        g.step(&i, &mut out).unwrap();
        assert_eq!(out.setpoints.angular[0], Setpoint::active(0.05));
        let mut expected = PlaneOutput::INACTIVE;
        expected.setpoints.angular[0] = Setpoint::active(0.05);
        assert_eq!(out, expected);
        i.goal.roll_rad = f64::NAN;
        assert!(g.step(&i, &mut out).is_err());
    }
}
