//! A job's frames for the dashboard: the binary format of one frame ([`format`]) and the
//! frames read back from a recording ([`read`]). A running job's newest frame is kept in its
//! hub (`crate::stream`), so that it is served before the recorder flushes it.

pub mod format;
pub mod read;

pub use format::{encode, Field, Precision, SPH_FRAME};
pub use read::{find, list, Found, FrameKind, Source, Wanted};
