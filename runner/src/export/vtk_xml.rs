//! A small writer of VTK XML files, one per frame: `PolyData` (`.vtp`) or `UnstructuredGrid`
//! (`.vtu`), every particle a vertex cell.
//!
//! The layout (VTK's "XML file formats"): the arrays are not inline but in one
//! `<AppendedData encoding="raw">` block after the XML, each as a little-endian `UInt64` byte
//! count (`header_type="UInt64"`) followed by its values; each `<DataArray>` names its block by
//! `offset`, counted from the byte after the `_` that opens the block. Raw rather than base64:
//! no encoding cost, and a frame of f64 stays exactly the recorded values. Every offset follows
//! from the particle count, so the XML is written first and the values streamed after it,
//! without building any array in memory.
//!
//! Arrays: `Points` (x y z), point data `velocity` (vx vy vz), `rho`, `p`, `u`, `h`, `m` (all
//! Float64), `id` (Int64, the particle's index in its own frame) and `kind` (UInt8, 0 fluid,
//! 1 wall); the vertex cells' `connectivity` and `offsets` (Int64) and, for `.vtu`, `types`
//! (UInt8, 1 = `VTK_VERTEX`).

use std::io::{self, Write};

use sph_engine::Frame;

use super::Format;

/// `kind` of a fluid particle.
pub const FLUID: u8 = 0;
/// `kind` of a wall particle.
pub const WALL: u8 = 1;

/// VTK's cell type of a single point.
const VTK_VERTEX: u8 = 1;

/// The particles of one exported file: a fluid frame and the wall particles beside it.
#[derive(Debug, Clone, Copy)]
pub struct Particles<'a> {
    pub fluid: &'a Frame<'a>,
    pub wall: Option<&'a Frame<'a>>,
}

impl<'a> Particles<'a> {
    fn parts(&self) -> impl Iterator<Item = (u8, &'a Frame<'a>)> + Clone {
        std::iter::once((FLUID, self.fluid)).chain(self.wall.map(|w| (WALL, w)))
    }

    fn len(&self) -> usize {
        self.parts().map(|(_, f)| f.x.len()).sum()
    }
}

/// What a `<DataArray>` holds.
#[derive(Clone, Copy)]
enum Array {
    Points,
    Velocity,
    /// A scalar field: its name and where a frame keeps it.
    Scalar(&'static str, for<'f> fn(&'f Frame<'_>) -> &'f [f64]),
    Id,
    Kind,
    Connectivity,
    Offsets,
    Types,
}

impl Array {
    fn name(self) -> &'static str {
        match self {
            Array::Points => "Points",
            Array::Velocity => "velocity",
            Array::Scalar(name, _) => name,
            Array::Id => "id",
            Array::Kind => "kind",
            Array::Connectivity => "connectivity",
            Array::Offsets => "offsets",
            Array::Types => "types",
        }
    }

    /// VTK's type name, components and bytes per value.
    fn layout(self) -> (&'static str, usize, usize) {
        match self {
            Array::Points | Array::Velocity => ("Float64", 3, 8),
            Array::Scalar(..) => ("Float64", 1, 8),
            Array::Id | Array::Connectivity | Array::Offsets => ("Int64", 1, 8),
            Array::Kind | Array::Types => ("UInt8", 1, 1),
        }
    }

    /// Bytes of the block's values (its `UInt64` count not included).
    fn bytes(self, n: usize) -> usize {
        let (_, components, size) = self.layout();
        n * components * size
    }
}

const POINT_DATA: [Array; 8] = [
    Array::Velocity,
    Array::Scalar("rho", |f| &f.rho),
    Array::Scalar("p", |f| &f.p),
    Array::Scalar("u", |f| &f.u),
    Array::Scalar("h", |f| &f.h),
    Array::Scalar("m", |f| &f.m),
    Array::Id,
    Array::Kind,
];

