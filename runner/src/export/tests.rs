//! The writer's files parse as XML, declare the right counts, and their offsets and blocks
//! hold exactly the frame's values; an export writes one file per frame and the times.

use std::collections::HashMap;

use sph_engine::Frame;

use super::vtk_xml::{self, Particles};
use super::*;
use crate::recorder::Recorder;

fn frame(step: u64, t: f64, n: usize, seed: f64) -> Frame<'static> {
    let value = |i: usize, k: usize| seed + i as f64 * 0.25 + k as f64 / 7.0;
    Frame {
        step,
        t,
        x: (0..n)
            .map(|i| [value(i, 0), value(i, 1), value(i, 2)])
            .collect(),
        v: (0..n)
            .map(|i| [value(i, 3), -value(i, 4), value(i, 5)])
            .collect(),
        rho: (0..n).map(|i| 1000.0 + value(i, 6)).collect(),
        p: (0..n).map(|i| value(i, 7) * 1e3).collect(),
        u: (0..n).map(|i| value(i, 8)).collect(),
        h: (0..n).map(|i| 0.01 + value(i, 9) * 1e-3).collect(),
        m: (0..n).map(|i| 0.1 + value(i, 10)).collect(),
    }
}

/// A parsed file: the XML's arrays (name → (type, components, offset)), the piece's
/// attributes and the appended bytes after the `_`.
struct Parsed {
    arrays: HashMap<String, (String, usize, usize)>,
    piece: HashMap<String, String>,
    appended: Vec<u8>,
}

fn parse(bytes: &[u8]) -> Parsed {
    let open = b"<AppendedData encoding=\"raw\">\n   _";
    let at = bytes
        .windows(open.len())
        .position(|w| w == open)
        .expect("an appended block");
    let tail = b"\n  </AppendedData>\n</VTKFile>\n";
    assert!(bytes.ends_with(tail), "the file ends with the closing tags");
    // The XML around the raw bytes must be well-formed on its own.
    let mut xml = String::from_utf8(bytes[..at + open.len() - 1].to_vec()).unwrap();
    xml.push_str("</AppendedData></VTKFile>");
    let doc = roxmltree::Document::parse(&xml).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.attribute("byte_order"), Some("LittleEndian"));
    assert_eq!(root.attribute("header_type"), Some("UInt64"));
    let piece = doc.descendants().find(|n| n.has_tag_name("Piece")).unwrap();
    let arrays = doc
        .descendants()
        .filter(|n| n.has_tag_name("DataArray"))
        .map(|n| {
            assert_eq!(n.attribute("format"), Some("appended"));
            let number = |a: &str| n.attribute(a).unwrap().parse::<usize>().unwrap();
            let entry = (
                n.attribute("type").unwrap().to_string(),
                number("NumberOfComponents"),
                number("offset"),
            );
            (n.attribute("Name").unwrap().to_string(), entry)
        })
        .collect();
    Parsed {
        arrays,
        piece: piece
            .attributes()
            .map(|a| (a.name().to_string(), a.value().to_string()))
            .collect(),
        appended: bytes[at + open.len()..bytes.len() - tail.len()].to_vec(),
    }
}

