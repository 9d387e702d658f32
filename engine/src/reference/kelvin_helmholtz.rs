//! The Kelvin–Helmholtz instability of two shear layers in a periodic 2D box: the initial field,
//! the linear growth rate of the seeded mode, and the mode's amplitude measured from particles.
//!
//! Field (Robertson et al. 2010 and McNally et al. 2012 with a tanh profile at density ratio 1):
//! the middle half of a box of width L and height H moves at +Δv/2, the rest at −Δv/2,
//! `v_x = (Δv/2) [tanh((y − y1)/a) − tanh((y − y2)/a) − 1]`, `y1 = y0 + H/4`, `y2 = y0 + 3H/4`,
//! and one mode is seeded everywhere, `v_y = A sin k(x − x0)`, `k = 2πn/L` (divergence-free).
//!
//! Growth rate: each layer is the tanh layer of [`super::shear_layer_stability`] with
//! U0 = Δv/2, solved with compressibility at the gas's sound speed. For `a = 0` it is the sheet,
//! `σ = k Δv/2` (incompressible: `k Δv √(ρ1ρ2)/(ρ1+ρ2)` at ρ1 = ρ2). The other layer, H/2 away,
//! is neglected: its field decays as `e^{−kH/2}` (4 % at k = 2π, H = 1) and couples the two
//! layers' modes into a pair whose rates differ from the single layer's by that order.
//!
//! Amplitude (McNally et al. 2012, ApJS 201:18, eqs. 4–7): with `V_i = m_i/ρ_i` and `d_i` the
//! distance of particle i from its nearer layer,
//! `s = Σ v_y V sin(kx) e^{−k d}`, `c = Σ v_y V cos(kx) e^{−k d}`, `D = Σ V e^{−k d}`,
//! `M = 2 √((s/D)² + (c/D)²)`; the seed alone gives M = A.

use std::f64::consts::PI;

use super::shear_layer_stability::tanh_layer_growth_rate;
use crate::scene::Frame;

/// Two shear layers across a 2D box with one seeded mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShearLayers {
    /// Δv between the streams.
    pub speed_difference: f64,
    /// a, the tanh half-thickness of each layer (0: sharp).
    pub thickness: f64,
    /// A, the amplitude of the seeded v_y.
    pub seed_amplitude: f64,
    /// n, the seeded mode's number of wavelengths across the box.
    pub seed_modes: u32,
    /// The box's lower corner (x0, y0).
    pub origin: [f64; 2],
    /// The box's width L and height H.
    pub size: [f64; 2],
}

impl ShearLayers {
    /// k = 2πn/L of the seeded mode.
    pub fn wavenumber(&self) -> f64 {
        2.0 * PI * f64::from(self.seed_modes) / self.size[0]
    }

    /// The layers' heights y1 < y2.
    pub fn layers(&self) -> [f64; 2] {
        let [y0, h] = [self.origin[1], self.size[1]];
        [y0 + 0.25 * h, y0 + 0.75 * h]
    }

    /// The initial velocity at `x`.
    pub fn velocity(&self, x: [f64; 2]) -> [f64; 2] {
        let [y1, y2] = self.layers();
        let step = |d: f64| {
            if self.thickness > 0.0 {
                (d / self.thickness).tanh()
            } else {
                d.signum()
            }
        };
        let vx = 0.5 * self.speed_difference * (step(x[1] - y1) - step(x[1] - y2) - 1.0);
        let vy = self.seed_amplitude * (self.wavenumber() * (x[0] - self.origin[0])).sin();
        [vx, vy]
    }

