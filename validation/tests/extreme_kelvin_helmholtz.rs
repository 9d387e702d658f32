//! Kelvin–Helmholtz in 2D (issue #6): two tanh shear layers (Δv = 1, a = 0.05, density ratio 1,
//! M = 0.25 per stream) in the periodic unit box at 64², one v_y mode seeded (k = 2π,
//! A = 0.01). The mode grows at close to the linear rate of the tanh layer, computed with
//! compressibility in `engine/src/reference/shear_layer_stability.rs` (σ = 1.659).

use sph_validation::{preset_case, reference_error as error};

use sph_runner::{self as runner, Quiet};

/// The rate is the least-squares slope of ln M over the 23 frames of the linear phase
/// (t = 0.5 to 1.6, after the start-up transient of the uniform seed, which is not the
/// eigenfunction, and the sound-crossing time 1/c_s = 0.49; before saturation at M ≈ 0.08).
/// What separates it from the single-layer linear rate, each of a few per cent: the other
/// layer H/2 away, neglected by the reference (coupling e^{−kH/2} = 4 %); the kernel's smoothing
/// of the layer (support 2h ≈ 3.5 dx against a = 3.2 dx) and the noise of the lattice, which
/// both slow the growth. The bar, 10 %, is the sum of those; the previous trial with the
/// Morris–Monaghan-switched viscosity grew 12.5 % too slowly (docs/accuracy.md), and 25 %
/// before that.
#[test]
fn seeded_mode_grows_at_the_linear_rate() {
    let s = runner::run(&preset_case("extreme/kelvin_helmholtz_2d"), &mut Quiet).unwrap();
    let (err, measured, linear, last) = (
        error(&s, "growth_rate_relative_error"),
        error(&s, "measured_growth_rate"),
        error(&s, "linear_growth_rate"),
        error(&s, "final_mode_amplitude"),
    );
    println!(
        "kelvin_helmholtz_2d: {} particles, {} steps, mode grows at σ = {measured:.4} over \
         t ∈ [0.5, 1.6] (linear {linear:.4}, {:+.2} %), M(t_end) = {last:.4} (seed 0.01), \
         energy drift {:+.2e}",
        s.particles,
        s.steps,
        100.0 * err,
        s.energy_drift()
    );
    assert!((linear - 1.659).abs() < 1e-3, "linear rate {linear}");
    assert!(err.abs() <= 0.10, "growth rate off by {err}");
    // Without viscosity the scheme is conservative: momentum stays zero in the periodic box up
    // to round-off, energy to the time-integration error.
    assert!(s.momentum_change() < 1e-12, "{}", s.momentum_change());
    assert!(s.energy_drift().abs() < 1e-3, "{}", s.energy_drift());
}
