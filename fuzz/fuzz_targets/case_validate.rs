//! Case parsing and validation on arbitrary bytes: never a panic; every refusal names a JSON
//! pointer that is well formed (RFC 6901: empty or starting with `/`); every accepted case
//! respects the limits it was validated against.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sph_proto::{parse_case, Limits};

fuzz_target!(|data: &[u8]| {
    let Ok(json) = std::str::from_utf8(data) else {
        return;
    };
    // Small enough that building the scene of an accepted case stays cheap.
    let limits = Limits {
        max_particles: 100_000,
        ..Limits::default()
    };
    match parse_case(json, &limits) {
        Ok(case) => {
            assert!(case.particle_count() <= limits.max_particles);
            // What validation accepted, the engine's scene builder must accept too.
            let _ = sph_runner::scene::scene_from_case(&case);
        }
        Err(e) => {
            for error in e.errors() {
                assert!(
                    error.pointer.is_empty() || error.pointer.starts_with('/'),
                    "pointer {:?}",
                    error.pointer
                );
                assert!(!error.detail.is_empty());
            }
        }
    }
});
