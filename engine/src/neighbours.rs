//! Linked-cell neighbour search (Hockney & Eastwood 1988; the notes' "bins of side 2h_max").
//!
//! Space is cut into cells at least as wide as the search radius; particles are binned by a
//! counting sort (O(N), stable, so the order within a cell is the particle order and every
//! sum over neighbours is deterministic). A particle's neighbours lie in its own and the
//! adjacent cells (3^d). Periodic axes wrap the cell index and the separation (minimum image),
//! which is exact while the radius is at most half the periodic width.

use rayon::prelude::*;
use wide::{f32x4, f64x4, CmpGt, CmpLt};

use crate::particles::{Vector, PAR_MIN_LEN};
use crate::vector::dot_lanes;

/// A pair candidate gathered by [`CellGrid::for_each_pair_buffered`]: its place in the grid's
/// cell order (its index is `order` there).
pub type Candidate = u32;

/// The masks of the first 1, 2 and 3 of four lanes.
const FIRST_LANES: [f64x4; 3] = {
    const T: f64 = f64::from_bits(u64::MAX);
    [
        f64x4::new([T, 0.0, 0.0, 0.0]),
        f64x4::new([T, T, 0.0, 0.0]),
        f64x4::new([T, T, T, 0.0]),
    ]
};

/// For each 4-bit mask of kept lanes: the kept lanes' offsets in order (then zeros), and how
/// many there are. Written out by [`left_pack`] at compile time.
const LEFT_PACK: [([Candidate; 4], usize); 16] = left_pack();

const fn left_pack() -> [([Candidate; 4], usize); 16] {
    let mut table = [([0; 4], 0); 16];
    let mut mask = 0;
    while mask < 16 {
        let mut lane = 0;
        while lane < 4 {
            if mask >> lane & 1 == 1 {
                table[mask].0[table[mask].1] = lane as Candidate;
                table[mask].1 += 1;
            }
            lane += 1;
        }
        mask += 1;
    }
    table
}

/// The cells of a grid from which a search may meet a particle of some kind
/// ([`CellGrid::near_below`]).
#[derive(Debug)]
pub struct NearCells<'a, const D: usize> {
    grid: &'a CellGrid<D>,
    near: Vec<bool>,
    /// Per cell, the end of its places whose particles are of the kind (below the limit, which
    /// come first in a cell).
    kind_end: Vec<u32>,
}

impl<const D: usize> NearCells<'_, D> {
    /// Whether a search from `xa` may meet one.
    #[inline]
    pub fn may_meet(&self, xa: &Vector<D>) -> bool {
        self.near[self.grid.cell_of(xa)]
    }

    /// [`CellGrid::for_each_within_below`] for this kind: the same particles, separations and
    /// order, each cell's particles of the kind tested four at a time from the grid's f32
    /// positions (as the pair search's rows are) into `buf` before they are measured exactly.
    /// For a grid whose positions are those of `x` and not marked stale.
    #[inline]
    pub fn for_each_within_buffered(
        &self,
        x: &[Vector<D>],
        xa: &Vector<D>,
        radius: f64,
        buf: &mut Vec<Candidate>,
        mut f: impl FnMut(usize, Vector<D>, f64),
    ) {
        let grid = self.grid;
        assert_eq!(
            grid.xs[0].len(),
            grid.order.len(),
            "a search on a grid whose positions are stale"
        );
        let ranges = grid.ranges(xa, radius);
        let a: [f32x4; D] = std::array::from_fn(|k| f32x4::splat((xa[k] - grid.lo[k]) as f32));
        // Rounded up past the f32 rounding of the square (relative 2⁻²⁴), as the rows'.
        let limit = ((radius + grid.slack) * (1.0 + 1e-6)).powi(2) as f32;
        let mut n = 0;
        grid.for_each_cell(&ranges, |cell, _| {
            let (s, e) = (grid.start[cell] as usize, self.kind_end[cell] as usize);
            if s == e {
                return;
            }
            if buf.len() < n + (e - s) {
                buf.resize(n + (e - s), 0);
            }
            n = if grid.any_periodic {
                grid.gather::<true>(&a, s..e, limit, buf, n)
            } else {
                grid.gather::<false>(&a, s..e, limit, buf, n)
            };
        });
        grid.offer(x, xa, radius * radius, &buf[..n], &mut f);
    }
}

/// Cells over an axis-aligned box.
#[derive(Debug, Clone)]
pub struct CellGrid<const D: usize> {
    lo: Vector<D>,
    /// Width of the box along each axis (the period on periodic axes).
    width: Vector<D>,
    side: Vector<D>,
    inv_side: Vector<D>,
    dims: [usize; D],
    periodic: [bool; D],
    /// Any axis periodic: separations need the minimum image.
    any_periodic: bool,
    /// `order[start[c]..start[c + 1]]` are the particles of cell `c`.
    start: Vec<u32>,
    order: Vec<u32>,
    /// The positions the grid was built from, in cell order, one array per axis, relative to
    /// `lo` and rounded to f32: `xs[k][i]` is coordinate k of particle `order[i]`. The pair
    /// search reads a row of cells as consecutive values, four at a time, to test which
    /// particles may be in reach; those that may are then measured exactly from the positions.
    xs: [Vec<f32>; D],
    /// How far the distance from the f32 positions may be from the exact one, at most: the
    /// f32 test takes the reach plus this.
    slack: f64,
    /// Largest smoothing length of each cell's particles (empty unless built with h, and when
    /// all particles have one h, `h_max`).
    cell_h: Vec<f64>,
    h_max: f64,
    /// Built (or refreshed) with h, and every particle's the same.
    one_h: bool,
}

/// The cells to visit along one axis: `len` consecutive cells from `first`, wrapped on periodic
/// axes.
#[derive(Debug, Clone, Copy, Default)]
struct AxisRange {
    first: usize,
    len: usize,
}

impl<const D: usize> CellGrid<D> {
    /// Bins `x` into cells of side ≥ `side` over `[lo, hi]`, at most about `4 N + 64` cells.
    /// Positions outside the box are clamped into the edge cells (still found, just with more
    /// candidates). Searches may use any radius up to half the width of a periodic axis.
    pub fn build(
        x: &[Vector<D>],
        lo: Vector<D>,
        hi: Vector<D>,
        periodic: [bool; D],
        side: f64,
    ) -> Self {
        Self::build_with_h(x, None, lo, hi, periodic, side)
    }

