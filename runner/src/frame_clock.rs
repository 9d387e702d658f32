//! When a run's output frames are due ([`FrameClock`]).

/// When output frames are due: frame k at `t0 + k·interval`, each time computed from k rather
/// than accumulated (an accumulated `next += interval` stops growing once the interval is
/// below the rounding step of t, and the run never leaves its frame loop).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FrameClock {
    t0: f64,
    interval: f64,
    /// The index of the next frame; a float so that it never overflows (past 2^53 frames
    /// `k + 1 == k` and every step gets a frame, which validation's frame limit rules out).
    pub(crate) next: f64,
}

impl FrameClock {
    /// Relative slack of the comparisons, so that a step landing on a frame time up to rounding
    /// counts as reaching it.
    const SLACK: f64 = 1e-12;

    pub(crate) fn new(t0: f64, interval: f64) -> Self {
        FrameClock {
            t0,
            interval,
            next: 1.0,
        }
    }

    fn time_of(&self, k: f64) -> f64 {
        self.t0 + k * self.interval
    }

    /// Whether a frame is due at time `t`.
    pub(crate) fn due(&self, t: f64) -> bool {
        t >= self.time_of(self.next) * (1.0 - Self::SLACK)
    }

    /// After a frame at `t`: the first frame time beyond `t`.
    pub(crate) fn passed(&mut self, t: f64) {
        let beyond = t * (1.0 + Self::SLACK);
        let k = ((beyond - self.t0) / self.interval).floor() + 1.0;
        let mut k = if k.is_finite() {
            k.max(self.next)
        } else {
            self.next
        };
        // Rounding of the division may leave k one short; at most a few corrections.
        for _ in 0..4 {
            if self.time_of(k) > beyond || k + 1.0 == k {
                break;
            }
            k += 1.0;
        }
        self.next = k;
    }
}

#[cfg(test)]
mod tests {
    use super::FrameClock;

    /// The frame times a clock gives over steps of `dt` up to `end`.
    fn frames(interval: f64, dt: f64, end: f64) -> Vec<u64> {
        let mut clock = FrameClock::new(0.0, interval);
        let mut out = Vec::new();
        let mut t = 0.0;
        for step in 1..=((end / dt).round() as u64) {
            t = if step as f64 * dt >= end { end } else { t + dt };
            if clock.due(t) {
                out.push(step);
                clock.passed(t);
            }
        }
        out
    }

    #[test]
    fn frames_every_interval() {
        // dt 1e-3, a frame every 0.0025: at steps 3, 5, 8, 10 (t ≥ 0.0025 k).
        assert_eq!(frames(0.0025, 1e-3, 0.01), vec![3, 5, 8, 10]);
        // A frame interval below dt: one frame per step, never more.
        assert_eq!(frames(1e-5, 1e-3, 0.005), vec![1, 2, 3, 4, 5]);
    }

    #[test]
    fn an_interval_below_the_rounding_of_t_still_moves_on() {
        // 1e-300 is far below the rounding step of t ~ 1e-3: the old accumulated sum stayed
        // there; the computed index jumps past t at once.
        let mut clock = FrameClock::new(0.0, 1e-300);
        assert!(clock.due(1e-3));
        clock.passed(1e-3);
        assert!(clock.time_of(clock.next) > 1e-3);
        assert!(clock.due(2e-3));
        // When t / interval overflows, every later time is due: a frame per step, never a loop.
        let mut clock = FrameClock::new(0.0, 1e-320);
        clock.passed(1.0);
        assert!(clock.due(1.0 + 1e-9));
    }

    #[test]
    fn frame_times_are_computed_not_accumulated() {
        // 0.1 added 1000 times drifts from 100 by 1.4e-12; k·0.1 is within one rounding.
        let mut clock = FrameClock::new(0.0, 0.1);
        for k in 1..=1000 {
            let t = k as f64 * 0.1;
            assert!(clock.due(t), "frame {k}");
            clock.passed(t);
            assert_eq!(clock.next, (k + 1) as f64);
        }
    }
}
