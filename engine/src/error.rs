//! Why a simulation stopped early. Every variant names the step, and where it makes sense the
//! particle and the quantity, so a failure is never silent garbage.

/// An engine failure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    #[error("step {step}: particle {particle} has a non-finite {quantity} ({value})")]
    NonFinite {
        step: u64,
        particle: usize,
        quantity: &'static str,
        value: f64,
    },
    #[error(
        "step {step}: unstable: particle {particle} has a non-physical {quantity} ({value}); \
         try a smaller time step or Courant number"
    )]
    Unphysical {
        step: u64,
        particle: usize,
        quantity: &'static str,
        value: f64,
    },
    /// A detector of `stability.rs` saw the run blow up while its numbers were still finite.
    #[error("step {step}: unstable ({quantity}): {reason}")]
    Unstable {
        step: u64,
        quantity: &'static str,
        reason: String,
    },
    #[error(
        "step {step}: unstable: the time step {dt:e} fell below the floor {floor:e} \
         (set by particle {particle} through the {limiter} limit)"
    )]
    TimestepCollapse {
        step: u64,
        dt: f64,
        floor: f64,
        particle: usize,
        limiter: &'static str,
    },
    #[error(
        "step {step}: the smoothing length of particle {particle} did not converge \
         ({iterations} Newton–Raphson iterations, h = {h}); when h collapses towards 0 the \
         kernel support reaches too few neighbours: raise sph.eta"
    )]
    SmoothingLength {
        step: u64,
        particle: usize,
        iterations: usize,
        h: f64,
    },
    #[error(
        "step {step}: the kernel support {support} exceeds half the periodic width {width} \
         along axis {axis}; use more particles across the axis or a smaller eta"
    )]
    PeriodicTooNarrow {
        step: u64,
        axis: usize,
        support: f64,
        width: f64,
    },
    #[error(
        "step {step}: particle {particle} left the domain along axis {axis} (at {position}): \
         {how}"
    )]
    Leak {
        step: u64,
        particle: usize,
        axis: usize,
        /// Through what: the axis's wall particles, or an open face.
        how: &'static str,
        position: f64,
    },
    /// A sum over the particles (an energy, a momentum, the mass) overflowed or became NaN
    /// while every particle's own values were finite.
    #[error(
        "step {step}: the {quantity} is not finite ({value}): a sum over the particles \
         overflowed; check the scales of the case (densities, speeds, the equation of state)"
    )]
    NonFiniteDiagnostic {
        step: u64,
        quantity: &'static str,
        value: f64,
    },
    /// The caller's [`crate::Cancel`] hook asked the run to stop.
    #[error("cancelled at step {step}")]
    Cancelled { step: u64 },
    #[error("the step limit {max_steps} was reached at t = {t} before the end time {end}")]
    StepLimit { max_steps: u64, t: f64, end: f64 },
    #[error("invalid scene: {0}")]
    InvalidScene(String),
}