    /// As [`CellGrid::build`], also recording the largest `h` per cell so that
    /// [`CellGrid::for_each_pair`] can skip cells that cannot hold a partner.
    pub fn build_with_h(
        x: &[Vector<D>],
        h: Option<&[f64]>,
        lo: Vector<D>,
        hi: Vector<D>,
        periodic: [bool; D],
        side: f64,
    ) -> Self {
        let mut grid = Self::empty(lo, hi, periodic, side, x.len());
        grid.fill(x, h);
        grid
    }

    /// [`CellGrid::build_with_h`] in place of this grid, into its own arrays: the simulation
    /// builds a grid at every evaluation, and arrays allocated afresh each time are what the
    /// allocator keeps resident after they are freed (docs/performance.md, "Memory").
    pub fn rebuild(
        &mut self,
        x: &[Vector<D>],
        h: Option<&[f64]>,
        lo: Vector<D>,
        hi: Vector<D>,
        periodic: [bool; D],
        side: f64,
    ) {
        let mut grid = Self::empty(lo, hi, periodic, side, x.len());
        grid.start = std::mem::take(&mut self.start);
        grid.order = std::mem::take(&mut self.order);
        grid.xs = std::mem::replace(&mut self.xs, std::array::from_fn(|_| Vec::new()));
        grid.cell_h = std::mem::take(&mut self.cell_h);
        grid.cell_h.clear();
        grid.fill(x, h);
        *self = grid;
    }

    /// A grid of no particles: the cells of side ≥ `side` over `[lo, hi]`, at most about
    /// `4 n + 64` of them.
    fn empty(lo: Vector<D>, hi: Vector<D>, periodic: [bool; D], side: f64, n: usize) -> Self {
        let width = hi - lo;
        let max_cells = (4 * n + 64) as f64;
        let mut side = side.max(f64::MIN_POSITIVE);
        let count = |s: f64| -> f64 { (0..D).map(|k| (width[k] / s).floor().max(1.0)).product() };
        if count(side) > max_cells {
            side *= (count(side) / max_cells).powf(1.0 / D as f64);
            while count(side) > max_cells {
                side *= 1.01;
            }
        }
        let mut dims = [1usize; D];
        let mut sides = Vector::<D>::zeros();
        let mut inv_side = Vector::<D>::zeros();
        for k in 0..D {
            let n = (width[k] / side).floor().max(1.0) as usize;
            dims[k] = n;
            sides[k] = width[k] / n as f64;
            inv_side[k] = n as f64 / width[k];
        }
        CellGrid {
            lo,
            width,
            side: sides,
            inv_side,
            dims,
            periodic,
            any_periodic: periodic.iter().any(|&p| p),
            start: Vec::new(),
            order: Vec::new(),
            xs: std::array::from_fn(|_| Vec::new()),
            slack: 0.0,
            cell_h: Vec::new(),
            h_max: 0.0,
            one_h: false,
        }
    }

    /// Bins `x` into the grid's cells, into the arrays it has (their capacity reused).
    fn fill(&mut self, x: &[Vector<D>], h: Option<&[f64]>) {
        let ncells: usize = self.dims.iter().product();
        let cell: Vec<u32> = x
            .par_iter()
            .with_min_len(PAR_MIN_LEN)
            .map(|p| self.cell_of(p) as u32)
            .collect();
        counting_sort(&cell, ncells, &mut self.start, &mut self.order);
        drop(cell);
        let (order, lo) = (&self.order, self.lo);
        for (k, xs) in self.xs.iter_mut().enumerate() {
            xs.clear();
            xs.par_extend(
                order
                    .par_iter()
                    .with_min_len(PAR_MIN_LEN)
                    .map(|&j| (x[j as usize][k] - lo[k]) as f32),
            );
        }
        self.slack = f32_slack::<D>(x, &self.lo, &self.width);
        if let Some(h) = h {
            self.refresh_h(h);
        }
    }

    /// Recomputes the per-cell largest h after the smoothing lengths changed (the density pass
    /// moves h after the grid is built); positions must be those the grid was built from.
    pub fn refresh_h(&mut self, h: &[f64]) {
        // One h for all (the liquid presets): every cell's largest h is that h, so none is
        // stored and the searches take `h_max` (a pass over h instead of one over the cells).
        let h0 = h.first().copied().unwrap_or(0.0);
        self.one_h = h.par_iter().with_min_len(PAR_MIN_LEN).all(|&x| x == h0);
        if self.one_h {
            self.h_max = h0;
            self.cell_h = Vec::new();
            return;
        }
        let ncells = self.start.len() - 1;
        let mut cell_h = std::mem::take(&mut self.cell_h);
        cell_h.clear();
        cell_h.par_extend(
            (0..ncells)
                .into_par_iter()
                .with_min_len(PAR_MIN_LEN / 4)
                .map(|c| {
                    let (s, e) = (self.start[c] as usize, self.start[c + 1] as usize);
                    self.order[s..e]
                        .iter()
                        .map(|&j| h[j as usize])
                        .fold(0.0, f64::max)
                }),
        );
        self.h_max = cell_h.iter().copied().fold(0.0, f64::max);
        self.cell_h = cell_h;
    }

    /// Marks the grid's f32 copy of the positions stale once the step's force passes are done
    /// (the particles move next). Its arrays are kept for the next [`CellGrid::rebuild`]. The
    /// unbuffered searches still work; [`CellGrid::for_each_pair_buffered`] and
    /// [`CellGrid::for_each_within_buffered`] then need the grid built again.
    pub fn mark_positions_stale(&mut self) {
        self.xs.iter_mut().for_each(Vec::clear);
    }

    /// The largest h of cell `c`'s particles (at most `h_max`, which it is when all h are one).
    #[inline]
    fn h_of_cell(&self, c: usize) -> f64 {
        self.cell_h.get(c).copied().unwrap_or(self.h_max)
    }

    /// Whether every particle had the same h when the grid was built or last refreshed with h.
    pub fn has_one_h(&self) -> bool {
        self.one_h
    }

    /// The largest h the grid was built with (0 without h).
    pub fn h_max(&self) -> f64 {
        self.h_max
    }

    #[inline]
    fn coord(&self, p: &Vector<D>, k: usize) -> usize {
        // `as` truncates towards zero (NaN to 0) and the clamp takes negatives to 0, so this is
        // floor-then-clamp without a libm call. Through i64: the portable x86-64 baseline
        // converts a double to a signed integer in one instruction, to an unsigned one only by
        // a longer, branching sequence.
        let c = ((p[k] - self.lo[k]) * self.inv_side[k]) as i64;
        c.clamp(0, self.dims[k] as i64 - 1) as usize
    }