    /// Distance from `y` to the nearer layer, across the periodic boundary too.
    fn layer_distance(&self, y: f64) -> f64 {
        let h = self.size[1];
        self.layers()
            .iter()
            .map(|l| {
                let d = (y - l).rem_euclid(h);
                d.min(h - d)
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// The seeded mode's linear growth and its measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KelvinHelmholtz {
    pub layers: ShearLayers,
    /// The gas's sound speed (∞: incompressible).
    pub sound_speed: f64,
    /// The linear phase `[t0, t1]` over which the measured rate is fitted.
    pub linear_phase: [f64; 2],
}

/// A run's growth against the linear rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KelvinHelmholtzErrors {
    /// `(σ_fit − σ)/σ`.
    pub growth_rate_error: f64,
    /// σ_fit, the least-squares slope of ln M over the linear phase.
    pub measured_rate: f64,
    /// σ, the linear rate.
    pub linear_rate: f64,
    /// Frames in the fit.
    pub samples: usize,
}

impl KelvinHelmholtz {
    /// σ of the seeded mode (1/s); NaN if the layer is stable (supersonic).
    pub fn linear_growth_rate(&self) -> f64 {
        let l = &self.layers;
        tanh_layer_growth_rate(
            l.wavenumber(),
            0.5 * l.speed_difference,
            l.thickness,
            self.sound_speed,
        )
        .unwrap_or(f64::NAN)
    }

    /// M of `frame`: McNally et al.'s Fourier integral of v_y (module doc).
    pub fn mode_amplitude(&self, frame: &Frame) -> f64 {
        let l = &self.layers;
        let k = l.wavenumber();
        let (mut s, mut c, mut d) = (0.0, 0.0, 0.0);
        for i in 0..frame.x.len() {
            let volume = frame.m[i] / frame.rho[i];
            let w = volume * (-k * l.layer_distance(frame.x[i][1])).exp();
            let phase = k * (frame.x[i][0] - l.origin[0]);
            s += frame.v[i][1] * w * phase.sin();
            c += frame.v[i][1] * w * phase.cos();
            d += w;
        }
        2.0 * (s / d).hypot(c / d)
    }

    /// The rate fitted to `history` (time, M) within the linear phase, against σ; `None` with
    /// fewer than 2 samples in it.
    pub fn errors(&self, history: &[(f64, f64)]) -> Option<KelvinHelmholtzErrors> {
        let [t0, t1] = self.linear_phase;
        let points: Vec<(f64, f64)> = history
            .iter()
            .filter(|(t, m)| *t >= t0 - 1e-12 && *t <= t1 + 1e-12 && *m > 0.0)
            .map(|&(t, m)| (t, m.ln()))
            .collect();
        let measured = slope(&points)?;
        let sigma = self.linear_growth_rate();
        Some(KelvinHelmholtzErrors {
            growth_rate_error: (measured - sigma) / sigma,
            measured_rate: measured,
            linear_rate: sigma,
            samples: points.len(),
        })
    }
}

/// Least-squares slope of `points`; `None` with fewer than 2 distinct abscissae.
fn slope(points: &[(f64, f64)]) -> Option<f64> {
    let n = points.len() as f64;
    let (mt, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
    let (sty, stt) = points.iter().fold((0.0, 0.0), |(a, b), (t, y)| {
        (a + (t - mt) * (y - my), b + (t - mt) * (t - mt))
    });
    (points.len() >= 2 && stt > 0.0).then(|| sty / stt)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layers(thickness: f64) -> ShearLayers {
        ShearLayers {
            speed_difference: 1.0,
            thickness,
            seed_amplitude: 0.01,
            seed_modes: 1,
            origin: [0.0, 0.0],
            size: [1.0, 1.0],
        }
    }

    fn kh(thickness: f64) -> KelvinHelmholtz {
        KelvinHelmholtz {
            layers: layers(thickness),
            sound_speed: f64::INFINITY,
            linear_phase: [0.2, 1.0],
        }
    }

    /// A frame of n × n particles of unit total mass with velocity `v(x, y)`.
    fn frame(n: usize, t: f64, v: impl Fn(f64, f64) -> [f64; 2]) -> Frame<'static> {
        let mut f = Frame {
            t,
            ..Frame::default()
        };
        for i in 0..n {
            for j in 0..n {
                let (x, y) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                let u = v(x, y);
                f.x.to_mut().push([x, y, 0.0]);
                f.v.to_mut().push([u[0], u[1], 0.0]);
                f.m.to_mut().push(1.0 / (n * n) as f64);
                f.rho.to_mut().push(1.0);
            }
        }
        f
    }

    #[test]
    fn field_has_two_layers_and_the_seed() {
        let l = layers(0.025);
        assert_eq!(l.layers(), [0.25, 0.75]);
        // tanh(H/4a) = tanh(10) = 1 − 4e-9.
        assert!((l.velocity([0.3, 0.5])[0] - 0.5).abs() < 1e-8);
        assert!((l.velocity([0.3, 0.0])[0] + 0.5).abs() < 1e-8);
        assert!(l.velocity([0.3, 0.25])[0].abs() < 1e-12);
        assert!((l.velocity([0.25, 0.9])[1] - 0.01).abs() < 1e-15);
        assert_eq!(layers(0.0).velocity([0.0, 0.3])[0], 0.5);
    }

    /// The sharp layers grow at k Δv/2 = π for the unit box, the incompressible sheet.
    #[test]
    fn sharp_interface_rate() {
        assert!((kh(0.0).linear_growth_rate() - PI).abs() < 1e-12);
    }

    /// a = 0.025 (ka = 0.157): the Rayleigh eigenvalue, 0.755 of the sheet's rate (computed
    /// independently by a Python shooting code at 2000 steps: 2.37047).
    #[test]
    fn smoothed_layer_rate() {
        let s = kh(0.025).linear_growth_rate();
        assert!((s - 2.37047).abs() < 1e-4, "{s}");
    }

    /// The seed alone measures M = A; an unrelated mode (2k) and the streams measure 0.
    #[test]
    fn amplitude_of_the_seed() {
        let tube = kh(0.025);
        let seed = frame(64, 0.0, |x, y| tube.layers.velocity([x, y]));
        let m = tube.mode_amplitude(&seed);
        assert!((m - 0.01).abs() < 1e-12, "{m}");
        let other = frame(64, 0.0, |x, _| [0.3, (4.0 * PI * x).sin()]);
        assert!(tube.mode_amplitude(&other) < 1e-12);
        // A phase shift of the mode does not change M.
        let shifted = frame(64, 0.0, |x, _| [0.0, 0.02 * (2.0 * PI * x + 1.0).cos()]);
        assert!((tube.mode_amplitude(&shifted) - 0.02).abs() < 1e-12);
    }

    /// An exponential history is fitted exactly, outside the linear phase ignored.
    #[test]
    fn fit_recovers_an_exponential() {
        let tube = kh(0.025);
        let sigma = tube.linear_growth_rate();
        let history: Vec<(f64, f64)> = (0..=30)
            .map(|i| {
                let t = 0.05 * i as f64;
                // Saturated after the linear phase: must not enter the fit.
                (t, 0.01 * (0.9 * sigma * t.min(1.0)).exp())
            })
            .collect();
        let e = tube.errors(&history).unwrap();
        assert!((e.growth_rate_error + 0.1).abs() < 1e-12, "{e:?}");
        assert_eq!(e.samples, 17);
        assert!(tube.errors(&history[..4]).is_none());
    }
}
