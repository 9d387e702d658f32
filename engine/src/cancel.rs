//! A caller's request to stop a run. The engine knows nothing of jobs or observers: it is handed
//! a hook it can poll, and polls it between the passes of a step, inside its long parallel passes
//! (the density and pair loops, once per task) and inside the long loops of the set-up, so that a
//! cancelled run returns [`EngineError::Cancelled`] within a fraction of a pass, however large.
//! A pass cut short leaves the state half-updated: a cancelled simulation is not stepped again.

use crate::error::EngineError;

/// A hook that answers `true` once the run should stop; any thread may call it.
#[derive(Clone, Copy, Default)]
pub struct Cancel<'a> {
    hook: Option<&'a (dyn Fn() -> bool + Sync)>,
}

impl std::fmt::Debug for Cancel<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cancel")
            .field("hook", &self.hook.is_some())
            .finish()
    }
}

impl<'a> Cancel<'a> {
    /// Never cancelled.
    pub const NEVER: Cancel<'static> = Cancel { hook: None };

    /// Polls `hook`, which should be cheap (an atomic load): it runs once per task of a pass.
    pub fn new(hook: &'a (dyn Fn() -> bool + Sync)) -> Self {
        Cancel { hook: Some(hook) }
    }

    /// Whether the run should stop now.
    #[inline]
    pub fn requested(&self) -> bool {
        self.hook.is_some_and(|f| f())
    }

    /// `Err(Cancelled)` once requested, at `step` (the step being computed, or 0 in the set-up).
    #[inline]
    pub(crate) fn check(&self, step: u64) -> Result<(), EngineError> {
        if self.requested() {
            Err(EngineError::Cancelled { step })
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicBool, Ordering};

    #[test]
    fn polls_its_hook() {
        let flag = AtomicBool::new(false);
        let hook = || flag.load(Ordering::Relaxed);
        let cancel = Cancel::new(&hook);
        assert!(!cancel.requested());
        assert_eq!(cancel.check(3), Ok(()));
        flag.store(true, Ordering::Relaxed);
        assert!(cancel.requested());
        assert_eq!(cancel.check(3), Err(EngineError::Cancelled { step: 3 }));
        assert!(!Cancel::NEVER.requested());
    }
}