/// Writes `particles` as one VTK XML file of `format` to `out`.
pub fn write(out: &mut dyn Write, format: Format, particles: &Particles<'_>) -> io::Result<()> {
    let n = particles.len();
    let (grid, cells) = match format {
        Format::Vtp => ("PolyData", "Verts"),
        Format::Vtu => ("UnstructuredGrid", "Cells"),
    };
    let mut cell_arrays = vec![Array::Connectivity, Array::Offsets];
    if format == Format::Vtu {
        cell_arrays.push(Array::Types);
    }
    let mut offset = 0usize;
    let mut tag = |out: &mut dyn Write, array: Array| -> io::Result<()> {
        let (ty, components, _) = array.layout();
        writeln!(
            out,
            r#"        <DataArray type="{ty}" Name="{}" NumberOfComponents="{components}" format="appended" offset="{offset}"/>"#,
            array.name()
        )?;
        offset += 8 + array.bytes(n);
        Ok(())
    };
    writeln!(out, r#"<?xml version="1.0"?>"#)?;
    writeln!(
        out,
        r#"<VTKFile type="{grid}" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#
    )?;
    writeln!(out, "  <{grid}>")?;
    let piece = match format {
        Format::Vtp => format!(r#"NumberOfPoints="{n}" NumberOfVerts="{n}""#),
        Format::Vtu => format!(r#"NumberOfPoints="{n}" NumberOfCells="{n}""#),
    };
    writeln!(out, "    <Piece {piece}>")?;
    writeln!(out, r#"      <PointData Scalars="rho" Vectors="velocity">"#)?;
    for array in POINT_DATA {
        tag(out, array)?;
    }
    writeln!(out, "      </PointData>")?;
    writeln!(out, "      <Points>")?;
    tag(out, Array::Points)?;
    writeln!(out, "      </Points>")?;
    writeln!(out, "      <{cells}>")?;
    for &array in &cell_arrays {
        tag(out, array)?;
    }
    writeln!(out, "      </{cells}>")?;
    writeln!(out, "    </Piece>")?;
    writeln!(out, "  </{grid}>")?;
    write!(out, "  <AppendedData encoding=\"raw\">\n   _")?;
    for array in POINT_DATA
        .into_iter()
        .chain([Array::Points])
        .chain(cell_arrays)
    {
        block(out, array, particles, n)?;
    }
    write!(out, "\n  </AppendedData>\n</VTKFile>\n")
}

/// One appended block: its byte count, then its values in particle order.
fn block(out: &mut dyn Write, array: Array, particles: &Particles<'_>, n: usize) -> io::Result<()> {
    out.write_all(&(array.bytes(n) as u64).to_le_bytes())?;
    let f64s = |out: &mut dyn Write, values: &[f64]| -> io::Result<()> {
        values
            .iter()
            .try_for_each(|v| out.write_all(&v.to_le_bytes()))
    };
    let mut index = 0i64;
    for (kind, frame) in particles.parts() {
        match array {
            Array::Points => frame.x.iter().try_for_each(|x| f64s(out, x))?,
            Array::Velocity => frame.v.iter().try_for_each(|v| f64s(out, v))?,
            Array::Scalar(_, values) => f64s(out, values(frame))?,
            Array::Id => {
                (0..frame.x.len() as i64).try_for_each(|i| out.write_all(&i.to_le_bytes()))?
            }
            Array::Kind => out.write_all(&vec![kind; frame.x.len()])?,
            Array::Connectivity | Array::Offsets => {
                // Cell i is point i; its offset is where it ends in `connectivity`.
                let shift = i64::from(matches!(array, Array::Offsets));
                for _ in 0..frame.x.len() {
                    out.write_all(&(index + shift).to_le_bytes())?;
                    index += 1;
                }
            }
            Array::Types => out.write_all(&vec![VTK_VERTEX; frame.x.len()])?,
        }
    }
    Ok(())
}
