//! Sampling the probes of a run at its current state, on a copy of the simulation evaluated
//! afresh at the current positions (the run's own state is left as it is, so a run samples
//! nothing unless it has probes and gets the same steps either way).

use crate::cancel::Cancel;
use crate::error::EngineError;
use crate::forces;
use crate::probe::{self, Probe, ProbeValue};

use super::Simulation;

impl<const D: usize> Simulation<D> {
    /// Every probe of `probes` at the current time.
    pub fn sample_probes(
        &self,
        probes: &[Probe],
        cancel: Cancel<'_>,
    ) -> Result<Vec<ProbeValue>, EngineError> {
        let mut s = self.clone();
        s.update_density(cancel)?;
        let vel = s.velocities_with_ghosts();
        s.update_forces(&vel, cancel);
        cancel.check(s.step)?;
        let grid = s.grid.as_ref().expect("grid built by update_density");
        let kernel = s.cfg.numerics.kernel;
        let bodies: Vec<(u32, [f64; 3])> = probes
            .iter()
            .filter_map(|q| match q {
                Probe::Force { body, centre } => Some((*body, *centre)),
                _ => None,
            })
            .collect();
        let field = probe::Field::new(&s.p, grid, kernel);
        let mut forces = if bodies.is_empty() {
            Vec::new()
        } else {
            forces::body_forces(
                &s.p,
                &vel,
                grid,
                kernel,
                &s.cfg.terms,
                &s.wall_body,
                &bodies,
            )
        }
        .into_iter();
        Ok(probes
            .iter()
            .map(|q| match q {
                Probe::Point { at } => ProbeValue::Point(probe::point(&field, at)),
                Probe::Line { from, to, points } => ProbeValue::Line(
                    probe::line_points(from, to, *points)
                        .iter()
                        .map(|x| probe::point(&field, x))
                        .collect(),
                ),
                Probe::WaveGauge {
                    at,
                    up,
                    reach,
                    step,
                } => ProbeValue::WaveGauge(probe::surface(&field, (at, up, *reach, *step))),
                Probe::Force { .. } => {
                    ProbeValue::Force(forces.next().expect("one sum per force probe"))
                }
            })
            .collect())
    }
}
