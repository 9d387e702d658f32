//! The MCAP readers on arbitrary bytes (seeded with real recordings, so that mutations are
//! truncations and corruptions of real files): reading and recovering never panic, and a
//! recovered file is itself readable.
#![no_main]

use std::io::Write;
use std::ops::ControlFlow;

use libfuzzer_sys::fuzz_target;
use sph_runner::recording;

fuzz_target!(|data: &[u8]| {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let path = dir.path().join("recording.mcap");
    std::fs::File::create(&path)
        .and_then(|mut f| f.write_all(data))
        .expect("writing the input");
    let _ = recording::read(&path);
    let _ = recording::for_each_message_lenient(&path, |_, _| ControlFlow::Continue(()));
    let partial = dir.path().join("recording.mcap.partial");
    std::fs::rename(&path, &partial).expect("renaming the input");
    if let Ok(recovered) = recording::recover(&partial, "fuzz") {
        recording::read(&recovered.path).expect("a recovered recording reads back");
    }
});
