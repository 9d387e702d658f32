//! The two traits a physics term of the pair loop implements (ARCHITECTURE.md, "How to add a
//! term"). Terms compile statically into the pair loop: every method is inlined into the loop
//! of each combination of term groups (`forces/mod.rs`), so a term costs what its arithmetic
//! costs, and a term that is off is `None` and never called.

use crate::lane::Lane;

use super::pair::{Own, Pair, PairLanes};

/// A term with its own part of the pair loop, as PySPH's equations have `loop`/`post_loop`:
/// what it reads of particle a before a's pairs, what it does per pair, and what it gives a's
/// rates after them. The pair loop calls each term at a fixed hook in a fixed order, and adds
/// what a term gives to the shared rates (`a`, `du`, `dρ`) itself: the order of those
/// additions is the contract of bit-identical results (`forces/mod.rs`).
pub trait PairTerm<const D: usize> {
    /// What the term keeps of particle a over its pairs: what it read of a, and its own sums.
    type Sums;
    /// What one pair gives the loop: a contribution to a shared rate, or a value another term
    /// takes (a switch's `ᾱ_ab`).
    type Gives;
    /// What the term gives particle a after its pairs.
    type Rate;

    /// Before a's pairs.
    fn start(&self, a: &Own<D>) -> Self::Sums;

    /// A partner within a's own support (a itself included), before the distance test; `p_b`
    /// is its pressure.
    #[inline(always)]
    fn neighbour(&self, _sums: &mut Self::Sums, _p_b: f64) {}

    /// One pair at r > 0.
    fn pair(&self, sums: &mut Self::Sums, pair: &Pair<D>) -> Self::Gives;

    /// After a's pairs.
    fn finish(&self, sums: Self::Sums, a: &Own<D>) -> Self::Rate;
}

/// An artificial viscosity: its `Π_ab` enters the momentum and energy equations through the
/// pressure scalar of the pair, `P_a/(Ω_a ρ_a²) ∂W(h_a) + P_b/(Ω_b ρ_b²) ∂W(h_b) + Π_ab F̄_ab`
/// (docs/numerics.md, "Equations of motion"), which the loop sums as one expression.
pub trait PiTerm {
    /// `Π_ab` of the pair.
    fn pi<const D: usize>(&self, pair: &Pair<D>) -> f64;

    /// `Π_ab` of four pairs, one per lane, for the plain loop's lanes (`packed.rs`): in each
    /// lane the same operations in the same order as [`PiTerm::pi`], so the same value bit
    /// for bit.
    fn pi_lanes<L: Lane>(&self, pairs: &PairLanes<L>) -> L;
}
