//! File formats: CSV, VTK XML PolyData, LAMMPS/LIGGGHTS data, extended XYZ.
//!
//! | format | extension | box stored | rules stored | for |
//! | --- | --- | --- | --- | --- |
//! | [`Format::Csv`] | `.csv` | sidecar `<file>.json` | `rule` column (codes; names in the sidecar) | spreadsheets, pandas, numpy, ParaView |
//! | [`Format::Vtp`] | `.vtp` | FieldData `box` | point data `rule` (codes) | ParaView, VTK |
//! | [`Format::LammpsData`] | `.data`, `.lmp` | `xlo xhi` lines | `# name` comment on each atom line | LAMMPS, LIGGGHTS `read_data` |
//! | [`Format::Xyz`] | `.xyz` | `Lattice=` | `rule` property (codes) | OVITO, ASE |
//!
//! [`write()`] and [`read`] pick the format from the file extension; the
//! `write_*` / `read_*` functions of each format work on any [`Write`] /
//! [`BufRead`], so packs can go through memory. Every writer writes numbers
//! in Rust's shortest round-trip decimal form (or, in binary VTK files, as
//! their fp64 bits), so write-then-read gives back identical centres, radii,
//! rules and box (bit for bit, `-0.0` included).
//! Rules are written as their names ([`Rule::name`](crate::Rule::name)) in
//! LAMMPS files and as their stable codes (`rule as u8`) in CSV, VTP and XYZ;
//! readers take either. Supports are not stored: a pack read back has rules
//! but no recorded supports.
//!
//! ## The box
//! Readers take an `Option<Fracture>`: `Some` always wins over a box stored
//! in the file (like `proppack check FILE --box W H L`). With `None`, the
//! file's box is used (proppack records it in every format: for CSV, in
//! the sidecar), and where the file has none (a CSV, VTP or XYZ file from
//! another tool) the box is
//! inferred, and [`Loaded::box_inferred`] says so, as `[0, max(x + r)] x [0, max(y +
//! r)] x [0, max(z + r)]`: the smallest box with a corner at the origin that
//! holds every sphere. Spheres at negative coordinates are *not* shifted; the
//! checker will then report them outside the box.
//!
//! ## Units and periodic axes
//! Every pack carries its [`LengthUnit`] ([`Packing::unit`]) and its
//! periodic axes ([`Packing::periodic`]), and every format records both:
//!
//! | format | unit | periodic axes |
//! | --- | --- | --- |
//! | CSV | sidecar `pack.csv.json`: `"unit": "mm"` ([`CsvSidecar`]) | same sidecar: `"periodic": [false, true, false]` |
//! | VTP | FieldData `unit_in_metres` (`0.001`) | FieldData `periodic` (three 0/1) |
//! | LAMMPS data | title line `lengths in m (the pack's mm ...)` | title line `boundary p f f` |
//! | XYZ | comment key `unit=mm` | `pbc="T F F"` |
//!
//! CSV, VTP and XYZ files hold the lengths in the pack's unit. LAMMPS and
//! LIGGGHTS run in SI, so the data file converts to [`LammpsOptions::file_unit`]
//! (metres by default) by shifting the decimal exponent of the shortest
//! round-trip text of each number instead of multiplying floats, so it is
//! exact: reading the file back gives the original bits. LAMMPS reads the
//! boundary from its input script (`boundary p f f`), never from the data
//! file, so the title states it for the script's author.
//!
//! ## CSV files and their sidecar
//! A CSV file starts with its header line `x,y,z,r,rule`, so that pandas'
//! `read_csv`, numpy's `loadtxt(path, delimiter=",", skiprows=1)`, ParaView
//! and VTK's `vtkDelimitedTextReader` read it without options: every field
//! is a number, the rule its code. What the table cannot hold (the unit, the
//! box, the periodic axes, the rules' names by code) goes into a JSON
//! file next to it, `pack.csv.json` for `pack.csv` ([`CsvSidecar`], a
//! versioned schema): [`write()`] writes both, and [`read`] reads the
//! sidecar where there is one. Older CSV files carry the same values in a
//! comment line `# proppack: unit=mm periodic=none box=5,20,20` before the
//! header; readers still take it, and where a file has both, they must
//! agree ([`Error::Sidecar`] names the field otherwise). The writers to
//! memory ([`write_to`], [`write_csv`]) write the table alone; its sidecar
//! is [`CsvSidecar::of`]`(pack)`, read back with [`read_csv_with_sidecar`].
//!
//! Reading: [`ReadOptions::unit`] names the unit the pack gets. A file that
//! records another unit is converted into it ([`Packing::in_unit`]); a file
//! that records none is taken to be in it. Without it the pack gets the
//! file's unit, and a file that records none is read as millimetres with a
//! [`ReadWarning::NoUnit`] in [`Loaded::warnings`].
//!
//! ## Binary VTK files
//! `.vtp` files are binary by default ([`VtkEncoding::Zlib`]: the arrays
//! appended as raw little-endian bytes in zlib blocks, about a third of the
//! ASCII size); [`WriteOptions::vtk_encoding`] picks ASCII, inline
//! base64 or uncompressed binary instead. [`read_vtp`] reads every encoding that VTK and
//! ParaView write (see [`VtkEncoding`] and BENCHMARKS.md for sizes and times).
//!
//! ## Showing spheres in ParaView
//! Open the `.vtp`, apply *Filters > Glyph* with *Glyph Type* = Sphere,
//! *Scale Array* = `radius`, *Scale Factor* = 2 (the glyph sphere has radius
//! 0.5) and *Glyph Mode* = All Points; colour by `rule` or by *Points Z*.
//!
//! ## Hostile input
//! Every reader returns [`Error::Parse`] with the 1-based line number for
//! malformed input (truncated files, missing columns, text or NaN/inf in a
//! number field, non-positive radii, empty files) and never panics; the
//! readers are fuzzed (`fuzz/` at the repository root). Counts in headers
//! are never trusted for allocation: at most [`PREALLOCATE_LIMIT`] entries
//! are reserved up front, the rest grows with the data actually read.
//!
//! # Example
//! ```
//! use proppack_core::{io, point, Fracture, Packing};
//!
//! let pack = Packing::from_arrays(
//!     Fracture::new(1.0, 1.0, 2.0),
//!     vec![point(0.5, 0.5, 0.5), point(0.5, 0.5, 1.5)],
//!     vec![0.5, 0.5],
//! )?;
//! let mut bytes = Vec::new();
//! io::write_csv(&mut bytes, &pack)?;
//! assert!(bytes.starts_with(b"x,y,z,r,rule\n0.5,0.5,0.5,0.5,8\n"));
//! // The unit and the box are in the sidecar (a file `pack.csv.json` for `io::write`).
//! let sidecar = io::CsvSidecar::from_json(&io::CsvSidecar::of(&pack).to_json())?;
//! let back = io::read_csv_with_sidecar(&bytes[..], Some(&sidecar), &io::ReadOptions::default())?;
//! assert!(back.warnings.is_empty()); // the unit is recorded
//! assert_eq!(back.pack, pack);
//! # Ok::<(), proppack_core::Error>(())
//! ```

