//! Writing results to files: the final state as CSV; the process's peak memory.

use std::io::Write;
use std::path::Path;

use sph_engine::Frame;

/// Writes a frame as CSV with a header, one particle per row.
pub fn write_csv(path: &Path, frame: &Frame) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "x,y,z,vx,vy,vz,rho,p,u,h,m")?;
    for i in 0..frame.x.len() {
        let (x, v) = (frame.x[i], frame.v[i]);
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{}",
            x[0],
            x[1],
            x[2],
            v[0],
            v[1],
            v[2],
            frame.rho[i],
            frame.p[i],
            frame.u[i],
            frame.h[i],
            frame.m[i]
        )?;
    }
    w.flush()
}

/// The peak resident set size of this process (Linux `VmHWM`), if the platform reports it.
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
