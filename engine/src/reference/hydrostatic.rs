//! The hydrostatic tank (Adami et al. 2012): a liquid at rest under gravity has
//! `p = ρ0 |g| (H − z)` and no velocity. The error of a run is measured on the horizontally
//! averaged pressure profile, in slabs along the gravity axis, relative to the bottom pressure
//! `ρ0 |g| H`.

use crate::scene::Frame;

/// A liquid column with its free surface at `surface` along `axis` (gravity along −axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hydrostatic {
    pub rho0: f64,
    pub g: f64,
    pub surface: f64,
    /// The bottom of the column.
    pub bottom: f64,
    pub axis: usize,
}

/// Errors of a frame against the hydrostatic state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydrostaticErrors {
    /// Largest |mean(p − p_exact)| over the slabs, divided by ρ0 |g| H.
    pub profile: f64,
    /// Largest particle speed, divided by sqrt(|g| H).
    pub max_speed: f64,
}

impl Hydrostatic {
    /// Profile and speed errors of `frame`, in `slabs` slabs from bottom to surface.
    pub fn errors(&self, frame: &Frame, slabs: usize) -> HydrostaticErrors {
        let depth = self.surface - self.bottom;
        let scale = self.rho0 * self.g * depth;
        let mut sum = vec![0.0; slabs];
        let mut count = vec![0usize; slabs];
        let mut vmax: f64 = 0.0;
        for i in 0..frame.x.len() {
            let z = frame.x[i][self.axis];
            let speed = frame.v[i].iter().map(|c| c * c).sum::<f64>().sqrt();
            vmax = vmax.max(speed);
            let k = ((z - self.bottom) / depth * slabs as f64).floor();
            if k >= 0.0 && (k as usize) < slabs {
                let exact = self.rho0 * self.g * (self.surface - z);
                sum[k as usize] += frame.p[i] - exact;
                count[k as usize] += 1;
            }
        }
        let profile = (0..slabs)
            .filter(|&k| count[k] > 0)
            .map(|k| (sum[k] / count[k] as f64).abs() / scale)
            .fold(0.0, f64::max);
        HydrostaticErrors {
            profile,
            max_speed: vmax / (self.g * depth).sqrt(),
        }
    }
}
