//! The engine's configuration of one simulation (no serde: the case schema lives in `sph-proto`
//! and is mapped onto these types by the job runner).

use crate::boundary::Domain;
use crate::kernel::Kernel;
use crate::physics::Terms;

/// How the density is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DensityMethod {
    /// `ρ_a = Σ_b m_b W_ab(h_a)`; with `shepard`, divided by `Σ_b (m_b/ρ_b) W_ab(h_a)`.
    Summation { shepard: bool },
    /// `dρ_a/dt = Σ_b m_b v_ab·∇_a W_ab`, integrated in time.
    Continuity,
}

/// How the smoothing length evolves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SmoothingLength {
    /// `h_a = η (m_a/ρ_a)^{1/d}` solved with the density, relative tolerance given; grad-h terms on.
    Adaptive { tolerance: f64 },
    /// Set from η and the initial density, then kept.
    Fixed,
}

/// Time integration scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// The notes' velocity Verlet: drift ½, forces, kick, drift ½.
    VerletDkd,
    /// Kick ½, drift, forces, kick ½.
    LeapfrogKdk,
}

/// The float type of the pair loop's arithmetic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Precision {
    /// Everything in f64: bit for bit the same on any thread count.
    #[default]
    F64,
    /// The pairs' arithmetic (kernel gradient, `Π_ab`, the contributions) in f32, from
    /// separations formed in f64; positions, time, the particles' state and the sums of the
    /// rates stay f64. Only the plain pair loop (`forces/packed.rs`) has it.
    Mixed,
}

/// Time-step control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeControl {
    pub end: f64,
    /// Courant number C in `Δt ≤ C h / v_sig`.
    pub cfl: f64,
    /// C_a in `Δt ≤ C_a sqrt(h / |a|)`.
    pub acceleration_factor: f64,
    /// A fixed step; the limits above are then ignored.
    pub fixed_dt: Option<f64>,
    /// A step below this ends the run as unstable.
    pub dt_min: f64,
    pub max_steps: u64,
}

/// The numerical method, independent of the dimension: kernel, smoothing length, density,
/// integrator and time-step control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Numerics {
    pub kernel: Kernel,
    /// η in `h = η (m/ρ)^{1/d}`.
    pub eta: f64,
    pub smoothing: SmoothingLength,
    pub density: DensityMethod,
    pub integrator: Integrator,
    pub time: TimeControl,
    /// With the continuity density: re-initialise it by a Shepard-normalised summation every
    /// k steps.
    pub shepard_every: Option<u32>,
    /// The float type of the pair loop's arithmetic.
    pub precision: Precision,
}

/// Everything the engine needs besides the initial particles: the domain in `D` dimensions,
/// and the scene's dimension-free numerics and terms as they are.
#[derive(Debug, Clone, PartialEq)]
pub struct Config<const D: usize> {
    pub domain: Domain<D>,
    pub numerics: Numerics,
    pub terms: Terms,
}