mod csv;
mod lammps;
mod sidecar;
mod text;
mod vti;
mod vtk;
mod vtk_read;
mod vtk_xml;
mod xyz;

use std::fmt;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::Path;

pub use csv::{read_csv, read_csv_with_sidecar, write_csv};
pub use lammps::{DEFAULT_DENSITY, LammpsOptions, read_lammps, write_lammps};
pub use sidecar::{CsvSidecar, SIDECAR};
pub use vti::{ImageGrid, write_vti};
pub use vtk::write_vtp;
pub use vtk_read::read_vtp;
pub use vtk_xml::VtkEncoding;
pub use xyz::{read_xyz, write_xyz};

// The shared helpers, where the formats' `use super::{...}` finds them.
pub(crate) use text::{
    Lines, Spheres, Stored, check_radius, check_side, io_error, parse_error, parse_real, parse_rule, unit_symbols,
    write_error,
};

use crate::error::Error;
use crate::geometry::Fracture;
use crate::math::{Num, Real};
use crate::pack::Packing;
use crate::units::LengthUnit;

/// The path named in errors of the in-memory readers.
pub const INPUT: &str = "<input>";
/// The path named in errors of the in-memory writers.
pub const OUTPUT: &str = "<output>";

/// At most this many spheres are reserved up front from a count read in a
/// file header; beyond it, arrays grow with the data actually present, so a
/// hostile count cannot make a reader allocate memory the file does not back.
pub const PREALLOCATE_LIMIT: usize = 1 << 16;

