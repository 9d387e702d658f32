//! The force and moment the fluid exerts on a wall body, from the pair loop's own terms: for
//! each pair of a fluid particle a with a wall particle b of the body, the acceleration that
//! pair alone gives a (`PairLoop::rates` keeping only b, less what a's rates are without any
//! pair: gravity, and the terms' after-pair parts of no pairs), and by Newton's third law the
//! force `−m_a a_ab` on b (docs/numerics.md, "Probes").

use rayon::prelude::*;

use super::{pressure_factors, LoopTerms, PairLoop};
use crate::kernel::Kernel;
use crate::neighbours::{Candidate, CellGrid};
use crate::particles::Particles;
use crate::physics::Terms;
use crate::simulation::WallBodies;
use crate::vector::Vector;

/// The force and the moment about a centre on one body, three components whatever the
/// dimension (in 2D the moment is along z).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyForce {
    pub force: [f64; 3],
    pub moment: [f64; 3],
}

/// The acceleration of fluid particle a from its pair with `only` alone (`None`: from no pair).
type PairAcceleration<const D: usize> =
    fn(&PairLoop<'_, D>, &mut Vec<Candidate>, usize, Option<usize>) -> Vector<D>;

fn acceleration_of<const D: usize, const ENERGY: bool, const EDAC: bool>(
    ctx: &PairLoop<'_, D>,
    buf: &mut Vec<Candidate>,
    a: usize,
    only: Option<usize>,
) -> Vector<D> {
    // Every term group compiled in and h per pair: each term checks its own Option, and with
    // equal h the per-pair h_b is the same value, so the pair terms are the step's.
    ctx.rates::<ENERGY, EDAC, true, false>(buf, a, |b| Some(b) == only)
        .a
}

/// The force and moment on each of `bodies` (with its moment centre), from the state in `p`
/// and velocities `vel` of a full evaluation (wall states included); `wall_body.of(i)` is the
/// body of wall particle `n_real + i`.
#[allow(clippy::too_many_arguments)]
pub fn body_forces<const D: usize>(
    p: &Particles<D>,
    vel: &[Vector<D>],
    grid: &CellGrid<D>,
    kernel: Kernel,
    terms: &Terms,
    wall_body: &WallBodies,
    bodies: &[(u32, [f64; 3])],
) -> Vec<BodyForce> {
    let (unit, f) = pressure_factors(p, terms);
    let accel: PairAcceleration<D> = match (!p.u.is_empty(), terms.edac.is_some()) {
        (false, false) => acceleration_of::<D, false, false>,
        (false, true) => acceleration_of::<D, false, true>,
        (true, false) => acceleration_of::<D, true, false>,
        (true, true) => acceleration_of::<D, true, true>,
    };
    let ctx = PairLoop {
        pr: p,
        vel,
        grid,
        kernel,
        f: &f,
        terms: LoopTerms::of(terms, p, kernel, &unit),
    };
    let (n, walls) = (p.n_real, p.n_persistent());
    let zeta = kernel.support();
    let h_max = p.h.iter().copied().fold(0.0, f64::max);
    let body_of = |b: usize| (n..walls).contains(&b).then(|| wall_body.of(b - n));
    // Per chunk of fixed particles, summed in order: the same sums for any thread count.
    let chunk_sum = |buf: &mut Vec<Candidate>, c: usize| -> Vec<BodyForce> {
        let mut out = vec![BodyForce::default(); bodies.len()];
        let mut partners = Vec::new();
        for a in c * CHUNK..((c + 1) * CHUNK).min(n) {
            partners.clear();
            grid.for_each_pair_buffered(&p.x, &p.x[a], h_max, zeta, buf, |b, _r_ab, r2| {
                if r2 > 0.0 && body_of(b).is_some_and(|id| bodies.iter().any(|x| x.0 == id)) {
                    partners.push(b);
                }
            });
            if partners.is_empty() {
                continue;
            }
            let base = accel(&ctx, buf, a, None);
            for &b in &partners {
                let body = body_of(b).expect("a wall partner");
                let on_b = -p.m[a] * (accel(&ctx, buf, a, Some(b)) - base);
                for (k, &(id, centre)) in bodies.iter().enumerate() {
                    if id == body {
                        add(&mut out[k], on_b, &p.x[b], &centre);
                    }
                }
            }
        }
        out
    };
    let chunks: Vec<Vec<BodyForce>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map_init(Vec::new, chunk_sum)
        .collect();
    let mut total = vec![BodyForce::default(); bodies.len()];
    for chunk in chunks {
        for (x, y) in total.iter_mut().zip(chunk) {
            for k in 0..3 {
                x.force[k] += y.force[k];
                x.moment[k] += y.moment[k];
            }
        }
    }
    total
}

/// Fluid particles per task of the sums.
const CHUNK: usize = 512;

/// Adds the force `f` acting at `at` to `sum`, with its moment about `centre`.
fn add<const D: usize>(sum: &mut BodyForce, f: Vector<D>, at: &Vector<D>, centre: &[f64; 3]) {
    let (mut f3, mut r3) = ([0.0; 3], [0.0; 3]);
    for k in 0..D {
        f3[k] = f[k];
        r3[k] = at[k] - centre[k];
    }
    let moment = [
        r3[1] * f3[2] - r3[2] * f3[1],
        r3[2] * f3[0] - r3[0] * f3[2],
        r3[0] * f3[1] - r3[1] * f3[0],
    ];
    for k in 0..3 {
        sum.force[k] += f3[k];
        sum.moment[k] += moment[k];
    }
}
