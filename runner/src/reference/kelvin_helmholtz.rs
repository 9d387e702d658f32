//! The Kelvin–Helmholtz instability: the seeded mode's amplitude on every output frame, and the
//! growth rate fitted over the linear phase against the linear rate of the tanh layers.

use sph_engine::reference::{KelvinHelmholtz, ShearLayers};
use sph_engine::Frame;
use sph_proto as proto;

use super::{ideal_gas_gamma, Norms, Reference};

impl Reference for KelvinHelmholtz {
    type Spec = proto::KelvinHelmholtzSpec;

    /// The layers are the first block with a `shear_layers` field; needs the ideal gas and that
    /// block's pressure (given, or from its internal energy) for the sound speed.
    fn from_case(case: &proto::Case, spec: &Self::Spec) -> Result<Option<Self>, String> {
        let Some(gamma) = ideal_gas_gamma(case) else {
            return Ok(None);
        };
        let Some((block, field)) = case.blocks.iter().find_map(|b| match b.velocity_field {
            Some(f @ proto::VelocityFieldSpec::ShearLayers { .. }) => Some((b, f)),
            _ => None,
        }) else {
            return Ok(None);
        };
        let proto::VelocityFieldSpec::ShearLayers {
            speed_difference,
            thickness,
            seed_amplitude,
            seed_modes,
        } = field
        else {
            return Ok(None);
        };
        // The streams share one density and pressure (the block's), so one sound speed.
        let p = match block.initial {
            proto::Thermo::Pressure(p) => p,
            proto::Thermo::InternalEnergy(u) => (gamma - 1.0) * block.density * u,
            proto::Thermo::FromDensity => return Ok(None),
        };
        Ok(Some(KelvinHelmholtz {
            layers: ShearLayers {
                speed_difference,
                thickness,
                seed_amplitude,
                seed_modes,
                origin: [block.min[0], block.min[1]],
                size: [block.max[0] - block.min[0], block.max[1] - block.min[1]],
            },
            sound_speed: (gamma * p / block.density).sqrt(),
            linear_phase: spec.linear_phase,
        }))
    }

    fn name(&self) -> &'static str {
        "kelvin_helmholtz"
    }

    /// Judged on the history alone ([`Reference::norms_of_run`]).
    fn norms(&self, _frame: &Frame) -> Option<Norms> {
        None
    }

    /// The seeded mode's amplitude.
    fn history_sample(&self, frame: &Frame) -> Option<f64> {
        Some(self.mode_amplitude(frame))
    }

    fn norms_of_run(&self, frame: &Frame, history: &[(f64, f64)]) -> Option<Norms> {
        let e = self.errors(history)?;
        Some(vec![
            ("growth_rate_relative_error", e.growth_rate_error),
            ("measured_growth_rate", e.measured_rate),
            ("linear_growth_rate", e.linear_rate),
            ("final_mode_amplitude", self.mode_amplitude(frame)),
        ])
    }
}