/// A pack file format.
///
/// # Example
/// ```
/// use proppack_core::io::Format;
/// use std::path::Path;
/// assert_eq!(Format::from_path(Path::new("out/pack.VTP"))?, Format::Vtp);
/// assert_eq!(Format::from_path(Path::new("pack.lmp"))?, Format::LammpsData);
/// assert!(Format::from_path(Path::new("pack.txt")).is_err());
/// # Ok::<(), proppack_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Comma-separated values with a header `x,y,z,r,rule` (see [`write_csv`]),
    /// and a JSON sidecar `<file>.json` ([`CsvSidecar`]).
    Csv,
    /// VTK XML PolyData, binary by default (see [`write_vtp`]).
    Vtp,
    /// LAMMPS/LIGGGHTS data file, atom_style sphere (see [`write_lammps`]).
    LammpsData,
    /// Extended XYZ (see [`write_xyz`]).
    Xyz,
}

impl Format {
    /// Every format.
    pub const ALL: [Format; 4] = [Format::Csv, Format::Vtp, Format::LammpsData, Format::Xyz];

    /// The format of a file, from its extension (case-insensitive): `.csv`,
    /// `.vtp`, `.data` or `.lmp`, `.xyz`.
    ///
    /// # Errors
    /// [`Error::File`] for a missing or unknown extension, listing the known ones.
    pub fn from_path(path: &Path) -> Result<Format, Error> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("csv") => Ok(Format::Csv),
            Some("vtp") => Ok(Format::Vtp),
            Some("data" | "lmp") => Ok(Format::LammpsData),
            Some("xyz") => Ok(Format::Xyz),
            other => Err(Error::File {
                path: path.display().to_string(),
                message: format!(
                    "{} is not a known pack format; use .csv, .vtp, .data (or .lmp) or .xyz",
                    other.map_or_else(|| "no extension".to_owned(), |e| format!("extension '.{e}'"))
                ),
            }),
        }
    }

    /// The usual file extension, without the dot.
    pub const fn extension(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Vtp => "vtp",
            Format::LammpsData => "data",
            Format::Xyz => "xyz",
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Csv => "CSV",
            Format::Vtp => "VTK PolyData",
            Format::LammpsData => "LAMMPS data",
            Format::Xyz => "extended XYZ",
        })
    }
}

/// Settings of the writers: the LAMMPS data file's units and density, the
/// VTK file's encoding.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WriteOptions {
    /// Units and density of the LAMMPS data file.
    pub lammps: LammpsOptions,
    /// How a `.vtp` file stores its arrays (zlib-compressed binary by default).
    pub vtk_encoding: VtkEncoding,
}

impl WriteOptions {
    /// Checks that a writer option a user gave, which only files of
    /// `applies_to` have (the VTK encoding, the LAMMPS file unit), is not
    /// given for a file of another `format`: front ends refuse such an option
    /// rather than ignore it.
    ///
    /// # Errors
    /// A message naming the option and both formats.
    ///
    /// # Example
    /// ```
    /// use proppack_core::io::{Format, WriteOptions};
    /// assert!(WriteOptions::check_applies("encoding", Format::Vtp, Format::Vtp).is_ok());
    /// let err = WriteOptions::check_applies("encoding", Format::Vtp, Format::Csv).unwrap_err();
    /// assert_eq!(err, "encoding applies to VTK PolyData files (.vtp) only, not to CSV files");
    /// ```
    pub fn check_applies(option: &str, applies_to: Format, format: Format) -> Result<(), String> {
        if format == applies_to {
            Ok(())
        } else {
            Err(format!(
                "{option} applies to {applies_to} files (.{}) only, not to {format} files",
                applies_to.extension()
            ))
        }
    }
}

/// Settings of the readers.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReadOptions {
    /// The box, in the pack's unit; `None`: the file's, else inferred (see
    /// the [module docs](self)).
    pub fracture: Option<Fracture>,
    /// The unit the pack gets; `None`: the unit the file records, else
    /// millimetres with a [`ReadWarning::NoUnit`] (see the [module docs](self)).
    pub unit: Option<LengthUnit>,
    /// The unit of a LAMMPS data file that names none in its title line.
    pub lammps: LammpsOptions,
}

impl ReadOptions {
    /// Default options with the box given.
    pub fn with_box(fracture: Fracture) -> Self {
        Self { fracture: Some(fracture), ..Self::default() }
    }
}

/// What a reader had to assume.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ReadWarning {
    /// The file records no length unit and none was given: its lengths were
    /// taken to be in `assumed`.
    NoUnit {
        /// The unit assumed.
        assumed: LengthUnit,
    },
}

