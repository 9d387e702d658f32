//! A checkpoint's bytes (docs/checkpoints.md):
//!
//! | bytes | what |
//! |---|---|
//! | 8 | magic `SPHCKPT\0` |
//! | 4 | format version, u32 little-endian ([`VERSION`]) |
//! | 4 | header length H, u32 little-endian |
//! | H | header, UTF-8 JSON: `{"case", "dimension", "step", "t", "entries": [{"name", "kind", "width", "len"}]}` |
//! | … | payload: each entry in the header's order — `real` 8 bytes (f64 LE), `count` 8 bytes (u64 LE), `reals` len × 8 bytes (f64 LE), `indices` len × 4 bytes (u32 LE) |
//! | 4 | CRC-32 (IEEE) of every byte before it, u32 little-endian |
//!
//! Reals are stored as their bits: a restart is bit-exact. The header's `t` is for people and
//! listings; the exact time is the payload's `t`.

use serde::{Deserialize, Serialize};

use super::image::{StateImage, Value};

pub const MAGIC: &[u8; 8] = b"SPHCKPT\0";
/// The format version this build writes and reads.
pub const VERSION: u32 = 1;
/// The largest header read (the case is in it; cases are far smaller).
const MAX_HEADER: usize = 64 << 20;

/// Why a checkpoint file could not be read.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FormatError {
    #[error("not a checkpoint (its first bytes are not SPHCKPT)")]
    NotACheckpoint,
    #[error("checkpoint format version {found}; this build reads version {VERSION}")]
    Version { found: u32 },
    #[error("truncated: {found} bytes, {expected} expected")]
    Truncated { expected: u64, found: u64 },
    #[error("checksum mismatch: stored {stored:08x}, computed {computed:08x}")]
    Checksum { stored: u32, computed: u32 },
    #[error("bad header: {0}")]
    Header(String),
}

/// What a checkpoint says of itself, besides its state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// The case as submitted.
    pub case: String,
    pub dimension: usize,
    pub step: u64,
    /// Simulation time (for listings; the payload holds it exactly).
    pub t: f64,
    pub entries: Vec<Entry>,
}

/// One value of the payload.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    pub name: String,
    /// `real`, `count`, `reals` or `indices`.
    pub kind: String,
    /// Reals per particle (`reals` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<usize>,
    /// Entries (`reals`: reals, so `width` × particles; `indices`: indices).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub len: Option<usize>,
}

/// A checkpoint's bytes, from its header fields and its state.
pub fn encode(case: &str, dimension: usize, step: u64, t: f64, image: &StateImage) -> Vec<u8> {
    let mut out = Vec::with_capacity(16 + case.len() + image.bytes() + 4);
    write(&mut out, case, dimension, step, t, image).expect("writing to memory succeeds");
    out
}

/// Writes a checkpoint to `w` as it goes, the CRC-32 computed on the way (no copy of the whole
/// file in memory); returns the bytes written.
pub fn write(
    w: &mut impl std::io::Write,
    case: &str,
    dimension: usize,
    step: u64,
    t: f64,
    image: &StateImage,
) -> std::io::Result<u64> {
    let entries = image
        .values
        .iter()
        .map(|(name, v)| Entry {
            name: name.clone(),
            kind: v.kind().to_string(),
            width: match v {
                Value::Reals { width, .. } => Some(*width),
                _ => None,
            },
            len: match v {
                Value::Reals { data, .. } => Some(data.len()),
                Value::Indices(d) => Some(d.len()),
                _ => None,
            },
        })
        .collect();
    let header = Header {
        case: case.to_string(),
        dimension,
        step,
        t,
        entries,
    };
    let header = serde_json::to_vec(&header).expect("a header of strings and numbers serialises");
    let mut out = Checksummed {
        w,
        crc: crc32fast::Hasher::new(),
        written: 0,
        buf: Vec::with_capacity(1 << 16),
    };
    out.put(MAGIC)?;
    out.put(&VERSION.to_le_bytes())?;
    out.put(&(header.len() as u32).to_le_bytes())?;
    out.put(&header)?;
    for (_, v) in &image.values {
        match v {
            Value::Real(x) => out.put(&x.to_le_bytes())?,
            Value::Count(x) => out.put(&x.to_le_bytes())?,
            Value::Reals { data, .. } => {
                for x in data {
                    out.put(&x.to_le_bytes())?;
                }
            }
            Value::Indices(d) => {
                for x in d {
                    out.put(&x.to_le_bytes())?;
                }
            }
        }
    }
    out.drain()?;
    let crc = out.crc.clone().finalize();
    out.w.write_all(&crc.to_le_bytes())?;
    Ok(out.written + 4)
}

/// A writer that checksums what passes through it, in blocks of 64 KiB.
struct Checksummed<'a, W: std::io::Write> {
    w: &'a mut W,
    crc: crc32fast::Hasher,
    written: u64,
    buf: Vec<u8>,
}

impl<W: std::io::Write> Checksummed<'_, W> {
    fn put(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        self.buf.extend_from_slice(bytes);
        if self.buf.len() >= 1 << 16 {
            self.drain()?;
        }
        Ok(())
    }

    fn drain(&mut self) -> std::io::Result<()> {
        self.crc.update(&self.buf);
        self.w.write_all(&self.buf)?;
        self.written += self.buf.len() as u64;
        self.buf.clear();
        Ok(())
    }
}

