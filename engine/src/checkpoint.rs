//! What a checkpoint holds of a simulation, listed once. [`Simulation::visit_state`] walks every
//! value that the next step depends on and hands each, by name, to a [`StateVisitor`]: a writer
//! reads them, a reader fills them in. One list for both, so that the two cannot drift apart.
//! The engine knows nothing of the bytes; the runner's `checkpoint/` writes and reads them.
//!
//! What is not listed is rebuilt identically by [`Simulation::new`] from the same case (the
//! configuration, the energy watch's initial energy) or before it is next read (the mirror
//! ghosts and the neighbour grid, rebuilt by every density evaluation): a simulation built from
//! its case and then restored steps on bit for bit as the one that wrote the checkpoint.

use crate::error::EngineError;
use crate::particles::Vector;
use crate::physics::TermStates;
use crate::simulation::Simulation;
use crate::timestep::StepLimit;

/// Receives the state, value by value, in a fixed order. A writer reads each value; a reader
/// replaces it (and may leave it as it is, for a value its source lacks).
pub trait StateVisitor {
    /// A real number.
    fn real(&mut self, name: &str, value: &mut f64) -> Result<(), EngineError>;
    /// A count or index.
    fn count(&mut self, name: &str, value: &mut u64) -> Result<(), EngineError>;
    /// An array of reals; `width` reals per particle (a vector's dimension, or 1).
    fn reals(&mut self, name: &str, width: usize, values: &mut Vec<f64>)
        -> Result<(), EngineError>;
    /// An array of indices or counts.
    fn indices(&mut self, name: &str, values: &mut Vec<u32>) -> Result<(), EngineError>;
}

/// The limits a step may be set by, by their index in a checkpoint.
const LIMITERS: [&str; 4] = ["cfl", "acceleration", "viscous", "fixed"];

/// An array of vectors through the visitor, as `D` reals per particle.
pub fn visit_vectors<const D: usize>(
    visitor: &mut dyn StateVisitor,
    name: &str,
    values: &mut Vec<Vector<D>>,
) -> Result<(), EngineError> {
    let mut flat: Vec<f64> = values.iter().flat_map(|v| v.iter().copied()).collect();
    visitor.reals(name, D, &mut flat)?;
    if !flat.len().is_multiple_of(D) {
        return Err(bad(format!(
            "{name} holds {} reals, not a multiple of {D}",
            flat.len()
        )));
    }
    *values = flat
        .chunks_exact(D)
        .map(Vector::from_column_slice)
        .collect();
    Ok(())
}

fn bad(detail: String) -> EngineError {
    EngineError::InvalidScene(format!("checkpoint: {detail}"))
}

impl<const D: usize> Simulation<D> {
    /// Walks the state the next step depends on (see the module's comment). Ghosts are dropped
    /// first: the next density evaluation rebuilds them from the fluid and wall particles.
    /// After a reader, the lengths of the arrays are checked against the particle counts.
    pub fn visit_state(&mut self, visitor: &mut dyn StateVisitor) -> Result<(), EngineError> {
        self.p.remove_ghosts();
        self.grid = None;
        visitor.count("step", &mut self.step)?;
        visitor.real("t", &mut self.t)?;
        visitor.real("last_dt", &mut self.last_dt)?;
        visit_limit(visitor, &mut self.next)?;
        visitor.real("band", &mut self.band)?;
        let p = &mut self.p;
        let mut counts = [p.n_real as u64, p.n_wall as u64];
        visitor.count("n_fluid", &mut counts[0])?;
        visitor.count("n_wall", &mut counts[1])?;
        if counts != [p.n_real as u64, p.n_wall as u64] {
            return Err(bad(format!(
                "{} fluid and {} wall particles, the case has {} and {}",
                counts[0], counts[1], p.n_real, p.n_wall
            )));
        }
        visit_vectors(visitor, "x", &mut p.x)?;
        visit_vectors(visitor, "v", &mut p.v)?;
        visit_vectors(visitor, "a", &mut p.a)?;
        visitor.reals("m", 1, &mut p.m)?;
        visitor.reals("rho", 1, &mut p.rho)?;
        visitor.reals("p", 1, &mut p.p)?;
        visitor.reals("c", 1, &mut p.c)?;
        visitor.reals("u", 1, &mut p.u)?;
        visitor.reals("du", 1, &mut p.du)?;
        visitor.reals("h", 1, &mut p.h)?;
        visitor.reals("omega", 1, &mut p.omega)?;
        visitor.reals("drho", 1, &mut p.drho)?;
        visitor.indices("neighbours", &mut p.neighbours)?;
        visitor.reals("v_sig", 1, &mut p.v_sig)?;
        visit_vectors(visitor, "v_wall", &mut p.v_wall)?;
        p.states.visit(visitor)?;
        self.check_restored_lengths()
    }