impl fmt::Display for ReadWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadWarning::NoUnit { assumed } => write!(
                f,
                "the file records no length unit; its lengths are taken to be in {assumed} (give the unit to say otherwise)"
            ),
        }
    }
}

/// A pack read from a file, with what the reader had to assume.
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded {
    /// The pack.
    pub pack: Packing,
    /// Assumptions the caller should hear about (empty for files written by proppack).
    pub warnings: Vec<ReadWarning>,
    /// The box was inferred from the spheres: neither given nor stored in
    /// the file (see [the module docs](self#the-box)).
    pub box_inferred: bool,
}

/// Writes a pack to `path` in the format of its extension, with default
/// options; a CSV file gets its sidecar `<path>.json` ([`CsvSidecar`]) too,
/// replacing any there.
///
/// # Errors
/// [`Error::File`] for an unknown extension or an OS error,
/// [`Error::InvalidSphere`] / [`Error::LengthMismatch`] for a pack whose
/// arrays are not finite or not parallel.
///
/// # Example
/// ```
/// use proppack_core::{io, point, Fracture, Packing};
/// let pack = Packing::from_arrays(Fracture::new(1.0, 1.0, 1.0), vec![point(0.5, 0.5, 0.5)], vec![0.5])?;
/// let dir = std::env::temp_dir().join(format!("proppack-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("one.vtp");
/// io::write(&path, &pack)?;
/// let back = io::read(&path, &io::ReadOptions::default())?.pack;
/// assert_eq!(back, pack);
/// # std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), proppack_core::Error>(())
/// ```
pub fn write(path: &Path, pack: &Packing) -> Result<(), Error> {
    write_with(path, pack, Format::from_path(path)?, &WriteOptions::default())
}

/// Writes a pack to `path` in the given format (a CSV file with its
/// sidecar, as [`write()`]).
///
/// # Errors
/// As [`write()`]; a failed write of the sidecar names the sidecar.
pub fn write_with(path: &Path, pack: &Packing, format: Format, options: &WriteOptions) -> Result<(), Error> {
    let named = |e: Error| with_path(e, path);
    // Validate before creating the file, so that a bad pack leaves no half-written file.
    pack.validate()?;
    let file =
        File::create(path).map_err(|e| Error::File { path: path.display().to_string(), message: e.to_string() })?;
    let mut out = BufWriter::new(file);
    write_to(&mut out, pack, format, options).map_err(named)?;
    out.flush().map_err(|e| named(io_error(OUTPUT, &e)))?;
    if format == Format::Csv {
        CsvSidecar::of(pack).write_for(path)?;
    }
    Ok(())
}

/// Writes a pack to any writer in the given format. A CSV is the table
/// alone: its sidecar, which a writer cannot hold, is [`CsvSidecar::of`]
/// (see the [module docs](self#csv-files-and-their-sidecar)).
///
/// # Errors
/// [`Error::File`] (path `<output>`) for a failed write; as [`write()`] for a bad pack.
pub fn write_to(out: &mut impl Write, pack: &Packing, format: Format, options: &WriteOptions) -> Result<(), Error> {
    match format {
        Format::Csv => write_csv(out, pack),
        Format::Vtp => write_vtp(out, pack, options.vtk_encoding),
        Format::LammpsData => write_lammps(out, pack, &options.lammps),
        Format::Xyz => write_xyz(out, pack),
    }
}

/// Reads a pack from `path` in the format of its extension (see the
/// [module docs](self) for the box and the unit). A CSV file's unit, box
/// and periodic axes come from its sidecar `<path>.json` where there is one
/// ([`CsvSidecar`]), else from its comment line `# proppack: ...` (older
/// files), else the file records none.
///
/// Spheres keep the rules stored in the file
/// ([`Rule::Imported`](crate::Rule::Imported) where it stores none) and get
/// no recorded supports.
///
/// # Errors
/// [`Error::File`] for an unknown extension or an OS error, [`Error::Parse`]
/// (with the path and line) for a malformed file, [`Error::Sidecar`] (with
/// the sidecar's path and the field) for a malformed CSV sidecar or one
/// that disagrees with its CSV, and the errors of [`Packing::from_arrays`]
/// for an unusable box.
///
/// # Example
/// ```
/// use proppack_core::io;
/// let dir = std::env::temp_dir().join(format!("proppack-doc-read-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("two.csv");
/// std::fs::write(&path, "x,y,z,radius\n1,1,1,1\n3,1,1,1\n").unwrap();
/// let loaded = io::read(&path, &io::ReadOptions::default())?;
/// assert_eq!(loaded.pack.len(), 2);
/// assert_eq!(loaded.pack.fracture, proppack_core::Fracture::new(4.0, 2.0, 2.0)); // inferred
/// assert_eq!(loaded.warnings, [io::ReadWarning::NoUnit { assumed: proppack_core::LengthUnit::Millimetre }]);
/// std::fs::write(&path, "x,y,z,r\n1,1,abc,1\n").unwrap();
/// let err = io::read(&path, &io::ReadOptions::default()).unwrap_err().to_string();
/// assert!(err.ends_with("two.csv:2: column z: 'abc' is not a number"), "{err}");
/// # std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), proppack_core::Error>(())
/// ```
pub fn read(path: &Path, options: &ReadOptions) -> Result<Loaded, Error> {
    read_with(path, Format::from_path(path)?, options)
}