    fn cell_of(&self, p: &Vector<D>) -> usize {
        let mut c = 0;
        for k in (0..D).rev() {
            c = c * self.dims[k] + self.coord(p, k);
        }
        c
    }

    /// The separation `a − b`, wrapped to the minimum image on periodic axes.
    #[inline]
    pub fn separation(&self, a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
        let mut d = a - b;
        if !self.any_periodic {
            return d;
        }
        for k in 0..D {
            if self.periodic[k] {
                let w = self.width[k];
                if d[k] > 0.5 * w {
                    d[k] -= w;
                } else if d[k] < -0.5 * w {
                    d[k] += w;
                }
            }
        }
        d
    }

    /// Per axis, the cells within `radius` of `xa`, each once.
    #[inline]
    fn ranges(&self, xa: &Vector<D>, radius: f64) -> [AxisRange; D] {
        let mut out = [AxisRange::default(); D];
        for k in 0..D {
            let n = self.dims[k];
            let c = self.coord(xa, k);
            let reach = self.reach_in_cells(radius, k);
            out[k] = if self.periodic[k] {
                if 2 * reach + 1 >= n {
                    AxisRange { first: 0, len: n }
                } else {
                    AxisRange {
                        first: (c + n - reach) % n,
                        len: 2 * reach + 1,
                    }
                }
            } else {
                let first = c.saturating_sub(reach);
                AxisRange {
                    first,
                    len: (c + reach).min(n - 1) - first + 1,
                }
            };
        }
        out
    }

    /// How many cells a search of `radius` spans along axis `k` either side of its own.
    #[inline]
    fn reach_in_cells(&self, radius: f64, k: usize) -> usize {
        let x = radius * self.inv_side[k];
        let t = x as i64; // x ≥ 0; signed, as in `coord`
        (t + i64::from((t as f64) < x)) as usize // ceil
    }

