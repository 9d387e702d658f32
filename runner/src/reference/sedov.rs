//! The Sedov–Taylor point explosion: the final density, speed and pressure profiles, binned in
//! shells about the centre, against the similarity solution, and the shock radius.

use sph_engine::reference::{Sedov, SedovSolution};
use sph_engine::Frame;
use sph_proto as proto;

use super::{ideal_gas_gamma, padded, Norms, Reference};

/// The explosion, and the width of the shells the profiles are binned in.
#[derive(Debug, Clone)]
pub struct SedovShells {
    pub blast: Sedov,
    pub shell: f64,
}

impl Reference for SedovShells {
    type Spec = proto::SedovSpec;

    /// Needs the ideal gas (the similarity solution is integrated for its γ) and a fluid block.
    fn from_case(case: &proto::Case, spec: &Self::Spec) -> Result<Option<Self>, String> {
        let Some(gamma) = ideal_gas_gamma(case) else {
            return Ok(None);
        };
        let Ok(solution) = SedovSolution::new(gamma, case.dimension) else {
            return Ok(None);
        };
        Ok(finest_spacing(case).map(|spacing| SedovShells {
            blast: Sedov {
                solution,
                energy: spec.energy,
                rho0: spec.density,
                centre: padded(&spec.centre),
            },
            // Half the finest spacing: the peak is located to ±¼ spacing.
            shell: 0.5 * spacing,
        }))
    }

    fn name(&self) -> &'static str {
        "sedov"
    }

    /// L1(ρ) first: a norm of the whole profile, unlike the shock radius, which is quantised
    /// to ±¼ spacing by the shells and so cannot show a convergence order.
    fn norms(&self, frame: &Frame) -> Option<Norms> {
        let e = self.blast.errors(frame, self.shell);
        Some(vec![
            ("l1_density", e.l1_density),
            ("shock_radius_relative_error", e.shock_radius_error),
            ("l1_velocity", e.l1_velocity),
            ("l1_pressure", e.l1_pressure),
            ("linf_density", e.linf_density),
            ("shock_radius", e.shock_radius),
            ("exact_shock_radius", e.exact_shock_radius),
        ])
    }
}

/// The finest spacing of the fluid blocks.
fn finest_spacing(case: &proto::Case) -> Option<f64> {
    case.blocks
        .iter()
        .filter(|b| b.kind == proto::BlockKindSpec::Fluid)
        .map(|b| b.spacing)
        .min_by(f64::total_cmp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{reference_errors, CaseReference};

    fn preset(name: &str) -> proto::Case {
        let path = format!("{}/../cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let json = std::fs::read_to_string(&path).expect("preset");
        proto::parse_case(&json, &Default::default()).expect("valid preset")
    }

    #[test]
    fn sedov_reports_the_profile_norms_with_l1_density_first() {
        let case = preset("extreme/sedov_2d");
        let Ok(Some(CaseReference::Sedov(SedovShells { blast, shell }))) =
            CaseReference::from_case(&case)
        else {
            panic!("sedov_2d declares a sedov reference");
        };
        assert_eq!(shell, 0.005, "half the preset's spacing");
        // The preset's lattice at t = 0.1 carrying the exact profile: every norm vanishes.
        let t = 0.1;
        let mut frame = Frame {
            t,
            ..Frame::default()
        };
        for i in 0..100 {
            for j in 0..100 {
                let x = [-0.495 + 0.01 * i as f64, -0.495 + 0.01 * j as f64, 0.0];
                let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
                let vr = blast.radial_speed(r, t);
                frame.x.to_mut().push(x);
                frame.v.to_mut().push([vr * x[0] / r, vr * x[1] / r, 0.0]);
                frame.rho.to_mut().push(blast.density(r, t));
                frame.p.to_mut().push(blast.pressure(r, t));
            }
        }
        let report = reference_errors(&case, &frame).expect("measurable");
        let names: Vec<&str> = report.errors.iter().map(|e| e.0).collect();
        assert_eq!(
            names,
            [
                "l1_density",
                "shock_radius_relative_error",
                "l1_velocity",
                "l1_pressure",
                "linf_density",
                "shock_radius",
                "exact_shock_radius"
            ]
        );
        for (name, e) in &report.errors[..5] {
            // The radius is read off shells half a spacing wide: ±¼ spacing of 0.365.
            let bar = if *name == "shock_radius_relative_error" {
                0.0025 / 0.36
            } else {
                1e-12
            };
            assert!(e.abs() <= bar, "{name} = {e}");
        }
    }
}
