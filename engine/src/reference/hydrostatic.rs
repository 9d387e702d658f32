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

/// One slab of the measured pressure profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureBin {
    /// Mean height (along the axis) of the slab's particles.
    pub z: f64,
    /// Mean pressure of the slab's particles.
    pub p: f64,
    /// Mean of the exact pressure at the particles' heights.
    pub exact: f64,
    pub count: usize,
}

impl Hydrostatic {
    /// The exact pressure at height `z`, `ρ0 |g| (surface − z)`.
    pub fn pressure(&self, z: f64) -> f64 {
        self.rho0 * self.g * (self.surface - z)
    }

    /// The bottom pressure `ρ0 |g| H`, the scale of the profile error.
    pub fn bottom_pressure(&self) -> f64 {
        self.pressure(self.bottom)
    }

    /// The horizontally averaged pressure profile of `frame`, in `slabs` equal slabs from the
    /// bottom to the surface; empty slabs (and particles outside the column) are left out.
    pub fn profile(&self, frame: &Frame, slabs: usize) -> Vec<PressureBin> {
        let depth = self.surface - self.bottom;
        let mut bins = vec![
            PressureBin {
                z: 0.0,
                p: 0.0,
                exact: 0.0,
                count: 0
            };
            slabs
        ];
        for (x, &p) in frame.x.iter().zip(frame.p.iter()) {
            let z = x[self.axis];
            let k = ((z - self.bottom) / depth * slabs as f64).floor();
            if k >= 0.0 && (k as usize) < slabs {
                let b = &mut bins[k as usize];
                b.z += z;
                b.p += p;
                b.exact += self.pressure(z);
                b.count += 1;
            }
        }
        bins.into_iter()
            .filter(|b| b.count > 0)
            .map(|b| {
                let n = b.count as f64;
                PressureBin {
                    z: b.z / n,
                    p: b.p / n,
                    exact: b.exact / n,
                    count: b.count,
                }
            })
            .collect()
    }

    /// Profile and speed errors of `frame`, in `slabs` slabs from bottom to surface.
    pub fn errors(&self, frame: &Frame, slabs: usize) -> HydrostaticErrors {
        let depth = self.surface - self.bottom;
        let scale = self.bottom_pressure();
        let profile = self
            .profile(frame, slabs)
            .iter()
            .map(|b| (b.p - b.exact).abs() / scale)
            .fold(0.0, f64::max);
        let vmax = frame
            .v
            .iter()
            .map(|v| v.iter().map(|c| c * c).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        HydrostaticErrors {
            profile,
            max_speed: vmax / (self.g * depth).sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exact_column_has_no_profile_error_and_a_bias_shows_in_its_slab() {
        let column = Hydrostatic {
            rho0: 1000.0,
            g: 9.81,
            surface: 1.5,
            bottom: 0.5,
            axis: 1,
        };
        let mut frame = Frame::default();
        for i in 0..4 {
            for j in 0..20 {
                let z = 0.5 + (j as f64 + 0.5) * 0.05;
                frame.x.to_mut().push([i as f64 * 0.05, z, 0.0]);
                frame.v.to_mut().push([0.0; 3]);
                frame.p.to_mut().push(column.pressure(z));
            }
        }
        let bins = column.profile(&frame, 10);
        assert_eq!(bins.len(), 10);
        assert!(bins
            .iter()
            .all(|b| b.count == 8 && (b.p - b.exact).abs() < 1e-9));
        // Slab means: the mean height of the slab's two rows, and the pressure there.
        assert!((bins[0].z - 0.55).abs() < 1e-12, "{}", bins[0].z);
        assert!((bins[0].exact - column.pressure(0.55)).abs() < 1e-9);
        assert_eq!(column.errors(&frame, 10).profile, 0.0);
        // One particle 8 % of ρ0 g H high: 1 % on its slab of 8.
        frame.p.to_mut()[0] += 0.08 * column.bottom_pressure();
        let e = column.errors(&frame, 10);
        assert!((e.profile - 0.01).abs() < 1e-12, "{}", e.profile);
    }
}