    /// The cells from which a search of at most `radius` may meet a particle with index below
    /// `limit` (the fluid, which comes first): those holding one, widened along each axis by
    /// the cells such a search spans (as [`CellGrid::for_each_within_below`] visits them:
    /// wrapped on periodic axes, clipped at the others' ends). A search from any other cell
    /// finds nothing, so it need not be made.
    pub fn near_below(&self, limit: usize, radius: f64) -> NearCells<'_, D> {
        let ncells = self.start.len() - 1;
        let mut kind_end = Vec::with_capacity(ncells);
        let mut near = Vec::with_capacity(ncells);
        for c in 0..ncells {
            let (s, e) = (self.start[c] as usize, self.start[c + 1] as usize);
            // Most cells hold one kind: one comparison each at either end.
            let below = if s == e || self.order[s] as usize >= limit {
                0
            } else if (self.order[e - 1] as usize) < limit {
                e - s
            } else {
                self.order[s..e].partition_point(|&j| (j as usize) < limit)
            };
            kind_end.push((s + below) as u32);
            near.push(below > 0);
        }
        let mut stride = 1;
        for k in 0..D {
            let n = self.dims[k];
            let reach = self.reach_in_cells(radius, k);
            if reach > 0 {
                let whole = self.periodic[k] && 2 * reach + 1 >= n;
                let from = near.clone();
                for c in (0..ncells).filter(|&c| from[c]) {
                    let ck = (c / stride) % n;
                    let line = c - ck * stride;
                    let (first, len) = if whole {
                        (0, n)
                    } else if self.periodic[k] {
                        ((ck + n - reach) % n, 2 * reach + 1)
                    } else {
                        let first = ck.saturating_sub(reach);
                        (first, (ck + reach).min(n - 1) - first + 1)
                    };
                    for o in 0..len {
                        let t = (first + o) % n;
                        near[line + t * stride] = true;
                    }
                }
            }
            stride *= n;
        }
        NearCells {
            grid: self,
            near,
            kind_end,
        }
    }

    /// Squared distance from `xa` to the nearest point of cell `coords` (minimum image).
    fn cell_distance2(&self, xa: &Vector<D>, coords: &[usize; D]) -> f64 {
        self.cell_distance2_from(xa, coords, 0)
    }

    /// As [`CellGrid::cell_distance2`], over the axes from `k0` on only (`k0 = 1`: the distance
    /// to a whole row of cells along axis 0).
    fn cell_distance2_from(&self, xa: &Vector<D>, coords: &[usize; D], k0: usize) -> f64 {
        let mut d2 = 0.0;
        for k in k0..D {
            let lo = self.lo[k] + coords[k] as f64 * self.side[k];
            let mut d = if xa[k] < lo {
                lo - xa[k]
            } else if xa[k] > lo + self.side[k] {
                xa[k] - lo - self.side[k]
            } else {
                0.0
            };
            if self.periodic[k] {
                d = d.min(self.width[k] - self.side[k] - d).max(0.0);
            }
            d2 += d * d;
        }
        d2
    }

    /// Visits the cells of `ranges` (last axis slowest); `f` gets the cell's index and
    /// coordinates and returns whether to scan it.
    #[inline]
    fn for_each_cell(&self, ranges: &[AxisRange; D], mut f: impl FnMut(usize, &[usize; D])) {
        let mut idx = [0usize; D];
        let mut coords = [0usize; D];
        loop {
            let mut cell = 0;
            for k in (0..D).rev() {
                // first < dims and idx < len ≤ dims: one subtraction wraps (no division).
                let mut c = ranges[k].first + idx[k];
                if c >= self.dims[k] {
                    c -= self.dims[k];
                }
                coords[k] = c;
                cell = cell * self.dims[k] + c;
            }
            f(cell, &coords);
            let mut k = 0;
            loop {
                if k == D {
                    return;
                }
                idx[k] += 1;
                if idx[k] < ranges[k].len {
                    break;
                }
                idx[k] = 0;
                k += 1;
            }
        }
    }

    #[inline]
    fn scan(
        &self,
        x: &[Vector<D>],
        xa: &Vector<D>,
        cell: usize,
        r2max: f64,
        f: &mut impl FnMut(usize, Vector<D>, f64),
    ) {
        let (s, e) = (self.start[cell] as usize, self.start[cell + 1] as usize);
        for &j in &self.order[s..e] {
            let j = j as usize;
            let r = self.separation(xa, &x[j]);
            let r2 = r.norm_squared();
            if r2 < r2max {
                f(j, r, r2);
            }
        }
    }

    /// Calls `f(j, r_aj, |r_aj|²)` for every particle `j` (including `a` itself if it is in `x`)
    /// with `|r_aj| < radius`. The order is fixed: cells in stencil order, particles by index
    /// within a cell.
    #[inline]
    pub fn for_each_within(
        &self,
        x: &[Vector<D>],
        xa: &Vector<D>,
        radius: f64,
        mut f: impl FnMut(usize, Vector<D>, f64),
    ) {
        let ranges = self.ranges(xa, radius);
        let r2max = radius * radius;
        self.for_each_cell(&ranges, |cell, _| self.scan(x, xa, cell, r2max, &mut f));
    }

    /// As [`CellGrid::for_each_within`], for the particles with index below `limit` only (the
    /// fluid particles, which come first). Particles are sorted by index within a cell, so a
    /// cell's scan stops at the first index ≥ `limit`: a cell of wall particles costs one
    /// comparison, not a distance per particle.
    #[inline]
    pub fn for_each_within_below(
        &self,
        x: &[Vector<D>],
        xa: &Vector<D>,
        radius: f64,
        limit: usize,
        mut f: impl FnMut(usize, Vector<D>, f64),
    ) {
        let ranges = self.ranges(xa, radius);
        let r2max = radius * radius;
        self.for_each_cell(&ranges, |cell, _| {
            let (s, e) = (self.start[cell] as usize, self.start[cell + 1] as usize);
            for &j in &self.order[s..e] {
                let j = j as usize;
                if j >= limit {
                    break;
                }
                let r = self.separation(xa, &x[j]);
                let r2 = r.norm_squared();
                if r2 < r2max {
                    f(j, r, r2);
                }
            }
        });
    }

    /// As [`CellGrid::for_each_pair`], in two passes: the candidates within range are first
    /// gathered into `buf` without a branch (each is written, and the count advances by the
    /// test), then `f` runs over them in the same order. The distance test of a cell stencil
    /// fails for about two candidates in three at random, which costs a mispredicted branch
    /// each when `f` runs inside the scan; this way the pair loop sees only partners.
    ///
    /// The cells of a row along axis 0 are consecutive, and so are their particles in `order`:
    /// a row of the stencil is scanned as one run (two where a periodic axis 0 wraps), with the
    /// radius of its largest h, instead of cell by cell. The candidates and their order are
    /// those of a scan cell by cell; a run may offer a few more (a corner cell out of reach, a
    /// cell of smaller h), which the caller's exact pair radius rejects.
    ///
    /// The positions are the grid's own copy in cell order (those it was built from), so a run
    /// is read as consecutive values, four at a time; `f` gets each partner's index and
    /// `r_ab`, `|r_ab|²` computed as from the particle's own position.
    #[inline]
    pub fn for_each_pair_buffered(
        &self,
        x: &[Vector<D>],
        xa: &Vector<D>,
        h_a: f64,
        zeta: f64,
        buf: &mut Vec<Candidate>,
        mut f: impl FnMut(usize, Vector<D>, f64),
    ) {
        let reach = zeta * h_a.max(self.h_max);
        let n = self.gather_rows(xa, reach, buf, |c0, len| {
            let h_run = if self.cell_h.is_empty() {
                h_a.max(self.h_max)
            } else {
                self.cell_h[c0..c0 + len].iter().fold(h_a, |m, &h| m.max(h))
            };
            zeta * h_run
        });
        // The candidates measured exactly: those within the largest reach are offered, a
        // superset of those within their run's (the caller's pair radius decides).
        self.offer(x, xa, reach * reach, &buf[..n], &mut f);
    }

    /// [`CellGrid::for_each_pair_buffered`] on a grid of one h ([`CellGrid::has_one_h`]), the
    /// candidates measured four at a time: `f(js, r_ab, r2, within)` gets four candidates'
    /// indices, their separations from `xa` (axis k in `r_ab[k]`) and `|r_ab|²` in lanes, and
    /// the mask of the lanes that the scalar search would offer (within the reach, and a
    /// candidate: a last pack's spare lanes repeat its last one). The same values in the same
    /// order as the scalar search's.
    #[inline]
    pub fn for_each_pack_buffered(
        &self,
        x: &[Vector<D>],
        xa: &Vector<D>,
        h_a: f64,
        zeta: f64,
        buf: &mut Vec<Candidate>,
        mut f: impl FnMut(&[usize; 4], &[f64x4; D], f64x4, f64x4),
    ) {
        debug_assert!(self.cell_h.is_empty(), "a grid of more than one h");
        let reach = zeta * h_a.max(self.h_max);
        let n = self.gather_rows(xa, reach, buf, |_, _| reach);
        let r2max = f64x4::splat(reach * reach);
        for places in buf[..n].chunks(4) {
            let last = places.len() - 1;
            let mut js = [0usize; 4];
            let mut d = [[0.0; 4]; D];
            for (lane, j) in js.iter_mut().enumerate() {
                *j = self.order[places[lane.min(last)] as usize] as usize;
                let s = self.separation(xa, &x[*j]);
                for k in 0..D {
                    d[k][lane] = s[k];
                }
            }
            let r_ab: [f64x4; D] = std::array::from_fn(|k| f64x4::new(d[k]));
            let r2 = dot_lanes(&r_ab, &r_ab);
            let mut within = r2.cmp_lt(r2max);
            if last < 3 {
                within &= FIRST_LANES[last];
            }
            f(&js, &r_ab, r2, within);
        }
    }

    /// As [`CellGrid::for_each_within`], the same particles in the same order, through the
    /// rows and the f32 test of [`CellGrid::for_each_pair_buffered`]: for a grid whose
    /// positions are those of `x` and not marked stale.
    #[inline]
    pub fn for_each_within_buffered(
        &self,
        x: &[Vector<D>],
        xa: &Vector<D>,
        radius: f64,
        buf: &mut Vec<Candidate>,
        mut f: impl FnMut(usize, Vector<D>, f64),
    ) {
        let n = self.gather_rows(xa, radius, buf, |_, _| radius);
        self.offer(x, xa, radius * radius, &buf[..n], &mut f);
    }

    /// Calls `f(j, r_aj, |r_aj|²)` for each candidate place of `places` whose exact distance
    /// is below √`r2max`, in their order.
    #[inline(always)]
    fn offer(
        &self,
        x: &[Vector<D>],
        xa: &Vector<D>,
        r2max: f64,
        places: &[Candidate],
        f: &mut impl FnMut(usize, Vector<D>, f64),
    ) {
        for &i in places {
            let j = self.order[i as usize] as usize;
            let d = self.separation(xa, &x[j]);
            let r2 = d.norm_squared();
            if r2 < r2max {
                f(j, d, r2);
            }
        }
    }

    /// Gathers into `buf` the places (of the cell order) of every particle that may lie within
    /// `radius_of(first cell, cells)` of `xa`, over the rows of the stencil of `reach` (the
    /// largest such radius), each row's cells along axis 0 as one run; returns their count.
    #[inline(always)]
    fn gather_rows(
        &self,
        xa: &Vector<D>,
        reach: f64,
        buf: &mut Vec<Candidate>,
        radius_of: impl Fn(usize, usize) -> f64,
    ) -> usize {
        assert_eq!(
            self.xs[0].len(),
            self.order.len(),
            "a pair search on a grid whose positions are stale"
        );
        let mut ranges = self.ranges(xa, reach);
        let (n0, r0) = (self.dims[0], ranges[0]);
        let runs = if r0.first + r0.len <= n0 {
            [(r0.first, r0.len), (0, 0)]
        } else {
            [(r0.first, n0 - r0.first), (0, r0.first + r0.len - n0)]
        };
        // Rows: the stencil with axis 0 pinned to its first cell.
        ranges[0] = AxisRange { first: 0, len: 1 };
        let a: [f32x4; D] = std::array::from_fn(|k| f32x4::splat((xa[k] - self.lo[k]) as f32));
        let mut n = 0;
        self.for_each_cell(&ranges, |row, coords| {
            let d2 = self.cell_distance2_from(xa, coords, 1);
            for &(first, len) in &runs {
                if len == 0 {
                    continue;
                }
                let c0 = row + first;
                let r = radius_of(c0, len);
                let (s, e) = (self.start[c0] as usize, self.start[c0 + len] as usize);
                if s == e || d2 >= r * r {
                    continue;
                }
                if buf.len() < n + (e - s) {
                    buf.resize(n + (e - s), 0);
                }
                // Rounded up past the f32 rounding of the square (relative 2⁻²⁴).
                let limit = ((r + self.slack) * (1.0 + 1e-6)).powi(2) as f32;
                n = if self.any_periodic {
                    self.gather::<true>(&a, s..e, limit, buf, n)
                } else {
                    self.gather::<false>(&a, s..e, limit, buf, n)
                };
            }
        });
        n
    }

    /// Writes every place of `run` (of the cell order) into `buf` from `n` on, advancing past
    /// those nearer to `a` (the f32 position of particle a, in every lane) than √`limit`;
    /// returns the new count. Four places at a time in the lanes of `f32x4`, then the four
    /// places written and the count advanced by the mask, without a branch. `PERIODIC`: each
    /// separation along a periodic axis wrapped to its nearer image (in f32, from the f32
    /// width; the slack covers it).
    #[inline(always)]
    fn gather<const PERIODIC: bool>(
        &self,
        a: &[f32x4; D],
        run: std::ops::Range<usize>,
        limit: f32,
        buf: &mut [Candidate],
        mut n: usize,
    ) -> usize {
        let limit4 = f32x4::splat(limit);
        let width: [f32; D] = std::array::from_fn(|k| self.width[k] as f32);
        let wrap = |k: usize, d: f32x4| {
            if !PERIODIC || !self.periodic[k] {
                return d;
            }
            let (w, half) = (f32x4::splat(width[k]), f32x4::splat(0.5 * width[k]));
            let above = d.cmp_gt(half);
            let below = d.cmp_lt(-half);
            above.blend(d - w, below.blend(d + w, d))
        };
        let packed_end = run.start + (run.end - run.start) / 4 * 4;
        for i in (run.start..packed_end).step_by(4) {
            let lanes = |k: usize| {
                let c: [f32; 4] = self.xs[k][i..i + 4].try_into().expect("four places");
                wrap(k, a[k] - f32x4::from(c))
            };
            let d = lanes(0);
            let mut r2 = d * d;
            for k in 1..D {
                let d = lanes(k);
                r2 += d * d;
            }
            let mask = r2.cmp_lt(limit4).move_mask() as usize;
            // The kept lanes packed to the front of four places (the rest are overwritten
            // later or lie past the count): one store of four and one table lookup.
            let (lanes, kept) = LEFT_PACK[mask];
            let base = i as Candidate;
            let dst: &mut [Candidate; 4] = (&mut buf[n..n + 4]).try_into().expect("four places");
            for k in 0..4 {
                dst[k] = base + lanes[k];
            }
            n += kept;
        }
        for i in packed_end..run.end {
            let mut r2 = 0.0f32;
            for k in 0..D {
                let mut d = a[k].to_array()[0] - self.xs[k][i];
                if PERIODIC && self.periodic[k] {
                    if d > 0.5 * width[k] {
                        d -= width[k];
                    } else if d < -0.5 * width[k] {
                        d += width[k];
                    }
                }
                r2 += d * d;
            }
            buf[n] = i as Candidate;
            n += usize::from(r2 < limit);
        }
        n
    }

    /// Calls `f(j, r_aj, |r_aj|²)` for every `j` with `|r_aj| < ζ max(h_a, h_j)`, and possibly
    /// some farther ones (the caller filters by the exact pair radius). Needs a grid built with
    /// h; cells whose particles are all too small and too far are skipped.
    #[inline]
    pub fn for_each_pair(
        &self,
        x: &[Vector<D>],
        xa: &Vector<D>,
        h_a: f64,
        zeta: f64,
        mut f: impl FnMut(usize, Vector<D>, f64),
    ) {
        let reach = zeta * h_a.max(self.h_max);
        let ranges = self.ranges(xa, reach);
        self.for_each_cell(&ranges, |cell, coords| {
            let r = zeta * h_a.max(self.h_of_cell(cell));
            if self.start[cell] == self.start[cell + 1] || self.cell_distance2(xa, coords) >= r * r
            {
                return;
            }
            self.scan(x, xa, cell, r * r, &mut f);
        });
    }
}

