//! The validated case: plain Rust types whose invariants hold by construction.
//!
//! A [`Case`] is only made by [`crate::validate_case`] (or [`crate::parse_case`]): the structs
//! are `#[non_exhaustive]`, so their public fields can be read but not assembled outside this
//! crate. Once you hold a `Case`:
//! - every number is finite, every vector has `dimension` entries;
//! - the domain and every block box are non-empty, every box lies inside the domain and no two
//!   boxes overlap;
//! - every block's extent is a whole number of spacings (`counts`), and the total particle
//!   count is within [`Limits::max_particles`];
//! - every default is resolved (`eta` per kernel, `dt_min`, `frame_interval`, the reference
//!   region).

/// Server- or caller-imposed limits on what a case may ask for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Largest total number of particles. Default: 20 000 000.
    pub max_particles: usize,
    /// Largest `time.max_steps`. Default: 100 000 000.
    pub max_steps: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_particles: 20_000_000,
            max_steps: 100_000_000,
        }
    }
}

/// A validated simulation case.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Case {
    /// Name, 1 to 128 characters from `A-Z a-z 0-9 _ . -`.
    pub name: String,
    /// Number of space dimensions, 1 to 3.
    pub dimension: usize,
    /// The simulation box.
    pub domain: Domain,
    /// Blocks of particles, at least one.
    pub blocks: Vec<Block>,
    /// Physical model.
    pub physics: Physics,
    /// SPH numerics.
    pub sph: Sph,
    /// Time control.
    pub time: Time,
    /// Recording.
    pub output: Output,
    /// Exact solution to compare with, if any.
    pub reference: Option<Reference>,
}

impl Case {
    /// Total number of fluid particles over all blocks.
    pub fn particle_count(&self) -> usize {
        self.blocks.iter().map(Block::particle_count).sum()
    }
}

/// The simulation box, `min[i] < max[i]` on every axis.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Domain {
    /// Lower corner.
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
    /// Boundary condition per axis.
    pub boundaries: Vec<Boundary>,
}

/// Boundary condition on one axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// Wrap around to the opposite face.
    Periodic,
    /// Reflecting solid wall at both faces.
    Wall,
}

/// A block of particles on a regular lattice.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Block {
    /// Lower corner of the box.
    pub min: Vec<f64>,
    /// Upper corner of the box.
    pub max: Vec<f64>,
    /// Lattice spacing, > 0.
    pub spacing: f64,
    /// Lattice points per axis, each ≥ 1: `(max − min)/spacing`, a whole number.
    pub counts: Vec<usize>,
    /// Initial density, > 0.
    pub density: f64,
    /// Initial thermodynamic state.
    pub initial: Thermo,
    /// Initial velocity.
    pub velocity: Vec<f64>,
}

impl Block {
    /// Number of particles in the block: the product of `counts`.
    pub fn particle_count(&self) -> usize {
        self.counts.iter().product()
    }

    /// Mass of each particle of the block: `density·spacing^d`.
    pub fn particle_mass(&self) -> f64 {
        self.density * self.spacing.powi(self.counts.len() as i32)
    }

    /// Position of lattice point `index` (one index per axis): `min + (i + 1/2)·spacing`.
    pub fn position(&self, index: &[usize]) -> Vec<f64> {
        self.min
            .iter()
            .zip(index)
            .map(|(lo, &i)| lo + (i as f64 + 0.5) * self.spacing)
            .collect()
    }
}

/// The initial thermodynamic state of a block, besides its density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Thermo {
    /// Initial pressure, > 0.
    Pressure(f64),
    /// Initial specific internal energy, > 0.
    InternalEnergy(f64),
}

/// The physical model.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Physics {
    /// Equation of state.
    pub eos: Eos,
    /// Artificial viscosity.
    pub viscosity: Viscosity,
    /// Artificial conductivity.
    pub conductivity: Conductivity,
    /// Uniform gravity, `dimension` entries, if any.
    pub gravity: Option<Vec<f64>>,
}

