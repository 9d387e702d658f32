//! The `.pvd` collection: ParaView's list of a time series' files, each with its time.

use std::io::{self, Write};

/// Writes the collection of `frames` (file name, time). Times are written in Rust's shortest
/// round-trip form, so they read back as the recorded `f64`s.
pub fn write(out: &mut dyn Write, frames: &[(String, f64)]) -> io::Result<()> {
    writeln!(out, r#"<?xml version="1.0"?>"#)?;
    writeln!(
        out,
        r#"<VTKFile type="Collection" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#
    )?;
    writeln!(out, "  <Collection>")?;
    for (file, t) in frames {
        // Our own file names: no character in them needs escaping.
        writeln!(
            out,
            r#"    <DataSet timestep="{t}" group="" part="0" file="{file}"/>"#
        )?;
    }
    writeln!(out, "  </Collection>")?;
    writeln!(out, "</VTKFile>")
}
