//! The binary frame format of `GET /v1/jobs/{id}/frames/{k}` (`application/x-sph-frame`):
//! one frame's particles as columns a browser reads straight into typed arrays.
//!
//! ```text
//! offset        size  content
//! 0             4     ASCII "SPHF"
//! 4             4     u32 little-endian: H, the length of the header in bytes
//! 8             H     UTF-8 JSON header (below)
//! 8 + H         pad   zero bytes up to the next multiple of 8 from the start of the body
//! B = 8+H+pad   n·w   the first field's column: n little-endian values of w bytes
//! B + n·w       n·w   the second field's column, and so on in the header's order
//! ```
//!
//! The header:
//! `{"index":k,"step":s,"t":t,"particles":n,"dimension":d,"precision":"f32"|"f64",
//!   "fields":[{"name":"x","min":a,"max":b}, ...]}`;
//! `w` is 4 for `f32`, 8 for `f64`. `min` and `max` are those of the field's f64 values
//! (before any cast to f32), `null` for a frame without particles. Every column starts at a
//! multiple of 8 bytes, so a reader can view it as a `Float32Array`/`Float64Array` in place.
//! Fields: `x y z` (position; the axes beyond the case's dimension are 0), `vx vy vz`
//! (velocity), `rho p u h m` (density, pressure, specific internal energy, smoothing length,
//! mass) and the derived `speed` (|v|).

use serde::Serialize;
use sph_engine::Frame;

/// The media type of an encoded frame.
pub const SPH_FRAME: &str = "application/x-sph-frame";

/// The first four bytes of an encoded frame.
pub const MAGIC: &[u8; 4] = b"SPHF";

/// A column the format can carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    X,
    Y,
    Z,
    Vx,
    Vy,
    Vz,
    Rho,
    P,
    U,
    H,
    M,
    Speed,
}

impl Field {
    /// The recorded fields, in their default order (`speed` is derived, so not among them).
    pub const RECORDED: [Field; 11] = [
        Field::X,
        Field::Y,
        Field::Z,
        Field::Vx,
        Field::Vy,
        Field::Vz,
        Field::Rho,
        Field::P,
        Field::U,
        Field::H,
        Field::M,
    ];

    /// Every field a request may name: the recorded ones, then `speed`.
    pub const ALL: [Field; 12] = {
        let mut all = [Field::Speed; 12];
        let mut i = 0;
        while i < Field::RECORDED.len() {
            all[i] = Field::RECORDED[i];
            i += 1;
        }
        all
    };

    pub fn name(self) -> &'static str {
        match self {
            Field::X => "x",
            Field::Y => "y",
            Field::Z => "z",
            Field::Vx => "vx",
            Field::Vy => "vy",
            Field::Vz => "vz",
            Field::Rho => "rho",
            Field::P => "p",
            Field::U => "u",
            Field::H => "h",
            Field::M => "m",
            Field::Speed => "speed",
        }
    }

    pub fn from_name(name: &str) -> Option<Field> {
        Field::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Particle `i`'s value.
    fn value(self, frame: &Frame, i: usize) -> f64 {
        match self {
            Field::X => frame.x[i][0],
            Field::Y => frame.x[i][1],
            Field::Z => frame.x[i][2],
            Field::Vx => frame.v[i][0],
            Field::Vy => frame.v[i][1],
            Field::Vz => frame.v[i][2],
            Field::Rho => frame.rho[i],
            Field::P => frame.p[i],
            Field::U => frame.u[i],
            Field::H => frame.h[i],
            Field::M => frame.m[i],
            Field::Speed => {
                let [a, b, c] = frame.v[i];
                (a * a + b * b + c * c).sqrt()
            }
        }
    }
}

/// The width of the columns' values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    F32,
    F64,
}

impl Precision {
    pub fn from_name(name: &str) -> Option<Precision> {
        match name {
            "f32" => Some(Precision::F32),
            "f64" => Some(Precision::F64),
            _ => None,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }

    fn bytes(self) -> usize {
        match self {
            Precision::F32 => 4,
            Precision::F64 => 8,
        }
    }
}

#[derive(Serialize)]
struct Header<'a> {
    index: u64,
    step: u64,
    t: f64,
    particles: usize,
    dimension: u8,
    precision: &'a str,
    fields: Vec<FieldRange>,
}

#[derive(Serialize)]
struct FieldRange {
    name: &'static str,
    min: Option<f64>,
    max: Option<f64>,
}