/// The header alone, checking the magic and the version (a listing reads no more).
pub fn decode_header(bytes: &[u8]) -> Result<(Header, usize), FormatError> {
    if bytes.len() < 8 || &bytes[..8] != MAGIC {
        return Err(FormatError::NotACheckpoint);
    }
    let word = |at: usize| -> Result<u32, FormatError> {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")))
            .ok_or(FormatError::Truncated {
                expected: at as u64 + 4,
                found: bytes.len() as u64,
            })
    };
    let version = word(8)?;
    if version != VERSION {
        return Err(FormatError::Version { found: version });
    }
    let len = word(12)? as usize;
    if len > MAX_HEADER {
        return Err(FormatError::Header(format!("a header of {len} bytes")));
    }
    let text = bytes.get(16..16 + len).ok_or(FormatError::Truncated {
        expected: 16 + len as u64,
        found: bytes.len() as u64,
    })?;
    let header: Header =
        serde_json::from_slice(text).map_err(|e| FormatError::Header(e.to_string()))?;
    Ok((header, 16 + len))
}

/// A whole checkpoint: its header and its state, after checking the magic, version, length
/// and checksum.
pub fn decode(bytes: &[u8]) -> Result<(Header, StateImage), FormatError> {
    let (header, start) = decode_header(bytes)?;
    let mut payload = 0u64;
    for e in &header.entries {
        let n = e.len.unwrap_or(0) as u64;
        payload = payload.saturating_add(match e.kind.as_str() {
            "real" | "count" => 8,
            "reals" => n.saturating_mul(8),
            "indices" => n.saturating_mul(4),
            other => return Err(FormatError::Header(format!("`{}` of kind {other}", e.name))),
        });
    }
    let expected = (start as u64).saturating_add(payload).saturating_add(4);
    if bytes.len() as u64 != expected {
        return Err(FormatError::Truncated {
            expected,
            found: bytes.len() as u64,
        });
    }
    let body = bytes.len() - 4;
    let stored = u32::from_le_bytes(bytes[body..].try_into().expect("4 bytes"));
    let computed = crc32fast::hash(&bytes[..body]);
    if stored != computed {
        return Err(FormatError::Checksum { stored, computed });
    }
    let mut at = start;
    let mut next = |n: usize| {
        let s = &bytes[at..at + n];
        at += n;
        s
    };
    let mut image = StateImage::default();
    for e in &header.entries {
        let len = e.len.unwrap_or(0);
        let value = match e.kind.as_str() {
            "real" => Value::Real(f64::from_le_bytes(next(8).try_into().expect("8 bytes"))),
            "count" => Value::Count(u64::from_le_bytes(next(8).try_into().expect("8 bytes"))),
            "reals" => {
                let width = e.width.unwrap_or(1);
                if width == 0 || len % width != 0 {
                    return Err(FormatError::Header(format!(
                        "`{}`: {len} reals are not rows of {width}",
                        e.name
                    )));
                }
                let data = next(8 * len)
                    .chunks_exact(8)
                    .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
                    .collect();
                Value::Reals { width, data }
            }
            _ => Value::Indices(
                next(4 * len)
                    .chunks_exact(4)
                    .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")))
                    .collect(),
            ),
        };
        image.values.push((e.name.clone(), value));
    }
    Ok((header, image))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<u8> {
        let mut image = StateImage::default();
        image.push("t", Value::Real(0.1 + 0.2));
        image.push("step", Value::Count(7));
        image.push(
            "x",
            Value::Reals {
                width: 2,
                data: vec![1.0, -0.0, f64::MIN_POSITIVE, 3.5],
            },
        );
        image.push("neighbours", Value::Indices(vec![3, 4]));
        encode("{\"name\":\"c\"}", 2, 7, 0.3, &image)
    }

    #[test]
    fn round_trips_bit_for_bit() {
        let bytes = sample();
        let (header, image) = decode(&bytes).unwrap();
        assert_eq!(header.step, 7);
        assert_eq!(header.case, "{\"name\":\"c\"}");
        assert_eq!(image.real("t").unwrap().to_bits(), (0.1f64 + 0.2).to_bits());
        let Some(Value::Reals { data, .. }) = image.get("x") else {
            panic!("x")
        };
        assert_eq!(data[1].to_bits(), (-0.0f64).to_bits());
        assert_eq!(encode(&header.case, 2, 7, 0.3, &image), bytes);
    }

    #[test]
    fn every_damage_is_named() {
        let bytes = sample();
        assert_eq!(
            decode(&bytes[..bytes.len() - 9]).unwrap_err(),
            FormatError::Truncated {
                expected: bytes.len() as u64,
                found: bytes.len() as u64 - 9,
            }
        );
        let mut flipped = bytes.clone();
        let at = flipped.len() - 12;
        flipped[at] ^= 0x10;
        assert!(matches!(
            decode(&flipped),
            Err(FormatError::Checksum { .. })
        ));
        let mut version = bytes.clone();
        version[8] = 9;
        assert_eq!(
            decode(&version).unwrap_err(),
            FormatError::Version { found: 9 }
        );
        assert_eq!(
            decode(b"PK\x03\x04 not ours").unwrap_err(),
            FormatError::NotACheckpoint
        );
        assert!(matches!(
            decode(&bytes[..20]),
            Err(FormatError::Truncated { .. })
        ));
        for cut in 0..bytes.len() {
            assert!(decode(&bytes[..cut]).is_err(), "cut at {cut}");
        }
    }
}
