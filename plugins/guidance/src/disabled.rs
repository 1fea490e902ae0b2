//! The "disabled" mode of each plane (Sec. 4.3): every output inactive, so the motion
//! controller leaves those DOFs uncontrolled, and no feedback.

use seahelm_plugin_api::*;

macro_rules! disabled_mode {
    ($name:ident, $id:literal, $role:expr, $plane:literal) => {
        #[doc = concat!("Disabled ", $plane, " plane: all set-points inactive, no feedback.")]
        pub struct $name;

        impl Plugin for $name {
            const ID: &'static str = $id;
            const ROLE: PluginRole = $role;
            const VERSION: &'static str = "1.0.0";
            const DESCRIPTION: &'static str = concat!(
                "Disabled ",
                $plane,
                " plane: every output inactive (Sec. 4.3)"
            );
            const PARAMS: &'static [ParamSpec] = &[];

            fn new(_: &Params, _: &Context) -> Result<Self, PluginError> {
                Ok($name)
            }
        }

        impl Guidance for $name {
            fn step(
                &mut self,
                _: &GuidanceInput,
                out: &mut PlaneOutput,
            ) -> Result<(), PluginError> {
                *out = PlaneOutput::INACTIVE;
                Ok(())
            }
        }
    };
}

disabled_mode!(
    FrontalDisabled,
    "seahelm.guidance.frontal_disabled",
    PluginRole::GuidanceFrontal,
    "frontal"
);
disabled_mode!(
    VerticalDisabled,
    "seahelm.guidance.vertical_disabled",
    PluginRole::GuidanceVertical,
    "vertical"
);
disabled_mode!(
    HorizontalDisabled,
    "seahelm.guidance.horizontal_disabled",
    PluginRole::GuidanceHorizontal,
    "horizontal"
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::*;

    #[test]
    fn every_disabled_mode_writes_inactive_outputs_over_stale_ones() {
        let mut stale = PlaneOutput::INACTIVE;
        stale.setpoints.linear = [Setpoint::active(1.0); 3];
        stale.setpoints.angular = [Setpoint::active(1.0); 3];
        let mut out = stale;
        make::<FrontalDisabled>("")
            .step(&input(), &mut out)
            .unwrap();
        assert_eq!(out, PlaneOutput::INACTIVE);
        let mut out = stale;
        make::<VerticalDisabled>("")
            .step(&input(), &mut out)
            .unwrap();
        assert_eq!(out, PlaneOutput::INACTIVE);
        let mut out = stale;
        make::<HorizontalDisabled>("")
            .step(&input(), &mut out)
            .unwrap();
        assert_eq!(out, PlaneOutput::INACTIVE);
    }
}
