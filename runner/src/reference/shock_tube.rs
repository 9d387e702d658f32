//! The shock tube: Toro's exact solution of the case's Riemann problem, solved once per run,
//! and the L1 norms of the final profiles along the tube against it.

use sph_engine::reference::{ExactRiemann, PrimitiveState, ShockTube};
use sph_engine::Frame;
use sph_proto as proto;

use super::{Norms, Reference};

impl Reference for ShockTube {
    type Spec = proto::ShockTube;

    /// `Err` when the gas is not ideal or the Riemann problem has no solution.
    fn from_case(case: &proto::Case, tube: &proto::ShockTube) -> Result<Option<Self>, String> {
        let proto::EosSpec::IdealGas { gamma } = case.physics.eos else {
            return Err(
                "/reference/shock_tube: a shock tube needs the ideal_gas equation of state".into(),
            );
        };
        let state = |s: &proto::RiemannStateSpec| PrimitiveState {
            density: s.density,
            velocity: s.velocity,
            pressure: s.pressure,
        };
        let exact = ExactRiemann::solve(state(&tube.left), state(&tube.right), gamma)
            .map_err(|e| format!("/reference/shock_tube: {e}"))?;
        Ok(Some(ShockTube {
            exact,
            axis: tube.axis,
            diaphragm: tube.diaphragm,
            region: tube.region,
        }))
    }

    fn name(&self) -> &'static str {
        "shock_tube"
    }

    fn norms(&self, frame: &Frame) -> Option<Norms> {
        let e = self.errors(frame);
        Some(vec![
            ("l1_density", e.l1_density),
            ("l1_velocity", e.l1_velocity),
            ("l1_pressure", e.l1_pressure),
            ("l1_internal_energy", e.l1_internal_energy),
            ("linf_density", e.linf_density),
        ])
    }
}
