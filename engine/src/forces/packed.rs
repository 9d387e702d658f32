//! The pair loop's plain combination, four pairs at a time: no EDAC and none of the rarer terms
//! (switches, conductivity, physical viscosity, XSPH, transport velocity) but δ-SPH, and one h
//! for every particle: the liquid presets and the dam breaks. A particle's pairs are taken from
//! the search in packs of four; a pack's geometry, kernel gradient, `Π_ab` and contributions
//! are computed in SIMD lanes (`wide::f64x4`: two SSE2 registers in the portable build, one AVX
//! register in a build for a CPU that has it), and the contributions are then added into the
//! particle's rates one lane after the other, in the pairs' order.
//!
//! Each lane does the same IEEE operations in the same order as the scalar loop
//! (`PairLoop::rates` with the plain combination's terms; Rust never contracts them into FMA),
//! so the rates are bit for bit the scalar loop's (tested below), for any thread count.

use wide::f64x4;

use super::pair::{Own, OwnKernel, PairLanes, Partners};
use super::terms::{RateRun, Rates};
use super::PairLoop;
use crate::lane::Lane;
use crate::neighbours::Candidate;
use crate::vector::dot_lanes;

/// The plain loop's rates of the fluid particles of `run`, with the pairs' arithmetic in lanes
/// `L` (`ENERGY`: the gas has u; `DELTA`: δ-SPH is on).
pub(super) fn run_rates<L: Lane, const D: usize, const ENERGY: bool, const DELTA: bool>(
    ctx: &PairLoop<'_, D>,
    buf: &mut Vec<Candidate>,
    run: &mut RateRun<'_, D>,
) {
    for k in 0..run.len {
        let r = rates::<L, D, ENERGY, DELTA>(ctx, buf, run.start + k);
        run.store(k, r);
    }
}

/// The rates of fluid particle `a`: [`PairLoop::rates`] for the plain combination.
#[inline(always)]
fn rates<L: Lane, const D: usize, const ENERGY: bool, const DELTA: bool>(
    ctx: &PairLoop<'_, D>,
    buf: &mut Vec<Candidate>,
    a: usize,
) -> Rates<D> {
    let (pr, kernel, terms) = (ctx.pr, ctx.kernel, &ctx.terms);
    let zeta = kernel.support();
    let partners = ctx.partners::<ENERGY>();
    let own = partners.own::<ENERGY>(a);
    let k = OwnKernel::of(kernel, own.h, D);
    let support2_a = f64x4::splat(zeta * zeta * own.h * own.h);
    let mut r = Rates::<D>::start();
    r.v_sig = own.c;
    let on = terms.start::<false, false>(&own);
    ctx.grid
        .for_each_pack_buffered(&pr.x, &pr.x[a], own.h, zeta, buf, |js, r_ab, r2, within| {
            // One h: the pair radius is a's own, and every partner within it a's neighbour.
            let neighbours = within & r2.cmp_lt(support2_a);
            r.neighbours += neighbours.move_mask().count_ones();
            // Not itself, nor a coincident particle: no direction, no force.
            let pairs = (neighbours & r2.cmp_gt(f64x4::ZERO)).move_mask();
            if pairs != 0 {
                add_pack::<L, D, ENERGY, DELTA>(
                    ctx, &partners, &own, &k, js, r_ab, r2, pairs, &mut r,
                );
            }
        });
    on.finish(terms, &own, &mut r);
    r
}

