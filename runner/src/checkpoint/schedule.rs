//! When the next checkpoint is due: every `interval` of simulation time (checkpoint k at
//! k·interval, computed rather than accumulated, as the frames are) and every `wall` of wall
//! time, whichever comes first.

use std::time::{Duration, Instant};

/// Why a checkpoint is due.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Due {
    /// The case's `output.checkpoint_interval` of simulation time: kept for good.
    Interval,
    /// The wall-clock interval: one of the rolling few.
    Wall,
}

#[derive(Debug, Clone)]
pub struct CheckpointSchedule {
    interval: Option<f64>,
    wall: Option<Duration>,
    /// The index of the next simulation-time checkpoint.
    next: f64,
    last_written: Instant,
}

impl CheckpointSchedule {
    /// Due every `interval` of simulation time and every `wall`, counting from `t` (a resumed
    /// run counts from its checkpoint's time) and from now.
    pub fn new(interval: Option<f64>, wall: Option<Duration>, t: f64) -> Self {
        let mut s = CheckpointSchedule {
            interval: interval.filter(|i| *i > 0.0 && i.is_finite()),
            wall,
            next: 1.0,
            last_written: Instant::now(),
        };
        s.written(t);
        s
    }

    /// Whether a checkpoint is due at simulation time `t`, and by which interval.
    pub fn due(&self, t: f64) -> Option<Due> {
        if self
            .interval
            .is_some_and(|i| t >= self.next * i * (1.0 - 1e-12))
        {
            Some(Due::Interval)
        } else if self.wall.is_some_and(|w| self.last_written.elapsed() >= w) {
            Some(Due::Wall)
        } else {
            None
        }
    }

    /// After a checkpoint at `t`.
    pub fn written(&mut self, t: f64) {
        self.last_written = Instant::now();
        if let Some(i) = self.interval {
            let k = ((t * (1.0 + 1e-12)) / i).floor() + 1.0;
            if k.is_finite() && k > self.next {
                self.next = k;
            }
            if self.next * i <= t {
                self.next += 1.0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn due_at_every_interval_of_simulation_time() {
        let mut s = CheckpointSchedule::new(Some(0.25), None, 0.0);
        let mut at = Vec::new();
        for step in 1..=100 {
            let t = step as f64 * 0.01;
            if s.due(t).is_some() {
                at.push(step);
                s.written(t);
            }
        }
        assert_eq!(at, vec![25, 50, 75, 100]);
        // A run resumed at t = 0.3 next checkpoints at 0.5.
        let s = CheckpointSchedule::new(Some(0.25), None, 0.3);
        assert_eq!(s.due(0.49), None);
        assert_eq!(s.due(0.5), Some(Due::Interval));
    }

    #[test]
    fn due_after_the_wall_interval() {
        let s = CheckpointSchedule::new(None, Some(Duration::ZERO), 0.0);
        assert_eq!(s.due(0.0), Some(Due::Wall));
        let s = CheckpointSchedule::new(None, Some(Duration::from_secs(3600)), 0.0);
        assert_eq!(s.due(1e9), None);
        let s = CheckpointSchedule::new(None, None, 0.0);
        assert_eq!(s.due(1e9), None);
    }
}
