//! Exact and analytic reference solutions, and the error norms against them.

pub mod channel_flow;
pub mod dam_break;
pub mod ghia;
pub mod hydrostatic;
pub mod kelvin_helmholtz;
pub mod noh;
pub mod riemann;
pub mod sedov;
pub mod shear_layer_stability;
pub mod shock_tube;
pub mod taylor_green;

pub use hydrostatic::{Hydrostatic, HydrostaticErrors};
pub use kelvin_helmholtz::{KelvinHelmholtz, KelvinHelmholtzErrors, ShearLayers};
pub use noh::{Noh, NohErrors};
pub use riemann::{ExactRiemann, PrimitiveState, RiemannError, Wave};
pub use sedov::{Sedov, SedovErrors, SedovSolution};
pub use shock_tube::{ShockTube, ShockTubeErrors};
pub use taylor_green::{TaylorGreen, TaylorGreenErrors};
