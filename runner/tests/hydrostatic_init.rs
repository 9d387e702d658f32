//! The hydrostatic initialisation as it runs: a case's hydrostatic block through the runner's
//! scene to the engine's initial particles.

use sph_runner::scene::scene_from_case;

const G: f64 = 9.81;

/// A 2-D water column 0.5 deep on the lattice of spacing 0.02, c0 = 40, a background pressure.
fn tank() -> sph_proto::Case {
    let json = serde_json::json!({
        "name": "tank",
        "dimension": 2,
        "domain": { "min": [0.0, 0.0], "max": [1.0, 1.0], "boundaries": ["solid", "solid"] },
        "particles": [
            { "box": { "min": [0.0, 0.0], "max": [0.5, 0.5] }, "spacing": 0.02,
              "density": 1000.0, "hydrostatic": true }
        ],
        "physics": {
            "eos": { "tait": { "rho0": 1000.0, "c0": 40.0, "background_pressure": 100.0 } },
            "gravity": [0.0, -G]
        },
        "sph": { "kernel": "wendland_c2", "smoothing_length": "fixed", "density": "continuity" },
        "time": { "end": 1.0 }
    });
    sph_proto::parse_case(&json.to_string(), &Default::default()).unwrap()
}

/// The density follows the Tait EOS of p = ρ0 |g| (H − z) above the background:
/// `ρ0 (1 + ρ0 |g| (H − z)/B)^(1/γ)`, `B = ρ0 c0²/γ`, and each mass is `ρ dx²`; the solid
/// faces' wall particles sit at ρ0.
#[test]
fn the_hydrostatic_density_follows_the_depth() {
    let init = scene_from_case(&tank()).particles::<2>().unwrap();
    let b = 1000.0 * 40.0 * 40.0 / 7.0;
    assert_eq!(init.x.len(), 625);
    for (x, (&rho, &m)) in init.x.iter().zip(init.rho.iter().zip(&init.m)) {
        let depth = 0.5 - x[1];
        let expected = 1000.0 * (1.0 + 1000.0 * G * depth / b).powf(1.0 / 7.0);
        assert!(
            (rho - expected).abs() < 1e-9 * expected,
            "{rho} vs {expected}"
        );
        assert!((m - rho * 0.02 * 0.02).abs() < 1e-12 * m);
    }
    // The top row, 0.01 below the surface: ρ − ρ0 ≈ p/c0² to first order in p/B (4e-4).
    let top = init
        .x
        .iter()
        .zip(&init.rho)
        .find(|(x, _)| (x[1] - 0.49).abs() < 1e-9)
        .map(|(_, &r)| r)
        .unwrap();
    let linear = 1000.0 * G * 0.01 / (40.0 * 40.0);
    assert!(((top - 1000.0) / linear - 1.0).abs() < 1e-3, "{top}");
    assert!(!init.wall_rho.is_empty());
    assert!(init.wall_rho.iter().all(|&r| r == 1000.0));
}
