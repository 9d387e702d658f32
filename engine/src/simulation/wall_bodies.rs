//! [`WallBodies`]: the body each wall particle belongs to, kept as runs.
//!
//! A body is a wall block or the layers of a `solid` face, and its particles are consecutive,
//! so a tank of half a million wall particles has a handful of runs: 4 B per wall particle
//! (2 % of a 3D tank's memory) for a value only a force probe reads.

use super::setup::NO_BODY;

/// The body of each wall particle, as runs of consecutive particles with one body.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WallBodies {
    /// `(first, body)`: wall particles from `first` to the next run's `first` belong to `body`,
    /// `first` increasing from 0.
    runs: Vec<(usize, u32)>,
    len: usize,
}

impl WallBodies {
    /// The runs of `bodies` (one per wall particle); none given is `count` particles of no body.
    pub fn new(bodies: &[u32], count: usize) -> Self {
        if bodies.is_empty() {
            return WallBodies {
                runs: if count == 0 {
                    Vec::new()
                } else {
                    vec![(0, NO_BODY)]
                },
                len: count,
            };
        }
        let mut runs: Vec<(usize, u32)> = Vec::new();
        for (i, &b) in bodies.iter().enumerate() {
            if runs.last().is_none_or(|&(_, last)| last != b) {
                runs.push((i, b));
            }
        }
        WallBodies {
            runs,
            len: bodies.len(),
        }
    }

    /// The body of wall particle `i` (`NO_BODY` past the last).
    pub fn of(&self, i: usize) -> u32 {
        if i >= self.len {
            return NO_BODY;
        }
        let k = self.runs.partition_point(|&(first, _)| first <= i);
        self.runs[k - 1].1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_give_each_particle_its_body() {
        let bodies = [3, 3, 3, NO_BODY, NO_BODY, 0, 3, 3, 7];
        let w = WallBodies::new(&bodies, bodies.len());
        assert_eq!(w.runs.len(), 5);
        for (i, &b) in bodies.iter().enumerate() {
            assert_eq!(w.of(i), b, "particle {i}");
        }
        assert_eq!(w.of(bodies.len()), NO_BODY);
        let none = WallBodies::new(&[], 4);
        assert!((0..5).all(|i| none.of(i) == NO_BODY));
        assert_eq!(WallBodies::new(&[], 0).of(0), NO_BODY);
    }
}