impl Parsed {
    /// The block of array `name`, after checking its byte count against `n` values.
    fn block(&self, name: &str, n: usize) -> &[u8] {
        let (ty, components, offset) = &self.arrays[name];
        let size = if ty == "UInt8" { 1 } else { 8 };
        let count = u64::from_le_bytes(self.appended[*offset..offset + 8].try_into().unwrap());
        assert_eq!(count as usize, n * components * size, "{name}'s byte count");
        &self.appended[offset + 8..offset + 8 + count as usize]
    }
    fn f64s(&self, name: &str, n: usize) -> Vec<f64> {
        let block = self.block(name, n);
        block
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }
    fn i64s(&self, name: &str, n: usize) -> Vec<i64> {
        let block = self.block(name, n);
        block
            .chunks(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }
}

fn written(format: Format, fluid: &Frame, wall: Option<&Frame>) -> Vec<u8> {
    let mut out = Vec::new();
    vtk_xml::write(&mut out, format, &Particles { fluid, wall }).unwrap();
    out
}

#[test]
fn vtp_holds_every_particle_and_value() {
    let (fluid, wall) = (frame(3, 0.5, 5, 1.0), frame(0, 0.0, 3, -2.0));
    let parsed = parse(&written(Format::Vtp, &fluid, Some(&wall)));
    let n = 8;
    assert_eq!(parsed.piece["NumberOfPoints"], "8");
    assert_eq!(parsed.piece["NumberOfVerts"], "8");
    // The blocks follow each other without gaps and fill the appended data exactly.
    let mut spans: Vec<_> = parsed
        .arrays
        .keys()
        .map(|k| {
            let (_, _, offset) = parsed.arrays[k];
            (offset, offset + 8 + parsed.block(k, n).len())
        })
        .collect();
    spans.sort();
    assert_eq!(spans[0].0, 0);
    assert!(spans.windows(2).all(|w| w[0].1 == w[1].0), "{spans:?}");
    assert_eq!(spans.last().unwrap().1, parsed.appended.len());

    let both = [&fluid, &wall];
    let points: Vec<f64> = both
        .iter()
        .flat_map(|f| f.x.iter().flatten().copied())
        .collect();
    let velocity: Vec<f64> = both
        .iter()
        .flat_map(|f| f.v.iter().flatten().copied())
        .collect();
    assert_eq!(parsed.f64s("Points", n), points);
    assert_eq!(parsed.f64s("velocity", n), velocity);
    for (name, values) in [
        ("rho", both.map(|f| f.rho.clone())),
        ("p", both.map(|f| f.p.clone())),
        ("u", both.map(|f| f.u.clone())),
        ("h", both.map(|f| f.h.clone())),
        ("m", both.map(|f| f.m.clone())),
    ] {
        assert_eq!(parsed.f64s(name, n), values.concat(), "{name}");
    }
    assert_eq!(parsed.i64s("id", n), [0, 1, 2, 3, 4, 0, 1, 2]);
    assert_eq!(parsed.block("kind", n), [0, 0, 0, 0, 0, 1, 1, 1]);
    assert_eq!(parsed.i64s("connectivity", n), (0..8).collect::<Vec<_>>());
    assert_eq!(parsed.i64s("offsets", n), (1..9).collect::<Vec<_>>());
    assert!(!parsed.arrays.contains_key("types"));
}

#[test]
fn vtu_has_vertex_cells() {
    let fluid = frame(1, 0.1, 4, 0.0);
    let parsed = parse(&written(Format::Vtu, &fluid, None));
    assert_eq!(parsed.piece["NumberOfPoints"], "4");
    assert_eq!(parsed.piece["NumberOfCells"], "4");
    assert_eq!(parsed.block("types", 4), [1, 1, 1, 1]);
    assert_eq!(parsed.block("kind", 4), [0, 0, 0, 0]);
    assert_eq!(parsed.i64s("offsets", 4), [1, 2, 3, 4]);
}

#[test]
fn an_empty_frame_is_a_valid_file() {
    let parsed = parse(&written(Format::Vtp, &frame(0, 0.0, 0, 0.0), None));
    assert_eq!(parsed.piece["NumberOfPoints"], "0");
    assert!(parsed.block("Points", 0).is_empty());
}

#[test]
fn formats_parse_by_name_only() {
    assert_eq!("vtp".parse::<Format>(), Ok(Format::Vtp));
    assert_eq!("vtu".parse::<Format>(), Ok(Format::Vtu));
    let e = "vtk".parse::<Format>().unwrap_err();
    assert!(e.contains("\"vtk\"") && e.contains("vtp"), "{e}");
}

#[test]
fn export_writes_each_frame_with_the_latest_walls_and_the_times() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rec.mcap");
    // As the runner records: a step's walls after its fluid frame, and walls that moved at
    // 0.15 belong to the frames from 0.2 on.
    let walls: Vec<Frame<'static>> = [(0, 0.0), (15, 0.15), (20, 0.2)]
        .iter()
        .map(|&(step, t)| frame(step, t, 2 + step as usize / 10, 5.0 + t))
        .collect();
    let fluid: Vec<Frame<'static>> = (0..4)
        .map(|k| frame(10 * k, 0.1 * k as f64, 4, k as f64))
        .collect();
    let mut r = Recorder::create(&path, "{}").unwrap();
    r.particles(&fluid[0]).unwrap();
    r.boundary(&walls[0]).unwrap();
    r.particles(&fluid[1]).unwrap();
    r.boundary(&walls[1]).unwrap();
    r.particles(&fluid[2]).unwrap();
    r.boundary(&walls[2]).unwrap();
    r.particles(&fluid[3]).unwrap();
    r.finish().unwrap();

    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let exported = export(&path, Format::Vtp, &mut DirSink(out.clone())).unwrap();
    let names: Vec<_> = exported.frames.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "frame_000000.vtp",
            "frame_000001.vtp",
            "frame_000002.vtp",
            "frame_000003.vtp"
        ]
    );
    for (k, wall) in [(0, 0), (1, 0), (2, 2), (3, 2)] {
        let bytes = std::fs::read(out.join(names[k])).unwrap();
        let expected = written(Format::Vtp, &fluid[k], Some(&walls[wall]));
        assert!(
            bytes == expected,
            "frame {k} is not fluid {k} with walls {wall}"
        );
    }

    let pvd = std::fs::read_to_string(out.join(COLLECTION)).unwrap();
    let doc = roxmltree::Document::parse(&pvd).expect("well-formed XML");
    let sets: Vec<(String, f64)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .map(|n| {
            let t = n.attribute("timestep").unwrap().parse().unwrap();
            (n.attribute("file").unwrap().to_string(), t)
        })
        .collect();
    assert_eq!(sets, exported.frames);
    let times: Vec<f64> = fluid.iter().map(|f| f.t).collect();
    assert_eq!(sets.iter().map(|s| s.1).collect::<Vec<_>>(), times);
}

#[test]
fn a_file_that_is_no_recording_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("not.mcap");
    std::fs::write(&path, "hello").unwrap();
    let e = export(&path, Format::Vtu, &mut DirSink(dir.path().into())).unwrap_err();
    assert!(matches!(e, ExportError::Recording(_)), "{e}");
    assert!(!dir.path().join(COLLECTION).exists());
}