/// The stable counting sort of particle indices by cell: `order[start[c]..start[c + 1]]` are the
/// particles of cell `c` in index order. Such a sort has one result, so the work splits over
/// the threads however it likes: each part owns a range of cells, reads every particle's cell
/// and counts (then places) only its own, into its own slice of `start` (then `order`). All
/// arrays are allocated here, once, as the serial sort's.
fn counting_sort(cell: &[u32], ncells: usize, start: &mut Vec<u32>, order: &mut Vec<u32>) {
    let n = cell.len();
    let parts = rayon::current_num_threads().min(n / PAR_MIN_LEN).max(1);
    // start[c + 1] counts cell c first; the prefix sum then makes it the cell's end.
    start.clear();
    start.resize(ncells + 1, 0);
    let even: Vec<usize> = (0..=parts).map(|k| k * ncells / parts).collect();
    let count = |(c0, counts): (usize, &mut [u32])| {
        let c1 = c0 + counts.len();
        for &c in cell {
            let c = c as usize;
            if c >= c0 && c < c1 {
                counts[c - c0] += 1;
            }
        }
    };
    let slices = split_by(&mut start[1..], &even);
    if parts == 1 {
        slices.into_iter().for_each(count);
    } else {
        slices.into_par_iter().for_each(count);
    }
    for c in 0..ncells {
        start[c + 1] += start[c];
    }
    // Cell boundaries of the parts for the placing, splitting the particles about evenly.
    let mut bounds = vec![0usize];
    for k in 1..parts {
        let target = (k * n / parts) as u32;
        let c = start.partition_point(|&s| s < target).min(ncells);
        bounds.push(c.max(*bounds.last().unwrap_or(&0)));
    }
    bounds.push(ncells);
    // Every place is written below; zeroing first keeps it safe code.
    order.clear();
    order.resize(n, 0);
    let mut fill = start[..ncells].to_vec();
    let out_bounds: Vec<usize> = bounds.iter().map(|&c| start[c] as usize).collect();
    let place = |((c0, fill), (_, out)): (Piece<'_, u32>, Piece<'_, u32>)| {
        let (c1, base) = (c0 + fill.len(), start[c0]);
        for (i, &c) in cell.iter().enumerate() {
            let c = c as usize;
            if c >= c0 && c < c1 {
                let f = &mut fill[c - c0];
                out[(*f - base) as usize] = i as u32;
                *f += 1;
            }
        }
    };
    let work: Vec<_> = split_by(&mut fill, &bounds)
        .into_iter()
        .zip(split_by(order, &out_bounds))
        .collect();
    if parts == 1 {
        work.into_iter().for_each(place);
    } else {
        work.into_par_iter().for_each(place);
    }
}

