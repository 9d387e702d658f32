//! Input that validation should refuse, given to the engine directly: it must end in a named
//! error, never a panic (`runner` and `sphd` report a panic as "internal error", naming nothing).

mod common;

use std::sync::atomic::{AtomicBool, Ordering};

use sph_engine::*;

/// The set-up and a few steps of `scene`, or the first error.
fn start_and_step(scene: &Scene) -> Result<(), EngineError> {
    let mut sim = AnySimulation::new(scene)?;
    for _ in 0..3 {
        sim.step()?;
    }
    Ok(())
}

#[test]
fn an_underflowing_mass_is_a_named_error_not_a_panic() {
    // Density 5e-324 (the smallest subnormal): m = ρ Δx^d is 0, h = η (m/ρ)^(1/d) is 0, the
    // summed densities NaN; the Newton–Raphson fallback's `f64::clamp(0.8 h, 1.25 h)` with NaN
    // bounds panicked here.
    for smoothing in [
        SmoothingLength::Adaptive { tolerance: 1e-8 },
        SmoothingLength::Fixed,
    ] {
        let mut scene = common::uniform_gas(1, 32, Boundary::Periodic);
        scene.blocks[0].density = 5e-324;
        scene.numerics.smoothing = smoothing;
        let outcome = std::panic::catch_unwind(|| start_and_step(&scene));
        let err = outcome
            .unwrap_or_else(|_| panic!("{smoothing:?}: the engine panicked"))
            .expect_err("a zero mass cannot run");
        assert!(
            matches!(
                err,
                EngineError::NonFinite { step: 0, .. }
                    | EngineError::SmoothingLength { step: 0, .. }
            ),
            "{smoothing:?}: a particle's quantity named: {err}"
        );
    }
}

#[test]
fn an_overflowing_integral_fails_at_step_0_naming_it() {
    // Every particle's values are finite, the kinetic energy ½ m v² of each is not.
    let mut scene = common::uniform_gas(1, 32, Boundary::Periodic);
    scene.blocks[0].velocity = vec![1e160];
    let err = AnySimulation::new(&scene).expect_err("an infinite kinetic energy");
    assert_eq!(
        err,
        EngineError::NonFiniteDiagnostic {
            step: 0,
            quantity: "kinetic energy",
            value: f64::INFINITY
        }
    );
    assert!(err
        .to_string()
        .contains("step 0: the kinetic energy is not finite"));
}

#[test]
fn a_cancelled_step_and_set_up_return_cancelled() {
    let scene = common::uniform_gas(2, 24, Boundary::Periodic);
    let flag = AtomicBool::new(true);
    let poll = || flag.load(Ordering::Relaxed);
    assert_eq!(
        AnySimulation::new_cancellable(&scene, Cancel::new(&poll)).unwrap_err(),
        EngineError::Cancelled { step: 0 }
    );
    // Cancelled inside the pair loop of the third step: the hook answers `true` from its
    // first poll in that step on.
    let mut sim = AnySimulation::new(&scene).unwrap();
    let mut reference = sim.clone();
    for _ in 0..2 {
        sim.step_cancellable(Cancel::new(&|| false)).unwrap();
        reference.step().unwrap();
    }
    assert_eq!(
        sim.frame(),
        reference.frame(),
        "a hook that never fires changes nothing"
    );
    let polls = std::sync::atomic::AtomicUsize::new(0);
    let late = || polls.fetch_add(1, Ordering::Relaxed) >= 3;
    assert_eq!(
        sim.step_cancellable(Cancel::new(&late)).unwrap_err(),
        EngineError::Cancelled { step: 2 }
    );
}