/// Equation of state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Eos {
    /// Ideal gas `p = (γ − 1)ρu`, γ > 1.
    IdealGas {
        /// Adiabatic index, > 1.
        gamma: f64,
    },
}

/// Artificial viscosity; every coefficient ≥ 0, every ε > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Viscosity {
    /// None.
    None,
    /// Monaghan (1992).
    Monaghan1992 {
        /// Linear coefficient.
        alpha: f64,
        /// Quadratic coefficient.
        beta: f64,
        /// Softening.
        epsilon: f64,
    },
    /// Cleary (1998).
    Cleary1998 {
        /// Coefficient.
        alpha: f64,
        /// Softening.
        epsilon: f64,
    },
    /// Monaghan (1997), signal-velocity form.
    Monaghan1997 {
        /// Coefficient.
        alpha: f64,
        /// Signal-velocity coefficient.
        beta: f64,
    },
}

/// Artificial conductivity; coefficients ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Conductivity {
    /// None.
    None,
    /// Price (2008).
    Price2008 {
        /// Coefficient.
        alpha_u: f64,
    },
}

/// SPH numerics.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Sph {
    /// Smoothing kernel.
    pub kernel: Kernel,
    /// `h = eta·(m/ρ)^(1/d)`, in [0.5, 4]; the kernel's default when the case gave none.
    pub eta: f64,
    /// `true`: h solved with the density each step; `false`: h fixed at its t = 0 value.
    pub adaptive_h: bool,
    /// Relative tolerance of the h iteration, in (0, 0.1].
    pub h_tolerance: f64,
    /// Density estimate.
    pub density: DensityMethod,
    /// Shepard-normalise the summation density.
    pub shepard: bool,
    /// Time integrator.
    pub integrator: Integrator,
}

/// Smoothing kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// M4 cubic B-spline.
    CubicSpline,
    /// M6 quintic B-spline.
    QuinticSpline,
    /// Wendland C2.
    WendlandC2,
    /// Wendland C4.
    WendlandC4,
}

impl Kernel {
    /// The η used when the case gives none.
    pub fn default_eta(self) -> f64 {
        match self {
            Kernel::CubicSpline => 1.2,
            Kernel::QuinticSpline => 1.0,
            Kernel::WendlandC2 => 1.3,
            Kernel::WendlandC4 => 1.5,
        }
    }
}

/// Density estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DensityMethod {
    /// Kernel summation.
    Summation,
    /// Continuity equation.
    Continuity,
}

/// Time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Drift–kick–drift velocity Verlet.
    VerletDkd,
    /// Kick–drift–kick leapfrog.
    LeapfrogKdk,
}

/// Time control.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Time {
    /// End time, > 0.
    pub end: f64,
    /// Courant factor, in (0, 1].
    pub cfl: f64,
    /// Acceleration-limit factor, in (0, 1].
    pub acceleration_factor: f64,
    /// Fixed step in (0, end], if any.
    pub fixed_dt: Option<f64>,
    /// Smallest allowed step, in (0, end).
    pub dt_min: f64,
    /// Step budget, in [1, Limits::max_steps].
    pub max_steps: u64,
}

/// Recording.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Output {
    /// Simulation time between frames, > 0.
    pub frame_interval: f64,
}

/// An exact solution to compare with.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// A Riemann problem along one axis.
    ShockTube {
        /// Diaphragm position, strictly inside the domain along `axis`.
        diaphragm: f64,
        /// Tube axis, < dimension.
        axis: usize,
        /// State below the diaphragm.
        left: RiemannState,
        /// State above the diaphragm.
        right: RiemannState,
        /// `[from, to]` inside the domain along `axis`, from < to.
        region: [f64; 2],
    },
}

/// A uniform gas state; density and pressure > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiemannState {
    /// Density.
    pub density: f64,
    /// Velocity along the tube.
    pub velocity: f64,
    /// Pressure.
    pub pressure: f64,
}
