//! A vector field on a regular grid (the flow solver's velocity field) as
//! a VTK ImageData file (`.vti`, for ParaView): one 3-component `velocity`
//! array on the grid's nodes, in VTK's XML format, stored as the
//! [`VtkEncoding`] says (by default appended as zlib-compressed
//! little-endian fp64: compact and exact; VTK's reader and ParaView open
//! every encoding directly). The same array writer as the `.vtp` files.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use super::vtk_xml::{ArrayWriter, Values, VtkEncoding};
use crate::error::Error;
use crate::math::Real;

/// The nodes of a regular grid of cubic cells: `dims` nodes along each
/// axis, node `(i, j, k)` at the centre of its cell, `origin + ((i + 1/2)
/// h, (j + 1/2) h, (k + 1/2) h)` with `h = spacing` (`origin` is the low
/// corner of the box the cells fill). Values on it are listed x fastest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageGrid {
    /// Nodes along each axis.
    pub dims: [usize; 3],
    /// Low corner of the box of cells.
    pub origin: [Real; 3],
    /// Node spacing (the side of a cell).
    pub spacing: Real,
}

impl ImageGrid {
    /// Nodes of the grid (`usize::MAX` when their count overflows).
    pub fn nodes(&self) -> usize {
        self.dims.iter().try_fold(1usize, |acc, &n| acc.checked_mul(n)).unwrap_or(usize::MAX)
    }
}

/// Writes `velocity`, one vector per node of `grid` (x fastest), to `path`
/// as VTK ImageData, its array in `encoding`.
///
/// # Errors
/// [`Error::LengthMismatch`] when `velocity` does not hold one vector per
/// node, [`Error::File`] when the file cannot be created or written.
pub fn write_vti(path: &Path, grid: &ImageGrid, velocity: &[[Real; 3]], encoding: VtkEncoding) -> Result<(), Error> {
    if velocity.len() != grid.nodes() {
        return Err(Error::LengthMismatch { name: "velocity", found: velocity.len(), expected: grid.nodes() });
    }
    let file_error = |e: std::io::Error| Error::File { path: path.display().to_string(), message: e.to_string() };
    let file = File::create(path).map_err(file_error)?;
    let mut out = BufWriter::new(file);
    write_to(&mut out, grid, velocity, encoding).and_then(|()| out.flush()).map_err(file_error)
}

fn write_to(
    out: &mut impl Write,
    grid: &ImageGrid,
    velocity: &[[Real; 3]],
    encoding: VtkEncoding,
) -> std::io::Result<()> {
    let [nx, ny, nz] = grid.dims;
    let h = grid.spacing;
    // Nodes sit at cell centres: the first is half a spacing into the box.
    let origin = grid.origin.map(|o| o + 0.5 * h);
    let extent = format!("0 {} 0 {} 0 {}", nx - 1, ny - 1, nz - 1);
    let mut arrays = ArrayWriter::new(encoding);
    writeln!(out, r#"<?xml version="1.0"?>"#)?;
    writeln!(out, r#"<VTKFile type="ImageData" {}>"#, arrays.root_attributes())?;
    writeln!(
        out,
        r#"  <ImageData WholeExtent="{extent}" Origin="{:?} {:?} {:?}" Spacing="{h:?} {h:?} {h:?}">"#,
        origin[0], origin[1], origin[2]
    )?;
    writeln!(out, r#"    <Piece Extent="{extent}">"#)?;
    writeln!(out, r#"      <PointData Vectors="velocity">"#)?;
    let values = Values::Float64(velocity.iter().flatten().copied().collect());
    arrays.array(out, "        ", r#"Name="velocity" NumberOfComponents="3""#, &values, 3)?;
    writeln!(out, "      </PointData>")?;
    writeln!(out, "    </Piece>")?;
    writeln!(out, "  </ImageData>")?;
    arrays.finish(out)?;
    writeln!(out, "</VTKFile>")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_raw_values() {
        let grid = ImageGrid { dims: [2, 1, 1], origin: [0.0, 1.0, 2.0], spacing: 0.5 };
        let velocity = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
        let mut bytes = Vec::new();
        write_to(&mut bytes, &grid, &velocity, VtkEncoding::Binary).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        assert!(text.contains(r#"WholeExtent="0 1 0 0 0 0" Origin="0.25 1.25 2.25" Spacing="0.5 0.5 0.5""#), "{text}");
        let marker = br#"encoding="raw">_"#;
        let start = bytes.windows(marker.len()).position(|w| w == marker).unwrap() + marker.len();
        assert_eq!(u64::from_le_bytes(bytes[start..start + 8].try_into().unwrap()), 48);
        let value = |i: usize| f64::from_le_bytes(bytes[start + 8 + 8 * i..start + 16 + 8 * i].try_into().unwrap());
        assert_eq!((0..6).map(value).collect::<Vec<_>>(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    }

    /// The zlib and text encodings hold the same values (decoded with the
    /// reader's own block decoder).
    #[test]
    fn every_encoding_holds_the_values() {
        use super::super::vtk_xml::{Blob, Layout};
        let grid = ImageGrid { dims: [2, 1, 1], origin: [0.0; 3], spacing: 1.0 };
        let velocity = [[0.1, -0.0, 3.0], [4.0, 5e-324, 6.0]];
        let flat: Vec<f64> = velocity.iter().flatten().copied().collect();
        let bytes_of = |encoding| {
            let mut bytes = Vec::new();
            write_to(&mut bytes, &grid, &velocity, encoding).unwrap();
            bytes
        };
        let zlib = bytes_of(VtkEncoding::Zlib);
        assert!(String::from_utf8_lossy(&zlib).contains(r#"compressor="vtkZLibDataCompressor""#));
        let marker = br#"encoding="raw">_"#;
        let start = zlib.windows(marker.len()).position(|w| w == marker).unwrap() + marker.len();
        let layout = Layout::new(Some("UInt64"), None, Some("vtkZLibDataCompressor")).unwrap();
        let data = Blob::Raw(&zlib[start..]).array(0, layout, 48).unwrap();
        let values: Vec<f64> = data.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
        assert_eq!(
            values.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            flat.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
        let text = String::from_utf8(bytes_of(VtkEncoding::Ascii)).unwrap();
        assert!(text.contains("0.1 -0 3\n4 5e-324 6\n"), "{text}");
    }

    #[test]
    fn a_field_of_the_wrong_length_is_refused() {
        let grid = ImageGrid { dims: [2, 1, 1], origin: [0.0; 3], spacing: 1.0 };
        let path = Path::new("never-written.vti");
        let error = write_vti(path, &grid, &[[0.0; 3]], VtkEncoding::Ascii).unwrap_err();
        assert_eq!(error, Error::LengthMismatch { name: "velocity", found: 1, expected: 2 });
        assert!(!path.exists());
    }
}
