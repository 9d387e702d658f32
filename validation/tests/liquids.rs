//! Weakly compressible liquids against their references (issue #4).

use sph_proto::PrecisionSpec;
use sph_validation::preset_case;

use sph_engine::reference::Hydrostatic;
use sph_runner::{self as runner, Quiet};

#[test]
fn hydrostatic_tank_stays_at_rest_with_the_hydrostatic_pressure() {
    hydrostatic_tank(PrecisionSpec::F64);
}

/// The same bars with the pairs' arithmetic in f32 (docs/accuracy.md, "Precision").
#[test]
fn hydrostatic_tank_in_mixed_precision_stays_at_rest_with_the_hydrostatic_pressure() {
    hydrostatic_tank(PrecisionSpec::Mixed);
}

fn hydrostatic_tank(precision: PrecisionSpec) {
    let mut case = preset_case("hydrostatic_tank_2d");
    case.sph.precision = precision;
    let s = runner::run(&case, &mut Quiet).unwrap();
    assert!((s.last.t - 2.0).abs() < 1e-12);
    let f = &s.final_frame;
    // No fluid particle crossed a wall: all inside the tank's interior.
    for x in f.x.iter() {
        assert!(
            (0.0..=1.0).contains(&x[0]) && (0.0..=1.2).contains(&x[1]),
            "leaked to {x:?}"
        );
    }
    let tank = Hydrostatic {
        rho0: 1000.0,
        g: 9.81,
        surface: 1.0,
        bottom: 0.0,
        axis: 1,
    };
    let e = tank.errors(f, 10);
    println!(
        "hydrostatic tank ({precision:?}) at t = 2: profile error {:.4} of ρ0 g H, max speed \
         {:.4} of sqrt(gH)",
        e.profile, e.max_speed
    );
    // The bars: the bulk pressure profile within 2 % of ρ0 g (H − z) and the speed below
    // 1 % of sqrt(gH) after t = 2.
    assert!(
        e.profile <= 0.02,
        "pressure profile off by {:.4} of ρ0 g H",
        e.profile
    );
    assert!(
        e.max_speed < 0.01,
        "spurious currents: max speed {:.4} of sqrt(gH)",
        e.max_speed
    );
    assert_eq!(f.x.len(), 1600);
}
