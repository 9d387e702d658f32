//! Noh's implosion: the final density against the plateau behind the outgoing shock, and the
//! wall heating at the centre.

use sph_engine::reference::Noh;
use sph_engine::Frame;
use sph_proto as proto;

use super::{ideal_gas_gamma, padded, Norms, Reference};

impl Reference for Noh {
    type Spec = proto::NohSpec;

    /// Needs the ideal gas (its γ sets the plateau).
    fn from_case(case: &proto::Case, spec: &Self::Spec) -> Result<Option<Self>, String> {
        Ok(ideal_gas_gamma(case).map(|gamma| Noh {
            gamma,
            dimension: case.dimension,
            speed: spec.speed,
            rho0: spec.density,
            centre: padded(&spec.centre),
        }))
    }

    fn name(&self) -> &'static str {
        "noh"
    }

    fn norms(&self, frame: &Frame) -> Option<Norms> {
        let e = self.errors(frame);
        Some(vec![
            ("plateau_relative_error", e.plateau_error),
            ("l1_density", e.l1_density),
            ("plateau_density", e.plateau_density),
            ("central_density_deficit", e.central_deficit),
        ])
    }
}