/// The range of a field's values (`None` without particles).
fn range(frame: &Frame, field: Field) -> (Option<f64>, Option<f64>) {
    let n = frame.rho.len();
    if n == 0 {
        return (None, None);
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let v = field.value(frame, i);
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (Some(lo), Some(hi))
}

/// Encodes frame `index` of a case of `dimension` with `fields` at `precision` (see the
/// module's documentation).
pub fn encode(
    frame: &Frame,
    index: u64,
    dimension: u8,
    fields: &[Field],
    precision: Precision,
) -> Vec<u8> {
    let n = frame.rho.len();
    let header = Header {
        index,
        step: frame.step,
        t: frame.t,
        particles: n,
        dimension,
        precision: precision.name(),
        fields: fields
            .iter()
            .map(|&f| {
                let (min, max) = range(frame, f);
                FieldRange {
                    name: f.name(),
                    min,
                    max,
                }
            })
            .collect(),
    };
    // Plain data: serializing cannot fail (a NaN would be written as null).
    let json = serde_json::to_vec(&header).unwrap_or_default();
    let body = (8 + json.len()).next_multiple_of(8);
    let mut out = Vec::with_capacity(body + fields.len() * n * precision.bytes());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(&json);
    out.resize(body, 0);
    for &field in fields {
        for i in 0..n {
            let v = field.value(frame, i);
            match precision {
                Precision::F32 => out.extend_from_slice(&(v as f32).to_le_bytes()),
                Precision::F64 => out.extend_from_slice(&v.to_le_bytes()),
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame<'static> {
        Frame {
            step: 7,
            t: 0.25,
            x: vec![[1.0, 2.0, 0.0], [-1.0, 4.0, 0.0], [0.5, 3.0, 0.0]].into(),
            v: vec![[3.0, 4.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]].into(),
            rho: vec![1.0, 0.125, 0.5].into(),
            p: vec![1.0, 0.1, 0.3].into(),
            u: vec![2.5, 2.0, 1.5].into(),
            h: vec![0.01; 3].into(),
            m: vec![0.001; 3].into(),
        }
    }

    /// The header and the columns of an encoded frame.
    fn decode(bytes: &[u8]) -> (serde_json::Value, &[u8]) {
        assert_eq!(&bytes[..4], MAGIC);
        let h = u32::from_le_bytes(bytes[4..8].try_into().unwrap()) as usize;
        let header = serde_json::from_slice(&bytes[8..8 + h]).unwrap();
        let body = (8 + h).next_multiple_of(8);
        assert!(bytes[8 + h..body].iter().all(|&b| b == 0), "zero padding");
        (header, &bytes[body..])
    }

    #[test]
    fn columns_follow_the_padded_header_in_the_order_asked() {
        let bytes = encode(&frame(), 3, 2, &[Field::X, Field::Speed], Precision::F64);
        let (header, columns) = decode(&bytes);
        assert_eq!(header["index"], 3);
        assert_eq!(header["step"], 7);
        assert_eq!(header["particles"], 3);
        assert_eq!(header["dimension"], 2);
        assert_eq!(header["precision"], "f64");
        assert_eq!(header["fields"][0]["name"], "x");
        assert_eq!(header["fields"][0]["min"], -1.0);
        assert_eq!(header["fields"][0]["max"], 1.0);
        assert_eq!(header["fields"][1]["max"], 5.0);
        let values: Vec<f64> = columns
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(values, [1.0, -1.0, 0.5, 5.0, 0.0, 1.0]);
    }

    #[test]
    fn f32_columns_are_the_values_cast() {
        let bytes = encode(&frame(), 0, 2, &[Field::P], Precision::F32);
        let (header, columns) = decode(&bytes);
        assert_eq!(header["precision"], "f32");
        assert_eq!(columns.len(), 12);
        let values: Vec<f32> = columns
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(values, [1.0f32, 0.1f64 as f32, 0.3f64 as f32]);
    }

    #[test]
    fn an_empty_frame_has_null_ranges_and_no_columns() {
        let mut empty = frame();
        for v in [
            &mut empty.rho,
            &mut empty.p,
            &mut empty.u,
            &mut empty.h,
            &mut empty.m,
        ] {
            v.to_mut().clear();
        }
        empty.x.to_mut().clear();
        empty.v.to_mut().clear();
        let bytes = encode(&empty, 0, 1, &Field::RECORDED, Precision::F32);
        let (header, columns) = decode(&bytes);
        assert!(header["fields"][0]["min"].is_null());
        assert_eq!(header["fields"].as_array().unwrap().len(), 11);
        assert!(columns.is_empty());
        assert_eq!(bytes.len() % 8, 0);
    }

    #[test]
    fn every_name_reads_back() {
        for f in Field::ALL {
            assert_eq!(Field::from_name(f.name()), Some(f));
        }
        assert_eq!(Field::from_name("vel"), None);
        assert_eq!(Precision::from_name("f16"), None);
    }
}