    /// Refuses a restored state whose arrays do not fit its particle counts, so that a checkpoint
    /// of another scene (or a damaged one that passed its checksum) cannot index out of bounds.
    fn check_restored_lengths(&self) -> Result<(), EngineError> {
        let p = &self.p;
        let (n, all) = (p.n_real, p.n_persistent());
        let expect = |name: &str, len: usize, want: &[usize]| {
            if want.contains(&len) {
                Ok(())
            } else {
                Err(bad(format!("{name} has {len} entries, expected {want:?}")))
            }
        };
        expect("x", p.x.len(), &[all])?;
        expect("v", p.v.len(), &[all])?;
        expect("a", p.a.len(), &[n])?;
        expect("m", p.m.len(), &[all])?;
        expect("rho", p.rho.len(), &[all])?;
        expect("p", p.p.len(), &[all])?;
        expect("c", p.c.len(), &[all])?;
        expect("u", p.u.len(), &[0, all])?;
        expect("du", p.du.len(), &[0, n])?;
        expect("h", p.h.len(), &[all])?;
        expect("omega", p.omega.len(), &[0, all])?;
        expect("drho", p.drho.len(), &[0, n])?;
        expect("neighbours", p.neighbours.len(), &[n, all])?;
        expect("v_sig", p.v_sig.len(), &[n, all])?;
        expect("v_wall", p.v_wall.len(), &[0, p.n_wall])?;
        p.states.check_lengths(n, all).map_err(bad)?;
        if !(self.t.is_finite() && self.last_dt.is_finite() && self.next.particle < n.max(1)) {
            return Err(bad(format!(
                "t = {}, last dt = {}, limiting particle {}",
                self.t, self.last_dt, self.next.particle
            )));
        }
        Ok(())
    }
}

/// The next step's limit: its dt, particle and the index of its limiter.
fn visit_limit(visitor: &mut dyn StateVisitor, next: &mut StepLimit) -> Result<(), EngineError> {
    visitor.real("next_dt", &mut next.dt)?;
    let mut particle = next.particle as u64;
    visitor.count("next_particle", &mut particle)?;
    next.particle = usize::try_from(particle).map_err(|_| bad("next_particle".into()))?;
    let mut limiter = LIMITERS
        .iter()
        .position(|l| *l == next.limiter)
        .unwrap_or(0) as u64;
    visitor.count("next_limiter", &mut limiter)?;
    next.limiter = LIMITERS
        .get(limiter as usize)
        .ok_or_else(|| bad(format!("limiter {limiter} is none of {LIMITERS:?}")))?;
    Ok(())
}

impl<const D: usize> TermStates<D> {
    /// [`crate::physics::state::TermState::visit`] of every state, its names prefixed with its
    /// field's.
    pub fn visit(&mut self, visitor: &mut dyn StateVisitor) -> Result<(), EngineError> {
        use crate::physics::state::TermState;
        if let Some(s) = &mut self.viscosity_switch {
            TermState::<D>::visit(s, &mut Prefixed::new("viscosity_switch", visitor))?;
        }
        if let Some(s) = &mut self.conductivity_switch {
            TermState::<D>::visit(s, &mut Prefixed::new("conductivity_switch", visitor))?;
        }
        if let Some(s) = &mut self.xsph {
            s.visit(&mut Prefixed::new("xsph", visitor))?;
        }
        if let Some(s) = &mut self.transport {
            s.visit(&mut Prefixed::new("transport", visitor))?;
        }
        if let Some(s) = &mut self.edac {
            TermState::<D>::visit(s, &mut Prefixed::new("edac", visitor))?;
        }
        Ok(())
    }

    /// Whether every state's arrays fit the particle counts ([`TermState::lengths_fit`]),
    /// naming the first that does not.
    pub fn check_lengths(&self, n_fluid: usize, n_persistent: usize) -> Result<(), String> {
        use crate::physics::state::TermState;
        let fits = [
            (
                "viscosity_switch",
                self.viscosity_switch
                    .as_ref()
                    .map(|s| TermState::<D>::lengths_fit(s, n_fluid, n_persistent)),
            ),
            (
                "conductivity_switch",
                self.conductivity_switch
                    .as_ref()
                    .map(|s| TermState::<D>::lengths_fit(s, n_fluid, n_persistent)),
            ),
            (
                "xsph",
                self.xsph
                    .as_ref()
                    .map(|s| s.lengths_fit(n_fluid, n_persistent)),
            ),
            (
                "transport",
                self.transport
                    .as_ref()
                    .map(|s| s.lengths_fit(n_fluid, n_persistent)),
            ),
            (
                "edac",
                self.edac
                    .as_ref()
                    .map(|s| TermState::<D>::lengths_fit(s, n_fluid, n_persistent)),
            ),
        ];
        match fits.iter().find(|(_, fit)| *fit == Some(false)) {
            Some((name, _)) => Err(format!("the arrays of {name} do not fit the particles")),
            None => Ok(()),
        }
    }
}

/// A visitor that names every value `prefix.name`.
struct Prefixed<'a> {
    prefix: &'static str,
    inner: &'a mut dyn StateVisitor,
}

impl<'a> Prefixed<'a> {
    fn new(prefix: &'static str, inner: &'a mut dyn StateVisitor) -> Self {
        Prefixed { prefix, inner }
    }
    fn name(&self, name: &str) -> String {
        format!("{}.{name}", self.prefix)
    }
}

impl StateVisitor for Prefixed<'_> {
    fn real(&mut self, name: &str, value: &mut f64) -> Result<(), EngineError> {
        let name = self.name(name);
        self.inner.real(&name, value)
    }
    fn count(&mut self, name: &str, value: &mut u64) -> Result<(), EngineError> {
        let name = self.name(name);
        self.inner.count(&name, value)
    }
    fn reals(
        &mut self,
        name: &str,
        width: usize,
        values: &mut Vec<f64>,
    ) -> Result<(), EngineError> {
        let name = self.name(name);
        self.inner.reals(&name, width, values)
    }
    fn indices(&mut self, name: &str, values: &mut Vec<u32>) -> Result<(), EngineError> {
        let name = self.name(name);
        self.inner.indices(&name, values)
    }
}
