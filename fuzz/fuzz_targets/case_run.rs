//! Case → scene → 5 steps on arbitrary bytes, with small limits so that an input runs in
//! milliseconds: a valid case either steps with finite diagnostics or fails with a named
//! error; nothing panics or hangs (libFuzzer's `-timeout` catches a hang).
#![no_main]

use libfuzzer_sys::fuzz_target;
use sph_proto::{parse_case, Limits};
use sph_runner::{run_steps, Quiet, RunError};

/// Small enough that 5 steps of any accepted case take milliseconds.
fn limits() -> Limits {
    Limits {
        max_particles: 1_500,
        ..Limits::default()
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(json) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(case) = parse_case(json, &limits()) else {
        return;
    };
    match run_steps(&case, &mut Quiet, Some(5)) {
        Ok(summary) => {
            let last = &summary.last;
            assert!(last.t.is_finite() && last.total_energy.is_finite(), "{last:?}");
        }
        Err(RunError::Cancelled { .. }) => unreachable!("nothing cancels"),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
});