/// Adds the pairs of a with `js` at `r_ab`, `r2` whose lanes are set in `pairs` (bit i for
/// lane i) into a's rates `r`: the momentum equation's pressure-and-Π term, the energy equation
/// (`ENERGY`), the continuity equation and the signal velocity, as [`PairLoop::rates`] does
/// with one h (`∇W(h_b) = ∇W(h_a)`, `F̄ = ∂W/∂r(h_a)`, h̄ = h_a). In `f64x4` every lane is
/// the scalar loop's pair; in `f32x4` the separations are formed in f64 by the search and
/// rounded, as is everything the pair reads, and the contributions are widened back and
/// added into the f64 rates.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn add_pack<L: Lane, const D: usize, const ENERGY: bool, const DELTA: bool>(
    ctx: &PairLoop<'_, D>,
    partners: &Partners<'_, D>,
    own: &Own<D>,
    k: &OwnKernel,
    js: &[usize; 4],
    r_ab: &[f64x4; D],
    r2: f64x4,
    pairs: i32,
    r: &mut Rates<D>,
) {
    let c = L::splat;
    let (mut rho_b, mut c_b, mut m_b, mut f_b, mut wall) =
        ([0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4], [false; 4]);
    let mut v_b = [[0.0; 4]; D];
    for (i, &b) in js.iter().enumerate() {
        rho_b[i] = partners.rho[b];
        c_b[i] = partners.c[b];
        m_b[i] = partners.m[b];
        f_b[i] = partners.f[b];
        let v = partners.vel[b];
        for d in 0..D {
            v_b[d][i] = v[d];
        }
        if b >= partners.n_fluid && b < partners.n_persistent {
            wall[i] = true;
        }
    }
    let r_ab: [L; D] = std::array::from_fn(|d| L::from_f64x4(r_ab[d]));
    let r2 = L::from_f64x4(r2);
    let dist = r2.sqrt();
    let inv_r = c(1.0) / dist;
    let dw = c(k.dw_factor) * k.kernel.dshape_lanes(dist * c(k.hinv), D);
    let v_ab: [L; D] = std::array::from_fn(|d| c(own.v[d]) - L::from_f64(v_b[d]));
    let vr = dot_lanes(&v_ab, &r_ab);
    let vr_over_r = vr * inv_r;
    let (rho_b, c_b) = (L::from_f64(rho_b), L::from_f64(c_b));
    let (f_a, f_b, m_b) = (c(own.f), L::from_f64(f_b), L::from_f64(m_b));
    let lanes = PairLanes {
        r2,
        r: dist,
        f_mean: dw,
        m_b,
        vr,
        h_a: c(own.h),
        h_b: c(own.h),
        h_mean: c(own.h),
        rho_a: c(own.rho),
        rho_b,
        rho_mean: c(0.5) * (c(own.rho) + rho_b),
        c_a: c(own.c),
        c_b,
        c_mean: c(0.5) * (c(own.c) + c_b),
    };
    let wall = L::mask(wall);
    let pi = ctx.terms.pi_lanes(&lanes, wall);
    // The pressure and Π in one scalar, as the scalar loop sums it.
    let scalar = f_a * dw + f_b * dw + pi * dw;
    let coef = m_b * scalar * inv_r;
    // The lanes of no pair give the additions' neutral values, so that every lane is added
    // without a branch: +0 to what is subtracted, −0 to what is added (x + (−0) is x for
    // every x, −0 included, where x + 0 is not), −∞ to the maximum.
    let on = L::mask(std::array::from_fn(|i| pairs >> i & 1 == 1));
    let plus = L::splat(-0.0);
    let acc: [[f64; 4]; D] = std::array::from_fn(|d| on.blend(coef * r_ab[d], L::ZERO).to_f64());
    let du = if ENERGY {
        on.blend(m_b * (f_a * dw + c(0.5) * pi * dw) * vr_over_r, plus)
            .to_f64()
    } else {
        [0.0; 4]
    };
    let drho = on.blend(m_b * dw * vr_over_r, plus).to_f64();
    // δ-SPH after the continuity equation, none from a wall partner.
    let delta = if DELTA {
        ctx.terms
            .delta_lanes(&lanes)
            .map(|delta| wall.blend(plus, on.blend(delta, plus)).to_f64())
    } else {
        None
    };
    let w = vr_over_r.cmp_lt(L::ZERO).blend(vr_over_r, L::ZERO);
    let v_sig = on
        .blend(lanes.c_mean - w, L::splat(f64::NEG_INFINITY))
        .to_f64();
    for i in 0..4 {
        for d in 0..D {
            r.a[d] -= acc[d][i];
        }
        if ENERGY {
            r.du += du[i];
        }
        r.drho += drho[i];
        if let Some(delta) = &delta {
            r.drho += delta[i];
        }
        if v_sig[i] > r.v_sig {
            r.v_sig = v_sig[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{compute_with, Lanes};
    use crate::boundary::Boundary;
    use crate::cancel::Cancel;
    use crate::config::{
        DensityMethod, Integrator, Numerics, Precision, SmoothingLength, TimeControl,
    };
    use crate::forces::pair::PairLanes;
    use crate::forces::term::PiTerm;
    use crate::kernel::Kernel;
    use crate::physics::*;
    use crate::scene::{BlockKind, LatticeBlock, Scene};
    use crate::simulation::{InitialThermo, Simulation};
    use crate::walls;
    use wide::f64x4;

    fn block(d: usize, min: f64, rows: usize, per_axis: usize, kind: BlockKind) -> LatticeBlock {
        let spacing = 1.0 / per_axis as f64;
        let mut counts = vec![per_axis; d];
        counts[d - 1] = rows;
        let mut at = vec![0.0; d];
        at[d - 1] = min;
        LatticeBlock {
            min: at,
            counts,
            spacing,
            density: 1000.0,
            thermo: InitialThermo::Density,
            velocity: (0..d).map(|k| if k == 0 { 0.4 } else { -0.3 }).collect(),
            kind,
            hydrostatic: false,
            energy_injection: None,
            radial_velocity: None,
            velocity_field: None,
            jitter: (kind == BlockKind::Fluid).then_some(0.3),
            motion: None,
            region: None,
            layers: None,
        }
    }

    /// A liquid over a floor of wall particles, in the unit box of mirror walls (ghosts at its
    /// sides): fluid–fluid, fluid–wall and fluid–ghost pairs, moving and jittered.
    fn tank(d: usize, kernel: Kernel, viscosity: Option<Viscosity>, slip: WallSlip) -> Scene {
        let n = if d == 2 { 24 } else { 9 };
        let spacing = 1.0 / n as f64;
        Scene {
            dimension: d,
            domain_min: vec![0.0; d],
            domain_max: vec![1.0; d],
            boundaries: vec![Boundary::Wall; d],
            blocks: vec![
                block(d, 0.0, 3, n, BlockKind::Wall),
                block(d, 3.0 * spacing, n / 2, n, BlockKind::Fluid),
            ],
            numerics: Numerics {
                kernel,
                eta: 1.3,
                smoothing: SmoothingLength::Fixed,
                density: DensityMethod::Continuity,
                integrator: Integrator::VerletDkd,
                time: TimeControl {
                    end: 1.0,
                    cfl: 0.2,
                    acceleration_factor: 0.25,
                    fixed_dt: None,
                    dt_min: 1e-12,
                    max_steps: 100_000,
                },
                shepard_every: None,
                precision: Default::default(),
            },
            terms: Terms {
                eos: Eos::Tait(Tait {
                    rho0: 1000.0,
                    c0: 20.0,
                    gamma: 7.0,
                    background_pressure: 0.0,
                }),
                viscosity,
                viscosity_switch: None,
                conductivity: None,
                conductivity_switch: None,
                gravity: Some(Gravity::from_components(
                    &(0..d)
                        .map(|k| if k == d - 1 { -9.81 } else { 0.0 })
                        .collect::<Vec<_>>(),
                )),
                physical_viscosity: None,
                delta_sph: None,
                wall_slip: slip,
                xsph: None,
                transport: None,
                edac: None,
            },
        }
    }

    /// The rates of `scene` after 15 steps from each loop of `lanes`.
    fn rates_after_15_steps<const D: usize>(
        scene: &Scene,
        lanes: [Lanes; 2],
    ) -> [crate::particles::Particles<D>; 2] {
        let mut sim =
            Simulation::<D>::new(scene.config().unwrap(), scene.particles().unwrap()).unwrap();
        for _ in 0..15 {
            sim.step().unwrap();
        }
        sim.update_density(Cancel::NEVER).unwrap();
        sim.apply_eos();
        let (kernel, terms) = (sim.cfg.numerics.kernel, sim.cfg.terms);
        let grid = sim.grid.clone().unwrap();
        if sim.p.n_wall > 0 {
            let vel = sim.velocities_with_ghosts();
            walls::update(&mut sim.p, &vel, &grid, kernel, &terms);
        }
        sim.p.refresh_ghosts();
        let vel = sim.velocities_with_ghosts();
        lanes.map(|lanes| {
            let mut p = sim.p.clone();
            compute_with(&mut p, &vel, &grid, kernel, &terms, Cancel::NEVER, lanes);
            p
        })
    }

    /// The rates of `scene` after 15 steps from the packed and the scalar loop, bit for bit.
    fn assert_packed_is_scalar<const D: usize>(scene: &Scene) {
        let [packed, scalar] =
            rates_after_15_steps::<D>(scene, [Lanes::Packed(Precision::F64), Lanes::Scalar]);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let what = format!("{D}D {:?} {:?}", scene.numerics.kernel, scene.terms);
        assert!(scalar.neighbours.iter().any(|&k| k > 1), "{what}: no pairs");
        assert_eq!(packed.neighbours, scalar.neighbours, "{what}");
        assert_eq!(bits(&packed.drho), bits(&scalar.drho), "{what}");
        assert_eq!(bits(&packed.du), bits(&scalar.du), "{what}");
        assert_eq!(bits(&packed.v_sig), bits(&scalar.v_sig), "{what}");
        let a = |p: &crate::particles::Particles<D>| {
            p.a.iter()
                .flat_map(|a| a.iter().map(|x| x.to_bits()))
                .collect::<Vec<_>>()
        };
        assert_eq!(a(&packed), a(&scalar), "{what}");
    }

    /// The largest difference of the mixed loop's rates from the f64 loop's after 15 steps of
    /// `scene`, relative to the largest f64 rate of each kind: (a, dρ).
    fn mixed_error<const D: usize>(scene: &Scene) -> (f64, f64) {
        let [mixed, full] = rates_after_15_steps::<D>(
            scene,
            [
                Lanes::Packed(Precision::Mixed),
                Lanes::Packed(Precision::F64),
            ],
        );
        assert_eq!(mixed.neighbours, full.neighbours);
        let n = full.n_real;
        let worst = |diff: &dyn Fn(usize) -> f64, size: &dyn Fn(usize) -> f64| {
            let scale = (0..n).map(size).fold(0.0, f64::max);
            (0..n).map(diff).fold(0.0, f64::max) / scale
        };
        let a = worst(&|i| (mixed.a[i] - full.a[i]).norm(), &|i| full.a[i].norm());
        let drho = worst(&|i| (mixed.drho[i] - full.drho[i]).abs(), &|i| {
            full.drho[i].abs()
        });
        (a, drho)
    }

    /// Each pair's contribution in f32 is within some twenty roundings (2^-24 each) of its f64
    /// value, and the sums stay f64: 64 f32 epsilons of the largest rate leaves room for the
    /// cancellation of a particle's few dozen pairs (measured: at most 23 epsilons). Nonzero,
    /// or the f32 lanes did not run.
    fn assert_mixed_is_f64_to_f32_round_off<const D: usize>(scene: &Scene) {
        let (a, drho) = mixed_error::<D>(scene);
        let bound = 64.0 * f64::from(f32::EPSILON);
        let what = format!(
            "{D}D {:?} {:?}",
            scene.numerics.kernel, scene.terms.viscosity
        );
        assert!(
            a > 0.0 && a < bound,
            "{what}: a off by {a:e} of its largest"
        );
        assert!(
            drho > 0.0 && drho < bound,
            "{what}: dρ off by {drho:e} of its largest"
        );
    }

    #[test]
    fn the_mixed_loop_gives_the_f64_rates_to_f32_round_off() {
        for kernel in Kernel::ALL {
            for viscosity in viscosities() {
                let mut scene = tank(2, kernel, viscosity, WallSlip::NoSlip);
                scene.terms.delta_sph = Some(DeltaSph {
                    delta: 0.1,
                    c0: 20.0,
                });
                assert_mixed_is_f64_to_f32_round_off::<2>(&scene);
            }
        }
        let scene = tank(3, Kernel::WendlandC2, viscosities()[1], WallSlip::FreeSlip);
        assert_mixed_is_f64_to_f32_round_off::<3>(&scene);
    }

    #[test]
    fn mixed_precision_is_refused_for_a_scene_off_the_plain_loop() {
        let mut scene = tank(2, Kernel::WendlandC2, viscosities()[1], WallSlip::NoSlip);
        scene.numerics.precision = Precision::Mixed;
        scene.terms.physical_viscosity = Some(Morris1997 { nu: 1e-3 });
        let err = Simulation::<2>::new(scene.config().unwrap(), scene.particles().unwrap())
            .expect_err("refused");
        assert!(err.to_string().contains("physical viscosity"), "{err}");
        assert!(!err.to_string().contains("  "), "{err}");
        scene.terms.physical_viscosity = None;
        assert!(Simulation::<2>::new(scene.config().unwrap(), scene.particles().unwrap()).is_ok());
    }

    fn viscosities() -> [Option<Viscosity>; 4] {
        [
            None,
            Some(Viscosity::Monaghan1992(Monaghan1992 {
                alpha: 0.1,
                beta: 0.5,
                epsilon: 0.01,
            })),
            Some(Viscosity::Cleary1998(Cleary1998 {
                alpha: 0.2,
                epsilon: 0.01,
            })),
            Some(Viscosity::Monaghan1997(Monaghan1997 {
                alpha: 1.0,
                beta: 2.0,
            })),
        ]
    }

    #[test]
    fn the_packed_loop_gives_the_scalar_loops_rates_bit_for_bit() {
        for kernel in Kernel::ALL {
            for viscosity in viscosities() {
                for slip in [WallSlip::NoSlip, WallSlip::FreeSlip] {
                    let mut scene = tank(2, kernel, viscosity, slip);
                    assert_packed_is_scalar::<2>(&scene);
                    // With δ-SPH, the one rarer term the lanes carry.
                    scene.terms.delta_sph = Some(DeltaSph {
                        delta: 0.1,
                        c0: 20.0,
                    });
                    assert_packed_is_scalar::<2>(&scene);
                }
            }
        }
        for viscosity in viscosities() {
            let mut scene = tank(3, Kernel::WendlandC2, viscosity, WallSlip::NoSlip);
            assert_packed_is_scalar::<3>(&scene);
            scene.terms.delta_sph = Some(DeltaSph {
                delta: 0.1,
                c0: 20.0,
            });
            assert_packed_is_scalar::<3>(&scene);
        }
    }

    #[test]
    fn a_gas_with_its_energy_equation_and_one_h_gets_the_scalar_rates_in_every_dimension() {
        for d in [1usize, 2, 3] {
            let n = [0, 200, 20, 8][d];
            let s = 1.0 / n as f64;
            let mut counts = vec![n; d];
            counts[0] = n / 2;
            let gas = |x0: f64, pressure: f64| LatticeBlock {
                min: (0..d).map(|k| if k == 0 { x0 } else { 0.0 }).collect(),
                counts: counts.clone(),
                spacing: s,
                density: 1.0,
                thermo: InitialThermo::Pressure(pressure),
                velocity: vec![0.0; d],
                kind: BlockKind::Fluid,
                hydrostatic: false,
                energy_injection: None,
                radial_velocity: None,
                velocity_field: None,
                jitter: None,
                motion: None,
                region: None,
                layers: None,
            };
            let mut scene = tank(d.max(2), Kernel::CubicSpline, None, WallSlip::NoSlip);
            scene.dimension = d;
            scene.domain_min = vec![0.0; d];
            scene.domain_max = vec![1.0; d];
            scene.boundaries = vec![Boundary::Wall; d];
            scene.blocks = vec![gas(0.0, 1.0), gas(0.5, 4.0)];
            scene.numerics.density = DensityMethod::Summation { shepard: false };
            scene.terms.eos = Eos::IdealGas(IdealGas { gamma: 1.4 });
            scene.terms.gravity = None;
            for viscosity in viscosities() {
                scene.terms.viscosity = viscosity;
                match d {
                    1 => assert_packed_is_scalar::<1>(&scene),
                    2 => assert_packed_is_scalar::<2>(&scene),
                    _ => assert_packed_is_scalar::<3>(&scene),
                }
            }
        }
    }

    #[test]
    fn every_viscositys_and_delta_sphs_lanes_are_their_scalar_values_bit_for_bit() {
        // Approaching and receding pairs, a zero separation, and particles of different
        // densities and sound speeds.
        let mut seed = 12345u64;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for viscosity in viscosities().into_iter().flatten() {
            for _ in 0..500 {
                let pairs: [crate::forces::pair::Pair<2>; 4] = std::array::from_fn(|i| {
                    let (h, rho_b, c_b) = (0.05, 900.0 + 200.0 * next(), 10.0 + 20.0 * next());
                    let (rho_a, c_a) = (1000.0, 15.0);
                    let r2 = if i == 3 { 0.0 } else { 0.01 * next() };
                    crate::forces::pair::Pair {
                        r2,
                        r: r2.sqrt(),
                        f_mean: -100.0 * next(),
                        m_b: 0.5 + next(),
                        vr: next() - 0.5,
                        h_a: h,
                        h_b: h,
                        h_mean: h,
                        rho_a,
                        rho_b,
                        rho_mean: 0.5 * (rho_a + rho_b),
                        c_a,
                        c_b,
                        c_mean: 0.5 * (c_a + c_b),
                        ..Default::default()
                    }
                });
                let lane = |f: fn(&crate::forces::pair::Pair<2>) -> f64| {
                    f64x4::new(std::array::from_fn(|i| f(&pairs[i])))
                };
                let lanes = PairLanes {
                    r2: lane(|p| p.r2),
                    r: lane(|p| p.r),
                    f_mean: lane(|p| p.f_mean),
                    m_b: lane(|p| p.m_b),
                    vr: lane(|p| p.vr),
                    h_a: lane(|p| p.h_a),
                    h_b: lane(|p| p.h_b),
                    h_mean: lane(|p| p.h_mean),
                    rho_a: lane(|p| p.rho_a),
                    rho_b: lane(|p| p.rho_b),
                    rho_mean: lane(|p| p.rho_mean),
                    c_a: lane(|p| p.c_a),
                    c_b: lane(|p| p.c_b),
                    c_mean: lane(|p| p.c_mean),
                };
                let got = viscosity.pi_lanes(&lanes).to_array();
                for (pair, got) in pairs.iter().zip(got) {
                    let want = viscosity.pi(pair);
                    assert_eq!(got.to_bits(), want.to_bits(), "{viscosity:?} {pair:?}");
                }
                let delta = DeltaSph {
                    delta: 0.1,
                    c0: 20.0,
                };
                let got = delta.drho_lanes(&lanes).to_array();
                // The lanes at r > 0 (the loop's pairs; at r = 0 both divide by zero).
                for (pair, got) in pairs.iter().zip(got).take(3) {
                    assert_eq!(got.to_bits(), delta.drho(pair).to_bits(), "δ-SPH {pair:?}");
                }
            }
        }
    }
}
