//! Errors of a shock-tube run against the exact Riemann solution: the particle mean of
//! `|q − q_exact(x)|` for ρ, v, P and u over the particles whose coordinate along the tube lies
//! in the measuring region (in 2D/3D this is the average over the cross-section too), and the
//! position of the shock front.

use super::riemann::{ExactRiemann, Wave};
use crate::scene::Frame;

/// A shock tube along `axis` with the diaphragm at `diaphragm`.
#[derive(Debug, Clone)]
pub struct ShockTube {
    pub exact: ExactRiemann,
    pub axis: usize,
    pub diaphragm: f64,
    /// Errors are measured for `region[0] ≤ x ≤ region[1]`.
    pub region: [f64; 2],
}

/// L1 (particle mean) and L∞ errors, and the shock front position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShockTubeErrors {
    pub t: f64,
    pub particles: usize,
    pub l1_density: f64,
    pub l1_velocity: f64,
    pub l1_pressure: f64,
    pub l1_internal_energy: f64,
    pub linf_density: f64,
    /// Where the density falls through the middle of its jump at the right-moving shock
    /// (`None` if the right wave is not a shock or no particle is past it).
    pub shock_position: Option<f64>,
    pub exact_shock_position: Option<f64>,
}

impl ShockTube {
    /// Errors of `frame` at its time.
    pub fn errors(&self, frame: &Frame) -> ShockTubeErrors {
        let (t, ax, gamma) = (frame.t, self.axis, self.exact.gamma());
        let mut sums = [0.0; 4];
        let mut linf: f64 = 0.0;
        let mut count = 0usize;
        for i in 0..frame.x.len() {
            let x = frame.x[i][ax];
            if x < self.region[0] || x > self.region[1] {
                continue;
            }
            let e = self.exact.at(x, t, self.diaphragm);
            let d_rho = (frame.rho[i] - e.density).abs();
            sums[0] += d_rho;
            sums[1] += (frame.v[i][ax] - e.velocity).abs();
            sums[2] += (frame.p[i] - e.pressure).abs();
            sums[3] += (frame.u[i] - e.internal_energy(gamma)).abs();
            linf = linf.max(d_rho);
            count += 1;
        }
        let n = count.max(1) as f64;
        let (shock_position, exact_shock_position) = match self.exact.right_wave() {
            Wave::Shock { speed } => {
                // The undisturbed right state is the solution far to the right.
                let rho_right = self.exact.sample(f64::MAX).density;
                let mid = 0.5 * (self.exact.star_density_right() + rho_right);
                (self.front(frame, mid), Some(self.diaphragm + speed * t))
            }
            Wave::Rarefaction { .. } => (None, None),
        };
        ShockTubeErrors {
            t,
            particles: count,
            l1_density: sums[0] / n,
            l1_velocity: sums[1] / n,
            l1_pressure: sums[2] / n,
            l1_internal_energy: sums[3] / n,
            linf_density: linf,
            shock_position,
            exact_shock_position,
        }
    }

    /// The front where the particle density, scanned from the right, first rises above `mid`,
    /// interpolated linearly between the two particles that bracket it.
    fn front(&self, frame: &Frame, mid: f64) -> Option<f64> {
        let ax = self.axis;
        let mut pts: Vec<(f64, f64)> = (0..frame.x.len())
            .map(|i| (frame.x[i][ax], frame.rho[i]))
            .filter(|&(x, _)| x > self.diaphragm)
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let k = pts.iter().rposition(|&(_, r)| r > mid)?;
        let (x0, r0) = pts[k];
        match pts.get(k + 1) {
            Some(&(x1, r1)) if r0 != r1 => Some(x0 + (r0 - mid) / (r0 - r1) * (x1 - x0)),
            _ => Some(x0),
        }
    }
}

impl ShockTube {
    /// L1 error of the cross-section-averaged density: particles are binned along the tube in
    /// slabs `bin` wide, each slab's mean density is compared with the exact density at the
    /// slab's mean position, and the slabs are weighted by their particle counts. In 1D with a
    /// bin narrower than the spacing this is the particle-mean L1.
    pub fn cross_section_l1_density(&self, frame: &Frame, bin: f64) -> f64 {
        use std::collections::BTreeMap;
        let ax = self.axis;
        let mut slabs: BTreeMap<i64, (usize, f64, f64)> = BTreeMap::new();
        for i in 0..frame.x.len() {
            let x = frame.x[i][ax];
            if x < self.region[0] || x > self.region[1] {
                continue;
            }
            let e = slabs
                .entry(((x - self.region[0]) / bin).floor() as i64)
                .or_default();
            e.0 += 1;
            e.1 += x;
            e.2 += frame.rho[i];
        }
        let (mut err, mut count) = (0.0, 0usize);
        for (n, sx, srho) in slabs.into_values() {
            let exact = self
                .exact
                .at(sx / n as f64, frame.t, self.diaphragm)
                .density;
            err += (srho - n as f64 * exact).abs();
            count += n;
        }
        err / count.max(1) as f64
    }
}