/// An upper bound on how far a distance measured between the f32 positions of the grid (each
/// coordinate relative to `lo` and rounded to f32) is from the exact one. Each rounded
/// coordinate is within `|x − lo| 2⁻²⁴` of its value, so a separation along an axis is within
/// `2 X 2⁻²⁴` (X the largest `|x − lo|`), plus the subtraction's own rounding; the distance
/// within √D times that. Taken twice over, and with X at least the widest axis, which bounds
/// the rounding of a periodic width and of its wrap.
fn f32_slack<const D: usize>(x: &[Vector<D>], lo: &Vector<D>, width: &Vector<D>) -> f64 {
    let far = x
        .par_iter()
        .with_min_len(PAR_MIN_LEN)
        .map(|p| (0..D).map(|k| (p[k] - lo[k]).abs()).fold(0.0, f64::max))
        .reduce(|| 0.0, f64::max)
        .max(width.max());
    2.0 * (D as f64).sqrt() * 4.0 * far * f64::from(f32::EPSILON)
}

/// A piece of a slice and the index of its first element in the whole.
type Piece<'a, T> = (usize, &'a mut [T]);

/// `v` cut at the increasing `bounds` (from 0 to `v.len()`): each piece with its first index.
fn split_by<'a, T>(v: &'a mut [T], bounds: &[usize]) -> Vec<Piece<'a, T>> {
    let mut rest = v;
    let mut pieces = Vec::with_capacity(bounds.len().saturating_sub(1));
    for w in bounds.windows(2) {
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(w[1] - w[0]);
        pieces.push((w[0], head));
        rest = tail;
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute<const D: usize>(x: &[Vector<D>], a: usize, r: f64, grid: &CellGrid<D>) -> Vec<usize> {
        (0..x.len())
            .filter(|&j| grid.separation(&x[a], &x[j]).norm() < r)
            .collect()
    }

    fn check<const D: usize>(pts: Vec<[f64; D]>, radii: Vec<f64>, periodic: [bool; D]) {
        let x: Vec<Vector<D>> = pts.iter().map(|p| Vector::<D>::from(*p)).collect();
        let lo = Vector::<D>::zeros();
        let hi = Vector::<D>::repeat(1.0);
        let rmax = radii.iter().cloned().fold(0.0, f64::max);
        // Cells smaller than the largest radius, so searches span several cells.
        let grid = CellGrid::build_with_h(&x, Some(&radii), lo, hi, periodic, 0.5 * rmax);
        for (a, &ra) in radii.iter().enumerate() {
            // Pair search: every j within max(r_a, r_j) must be offered.
            let mut offered = Vec::new();
            grid.for_each_pair(&x, &x[a], ra, 1.0, |j, _, _| offered.push(j));
            let n = offered.len();
            offered.sort_unstable();
            offered.dedup();
            assert_eq!(n, offered.len(), "a pair candidate was offered twice");
            for j in 0..x.len() {
                let r = grid.separation(&x[a], &x[j]).norm();
                if r < ra.max(radii[j]) {
                    assert!(offered.contains(&j), "pair ({a}, {j}) at {r} missed");
                }
            }
            // The buffered search (rows as runs) offers the same partners in the same order.
            let within = |j: usize, r2: f64| r2 < ra.max(radii[j]).powi(2);
            let mut cell_by_cell = Vec::new();
            grid.for_each_pair(&x, &x[a], ra, 1.0, |j, _, r2| {
                if within(j, r2) {
                    cell_by_cell.push((j, r2));
                }
            });
            let mut buffered = Vec::new();
            grid.for_each_pair_buffered(&x, &x[a], ra, 1.0, &mut Vec::new(), |j, _, r2| {
                if within(j, r2) {
                    buffered.push((j, r2));
                }
            });
            assert_eq!(
                buffered, cell_by_cell,
                "buffered pair search of particle {a}"
            );
            if grid.has_one_h() {
                // The search in packs of four: the same partners, separations and distances,
                // bit for bit, in the same order.
                let bits = |j: usize, r: &Vector<D>, r2: f64| {
                    (
                        j,
                        r.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                        r2.to_bits(),
                    )
                };
                let mut scalar = Vec::new();
                grid.for_each_pair_buffered(&x, &x[a], ra, 1.0, &mut Vec::new(), |j, r, r2| {
                    scalar.push(bits(j, &r, r2))
                });
                let mut packed = Vec::new();
                let mut buf = Vec::new();
                grid.for_each_pack_buffered(&x, &x[a], ra, 1.0, &mut buf, |js, r, r2, within| {
                    let (r2, mask) = (r2.to_array(), within.move_mask());
                    for i in (0..4).filter(|i| mask >> i & 1 == 1) {
                        let r = Vector::<D>::from_fn(|k, _| r[k].to_array()[i]);
                        packed.push(bits(js[i], &r, r2[i]));
                    }
                });
                assert_eq!(packed, scalar, "pair search in packs of particle {a}");
            }
            // A search that finds a particle below the limit starts from a cell near one.
            let limit = x.len() / 2;
            let near = grid.near_below(limit, rmax);
            let mut below = Vec::new();
            grid.for_each_within_below(&x, &x[a], ra, limit, |j, r, r2| below.push((j, r, r2)));
            // Through the f32 test: the same particles, separations and order.
            let mut buffered = Vec::new();
            near.for_each_within_buffered(&x, &x[a], ra, &mut Vec::new(), |j, r, r2| {
                buffered.push((j, r, r2))
            });
            assert_eq!(
                buffered, below,
                "buffered search below {limit} of particle {a}"
            );
            let below = below.len();
            assert!(
                below == 0 || near.may_meet(&x[a]),
                "particle {a} is near {below}"
            );
            let mut found = Vec::new();
            grid.for_each_within(&x, &x[a], ra, |j, r, r2| {
                assert!((r2 - r.norm_squared()).abs() < 1e-15);
                found.push(j);
            });
            // The buffered within-search: the same particles, order and separations.
            let mut exact = Vec::new();
            grid.for_each_within(&x, &x[a], ra, |j, r, r2| exact.push((j, r, r2)));
            let mut buffered = Vec::new();
            grid.for_each_within_buffered(&x, &x[a], ra, &mut Vec::new(), |j, r, r2| {
                buffered.push((j, r, r2))
            });
            assert_eq!(buffered, exact, "buffered within-search of particle {a}");
            let n = found.len();
            found.sort_unstable();
            found.dedup();
            assert_eq!(n, found.len(), "a neighbour was visited twice");
            assert_eq!(found, brute(&x, a, ra, &grid), "particle {a}, radius {ra}");
        }
    }

    fn case<const D: usize>() -> impl Strategy<Value = (Vec<[f64; D]>, Vec<f64>, [bool; D])> {
        (1usize..120).prop_flat_map(|n| {
            (
                prop::collection::vec(prop::array::uniform::<_, D>(0.0..1.0f64), n),
                prop::collection::vec(0.01..0.5f64, n),
                prop::array::uniform::<_, D>(any::<bool>()),
            )
        })
    }

    proptest! {
        #[test]
        fn matches_brute_force_1d((p, r, per) in case::<1>()) { check(p, r, per); }
        #[test]
        fn matches_brute_force_2d((p, r, per) in case::<2>()) { check(p, r, per); }
        #[test]
        fn matches_brute_force_3d((p, r, per) in case::<3>()) { check(p, r, per); }
        /// One radius for all: the grid keeps no per-cell h (and the search in packs of four
        /// is checked against the scalar one).
        #[test]
        fn matches_brute_force_one_radius_1d((p, r, per) in case::<1>()) {
            let one = vec![r[0]; r.len()];
            check(p, one, per);
        }
        #[test]
        fn matches_brute_force_one_radius_2d((p, r, per) in case::<2>()) {
            let one = vec![r[0]; r.len()];
            check(p, one, per);
        }
        #[test]
        fn matches_brute_force_one_radius_3d((p, r, per) in case::<3>()) {
            let one = vec![r[0]; r.len()];
            check(p, one, per);
        }
    }

    #[test]
    fn the_left_pack_table_lists_each_masks_lanes_in_order() {
        for (mask, &(lanes, kept)) in LEFT_PACK.iter().enumerate() {
            let set: Vec<Candidate> = (0..4).filter(|l| mask >> l & 1 == 1).collect();
            assert_eq!(&lanes[..kept], &set[..], "mask {mask:04b}");
        }
    }

    #[test]
    fn counting_sort_in_parts_is_the_stable_sort() {
        // Enough particles for several parts, cells bunched so that parts are uneven.
        let n = 5 * PAR_MIN_LEN + 17;
        let ncells = 997;
        let cell: Vec<u32> = (0..n as u64)
            .map(|i| ((i * 2654435761 % 1000003) % (ncells as u64 / (1 + i % 3))) as u32)
            .collect();
        let mut expected: Vec<u32> = (0..n as u32).collect();
        expected.sort_by_key(|&i| cell[i as usize]);
        // The arrays are reused from one sort to the next, as a grid's rebuild reuses them.
        let (mut start, mut order) = (vec![7u32; 3], vec![9u32; 2 * n]);
        for threads in [1, 3, 7] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| counting_sort(&cell, ncells, &mut start, &mut order));
            assert_eq!(order, expected, "{threads} threads");
            for c in 0..ncells {
                let (s, e) = (start[c] as usize, start[c + 1] as usize);
                assert!(order[s..e].iter().all(|&i| cell[i as usize] == c as u32));
            }
        }
    }

    #[test]
    #[should_panic(expected = "positions are stale")]
    fn a_pair_search_needs_the_positions_the_grid_was_built_from() {
        let x = vec![Vector::<2>::new(0.2, 0.2), Vector::<2>::new(0.25, 0.2)];
        let mut grid = CellGrid::build(&x, Vector::zeros(), Vector::repeat(1.0), [false; 2], 0.1);
        grid.mark_positions_stale();
        // The searches given the positions still work without the copy.
        let mut seen = 0;
        grid.for_each_within(&x, &x[0], 0.1, |_, _, _| seen += 1);
        assert_eq!(seen, 2);
        grid.for_each_pair_buffered(&x, &x[0], 0.1, 1.0, &mut Vec::new(), |_, _, _| {});
    }

    /// Partners just inside and just outside the radius, far from the grid's corner, where
    /// the f32 positions of the pair search are coarsest, and across a periodic seam: the
    /// searches offer exactly those inside.
    fn exact_at_the_radius(periodic: [bool; 3], centre: Vector<3>) {
        let radius: f64 = 0.02;
        let lo = Vector::<3>::zeros();
        let hi = Vector::<3>::repeat(4000.0);
        let mut x = vec![centre];
        for k in 0..3 {
            for s in [-1.0, 1.0] {
                for f in [1.0 - 1e-9, 1.0 - 1e-10, 1.0 + 1e-10, 1.0 + 1e-9] {
                    let mut p = centre;
                    p[k] += s * radius * f;
                    if periodic[k] && p[k] >= 4000.0 {
                        p[k] -= 4000.0;
                    }
                    x.push(p);
                }
            }
        }
        let h = vec![radius; x.len()];
        let grid = CellGrid::build_with_h(&x, Some(&h), lo, hi, periodic, radius);
        let inside: Vec<usize> = (0..x.len())
            .filter(|&j| grid.separation(&x[0], &x[j]).norm_squared() < radius * radius)
            .collect();
        // Half of them inside (f64 keeps 4.5e-11 of the radius here), half outside.
        assert_eq!(inside.len(), 1 + 12, "partners just inside: {inside:?}");
        let mut offered = Vec::new();
        grid.for_each_pair_buffered(&x, &x[0], radius, 1.0, &mut Vec::new(), |j, _, r2| {
            if r2 < radius * radius {
                offered.push(j);
            }
        });
        offered.sort_unstable();
        assert_eq!(offered, inside, "pair search");
        let mut within = Vec::new();
        grid.for_each_within_buffered(&x, &x[0], radius, &mut Vec::new(), |j, _, _| within.push(j));
        within.sort_unstable();
        assert_eq!(within, inside, "within-search");
    }

    #[test]
    fn the_searches_are_exact_at_the_radius_far_from_the_corner() {
        exact_at_the_radius([false; 3], Vector::<3>::from([3999.3, 2000.1, 3000.7]));
        // Partners past the end of axis 0 wrap to its start.
        exact_at_the_radius(
            [true, false, true],
            Vector::<3>::from([3999.99, 2000.1, 3000.7]),
        );
    }

    /// Fluid (the first particles) in a few places, the others on a lattice around: every
    /// search that meets fluid starts from a cell `near_below` marks, across a periodic seam
    /// too, and most cells far from the fluid are not marked.
    fn near_cells_hold_every_search_that_meets_fluid<const D: usize>(periodic: [bool; D]) {
        let fluid = [[0.02; 3], [0.5, 0.97, 0.5], [0.31, 0.62, 0.08]];
        let mut x: Vec<Vector<D>> = fluid
            .iter()
            .map(|p| Vector::<D>::from_fn(|k, _| p[k]))
            .collect();
        let steps: usize = if D == 3 { 20 } else { 60 };
        let total = steps.pow(D as u32);
        for i in 0..total {
            x.push(Vector::<D>::from_fn(|k, _| {
                let c = (i / steps.pow(k as u32)) % steps;
                (c as f64 + 0.5) / steps as f64
            }));
        }
        let radius = 0.07;
        let grid = CellGrid::build(&x, Vector::zeros(), Vector::repeat(1.0), periodic, 0.05);
        let near = grid.near_below(fluid.len(), radius);
        let mut skipped = 0;
        for xa in &x {
            let mut met = 0;
            grid.for_each_within_below(&x, xa, radius, fluid.len(), |_, _, _| met += 1);
            if near.may_meet(xa) {
                continue;
            }
            assert_eq!(
                met, 0,
                "a search from {xa:?} meets fluid from an unmarked cell"
            );
            skipped += 1;
        }
        assert!(
            skipped > x.len() / 2,
            "only {skipped} of {} unmarked",
            x.len()
        );
    }

    /// A grid rebuilt in place holds what a grid built afresh holds, whatever it held before:
    /// more or fewer particles, other cells, per-cell h or none.
    #[test]
    fn a_rebuilt_grid_is_the_grid_built_afresh() {
        let points = |n: usize, seed: u64| -> Vec<Vector<3>> {
            let mut s = seed;
            let mut next = move || {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64
            };
            (0..n)
                .map(|_| Vector::<3>::new(next(), next(), next()))
                .collect()
        };
        let varying = |n: usize| -> Vec<f64> { (0..n).map(|i| 0.03 + 1e-5 * i as f64).collect() };
        let (lo, hi) = (Vector::<3>::zeros(), Vector::<3>::repeat(1.0));
        let periodic = [false, true, false];
        let x = points(3000, 1);
        for h in [varying(3000), vec![0.05; 3000]] {
            let fresh = CellGrid::build_with_h(&x, Some(&h), lo, hi, periodic, 0.1);
            let olds = [
                CellGrid::build_with_h(
                    &points(5000, 2),
                    Some(&varying(5000)),
                    lo,
                    hi,
                    [false; 3],
                    0.07,
                ),
                CellGrid::build(&points(500, 3), lo, hi, [true; 3], 0.2),
            ];
            for mut grid in olds {
                grid.rebuild(&x, Some(&h), lo, hi, periodic, 0.1);
                assert_eq!(grid.dims, fresh.dims);
                assert_eq!(grid.periodic, fresh.periodic);
                assert_eq!(grid.start, fresh.start);
                assert_eq!(grid.order, fresh.order);
                assert_eq!(grid.xs, fresh.xs);
                assert_eq!(grid.slack, fresh.slack);
                assert_eq!(grid.cell_h, fresh.cell_h);
                assert_eq!((grid.h_max, grid.one_h), (fresh.h_max, fresh.one_h));
            }
        }
        // Rebuilt without h after a build with per-cell h: none is left.
        let mut grid = CellGrid::build_with_h(&x, Some(&varying(3000)), lo, hi, periodic, 0.1);
        assert!(!grid.cell_h.is_empty());
        grid.rebuild(&x, None, lo, hi, periodic, 0.1);
        assert!(grid.cell_h.is_empty());
        assert_eq!((grid.h_max, grid.one_h), (0.0, false));
    }

    #[test]
    fn near_cells_2d() {
        near_cells_hold_every_search_that_meets_fluid::<2>([false, false]);
        near_cells_hold_every_search_that_meets_fluid::<2>([true, true]);
    }

    #[test]
    fn near_cells_3d() {
        near_cells_hold_every_search_that_meets_fluid::<3>([false, true, false]);
        near_cells_hold_every_search_that_meets_fluid::<3>([true, true, true]);
    }

    #[test]
    fn periodic_wrap_finds_neighbours_across_the_seam() {
        let x = vec![Vector::<1>::new(0.01), Vector::<1>::new(0.99)];
        let grid = CellGrid::build(&x, Vector::zeros(), Vector::repeat(1.0), [true], 0.1);
        let mut seen = vec![];
        grid.for_each_within(&x, &x[0], 0.1, |j, r, _| seen.push((j, r[0])));
        assert_eq!(seen.len(), 2);
        let (_, r) = seen.iter().find(|(j, _)| *j == 1).unwrap();
        assert!((r - 0.02).abs() < 1e-12);
    }
}