/// Reads a pack from `path` in the given format.
///
/// # Errors
/// As [`read`].
pub fn read_with(path: &Path, format: Format, options: &ReadOptions) -> Result<Loaded, Error> {
    let file =
        File::open(path).map_err(|e| Error::File { path: path.display().to_string(), message: e.to_string() })?;
    let input = BufReader::new(file);
    if format == Format::Csv {
        let sidecar = CsvSidecar::read_for(path)?;
        return read_csv_with_sidecar(input, sidecar.as_ref(), options)
            .map_err(|e| sidecar::sidecar_at(with_path(e, path), &CsvSidecar::path_for(path)));
    }
    read_from(input, format, options).map_err(|e| with_path(e, path))
}

/// Reads a pack from any reader in the given format (errors name
/// `<input>`); a CSV without a sidecar (see [`read_csv_with_sidecar`]).
///
/// # Errors
/// As [`read`].
pub fn read_from(input: impl BufRead, format: Format, options: &ReadOptions) -> Result<Loaded, Error> {
    match format {
        Format::Csv => read_csv(input, options),
        Format::Vtp => read_vtp(input, options),
        Format::LammpsData => read_lammps(input, options),
        Format::Xyz => read_xyz(input, options),
    }
}

/// Reads the floor centres `x,y` of a user-supplied bottom layer
/// ([`BottomLayer::Custom`](crate::BottomLayer::Custom)) from a CSV file:
/// an optional header (the columns named `x` and `y` are used, so a pack
/// CSV works too; without a header the first two columns), blank and `#`
/// lines skipped.
///
/// # Errors
/// [`Error::File`] for an OS error; [`Error::Parse`] (with the path and
/// line) for a header without `x` and `y`, a short line, a field that is not
/// a finite number, or no centre at all.
///
/// # Example
/// ```
/// use proppack_core::io;
/// let path = std::env::temp_dir().join(format!("proppack-doc-floor-{}.csv", std::process::id()));
/// std::fs::write(&path, "x,y\n0.3,0.3\n0.9,0.3\n").unwrap();
/// assert_eq!(io::read_floor(&path)?, vec![[0.3, 0.3], [0.9, 0.3]]);
/// # std::fs::remove_file(&path).unwrap();
/// # Ok::<(), proppack_core::Error>(())
/// ```
pub fn read_floor(path: &Path) -> Result<Vec<[Real; 2]>, Error> {
    let file =
        File::open(path).map_err(|e| Error::File { path: path.display().to_string(), message: e.to_string() })?;
    csv::read_floor(BufReader::new(file)).map_err(|e| with_path(e, path))
}

/// Puts the real path into errors made by the in-memory readers and writers.
fn with_path(error: Error, path: &Path) -> Error {
    match error {
        Error::Parse { path: p, line, message } if p == INPUT => {
            Error::Parse { path: path.display().to_string(), line, message }
        }
        Error::File { path: p, message } if p == INPUT || p == OUTPUT => {
            Error::File { path: path.display().to_string(), message }
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_round_trip() {
        for (x, s) in [
            (0.0, "0"),
            (-0.0, "-0"),
            (0.3, "0.3"),
            (12.0, "12"),
            (1e-300, "1e-300"),
            (1e300, "1e300"),
            (5e-324, "5e-324"),
            (1e-5, "0.00001"),
            (1e16, "1e16"),
            (-2.5e-7, "-2.5e-7"),
        ] {
            assert_eq!(Num(x).to_string(), s);
            let back: Real = s.parse().unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{s}");
        }
    }
}
