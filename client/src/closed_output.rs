//! A reader that stops reading (`sph schema | head -1`) ends the output, quietly.
//!
//! Rust ignores SIGPIPE, so a write to a closed pipe fails with `BrokenPipe`, and `println!`
//! panics on it with a backtrace. A Unix tool would be killed by the signal without a word.
//! Here the panic is caught instead. Its message is not printed, and the command ends with
//! 141, the status a shell reports for a process killed by SIGPIPE (128 + 13). Because it
//! unwinds, what was open (a recording, say) is dropped and closed as on any other early end.
//! Setting SIGPIPE back to its default would need `unsafe`, which the workspace forbids.

use std::any::Any;
use std::panic;

/// The exit status of a command whose output was closed under it.
pub const STATUS: u8 = 141;

/// Silences the panic of a print to a closed pipe; every other panic is reported as before.
pub fn install() {
    let report = panic::take_hook();
    panic::set_hook(Box::new(move |info| {
        if !is_closed_output(info.payload()) {
            report(info);
        }
    }));
}

/// Whether a panic's payload is `println!`'s on a closed stdout (or `eprintln!`'s on stderr).
pub fn is_closed_output(payload: &(dyn Any + Send)) -> bool {
    let message = payload
        .downcast_ref::<String>()
        .map(String::as_str)
        .or_else(|| payload.downcast_ref::<&str>().copied());
    message.is_some_and(|m| {
        (m.starts_with("failed printing to stdout") || m.starts_with("failed printing to stderr"))
            && m.contains("Broken pipe")
    })
}
