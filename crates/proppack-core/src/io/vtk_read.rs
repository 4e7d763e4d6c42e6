//! Reading VTK XML PolyData (`.vtp`) files: the points, `radius` (or
//! `diameter`) and `rule` point data, and the box, unit and periodic axes of
//! the field data, in any encoding [`write_vtp`](super::write_vtp) writes and
//! the layouts other VTK writers use; hostile documents are refused with the
//! line and the reason. This file walks the XML; [`values`] checks and stores
//! the values of the arrays the reader knows.

use std::io::BufRead;

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

mod values;

use values::{Item, Role};

use super::vtk_xml::{Blob, Layout, Scalar};
use super::{INPUT, Loaded, Num, ReadOptions, Spheres, Stored, check_radius, io_error, parse_error};
use crate::error::Error;
use crate::geometry::Fracture;
use crate::math::{Real, point};
use crate::pack::Rule;
use crate::scene::Periodic;
use crate::units::LengthUnit;

/// Where the values of a `DataArray` are.
#[derive(Clone, Debug)]
enum Storage {
    /// `format="ascii"`: tokens in the element.
    Ascii,
    /// `format="binary"`: base64 in the element, gathered here without whitespace.
    Binary { scalar: Scalar, text: Vec<u8> },
    /// `format="appended"`: at this offset of the appended data.
    Appended { scalar: Scalar, offset: usize },
}

/// The data array being read.
struct Array {
    role: Role,
    line: usize,
    /// Values read so far (ASCII).
    count: usize,
    storage: Storage,
}

/// Line numbers of byte offsets in the document, counted only as far as
/// asked (the reader moves forward; binary data past the XML is never scanned).
struct Source<'a> {
    bytes: &'a [u8],
    /// The last offset asked for and the newlines before it.
    seen: std::cell::Cell<(usize, usize)>,
}

impl<'a> Source<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, seen: std::cell::Cell::new((0, 0)) }
    }

    /// 1-based line of a byte offset.
    fn line(&self, offset: usize) -> usize {
        let offset = offset.min(self.bytes.len());
        let (at, before) = self.seen.get();
        let (from, base) = if offset >= at { (at, before) } else { (0, 0) };
        #[allow(clippy::naive_bytecount, reason = "once over the XML part, as the reader goes")]
        let newlines = base + self.bytes[from..offset].iter().filter(|&&b| b == b'\n').count();
        self.seen.set((offset, newlines));
        1 + newlines
    }
}

/// The value of attribute `name` of a tag, if present.
fn attribute(tag: &BytesStart<'_>, name: &str, src: &Source<'_>, offset: usize) -> Result<Option<String>, Error> {
    for attr in tag.attributes() {
        let attr = attr.map_err(|e| parse_error(src.line(offset), format!("malformed XML attribute: {e}")))?;
        if attr.key.local_name().as_ref() == name.as_bytes() {
            let value = attr
                .normalized_value(quick_xml::XmlVersion::default())
                .map_err(|e| parse_error(src.line(offset), format!("malformed XML attribute {name}: {e}")))?;
            return Ok(Some(value.into_owned()));
        }
    }
    Ok(None)
}

/// An appended array, decoded once the `<AppendedData>` section is found.
struct Pending {
    role: Role,
    line: usize,
    scalar: Scalar,
    offset: usize,
}

/// Everything read so far.
#[derive(Default)]
struct State {
    stack: Vec<String>,
    seen_root: bool,
    layout: Layout,
    pieces: usize,
    count: usize,
    count_line: usize,
    coordinates: Vec<Real>,
    sizes: Vec<Real>,
    size_is_diameter: bool,
    rules: Vec<Rule>,
    box_values: Vec<Real>,
    box_line: usize,
    unit: Option<LengthUnit>,
    periodic: Vec<bool>,
    found: Vec<Role>,
    array: Option<Array>,
    pending: Vec<Pending>,
}

impl State {
    fn open(&mut self, tag: &BytesStart<'_>, src: &Source<'_>, offset: usize) -> Result<(), Error> {
        let line = src.line(offset);
        let name = String::from_utf8_lossy(tag.local_name().as_ref()).into_owned();
        match name.as_str() {
            "VTKFile" => {
                if !self.stack.is_empty() || self.seen_root {
                    return Err(parse_error(line, "a nested or second <VTKFile>"));
                }
                self.seen_root = true;
                let kind = attribute(tag, "type", src, offset)?.unwrap_or_default();
                if kind != "PolyData" {
                    return Err(parse_error(line, format!("VTKFile type '{kind}' is not 'PolyData' (a .vtp file)")));
                }
                let value = |name| attribute(tag, name, src, offset);
                self.layout = Layout::new(
                    value("header_type")?.as_deref(),
                    value("byte_order")?.as_deref(),
                    value("compressor")?.as_deref(),
                )
                .map_err(|message| parse_error(line, message))?;
            }
            _ if !self.seen_root => {
                return Err(parse_error(line, format!("<{name}> before <VTKFile>: not a VTK XML file")));
            }
            "Piece" if self.parent() == Some("PolyData") => {
                self.pieces += 1;
                if self.pieces > 1 {
                    return Err(parse_error(line, "more than one <Piece> is not supported"));
                }
                let n = attribute(tag, "NumberOfPoints", src, offset)?
                    .ok_or_else(|| parse_error(line, "<Piece> has no NumberOfPoints"))?;
                self.count = n
                    .trim()
                    .parse::<usize>()
                    .map_err(|_| parse_error(line, format!("NumberOfPoints '{n}' is not a non-negative integer")))?;
                self.count_line = line;
                let reserve = self.count.min(super::PREALLOCATE_LIMIT);
                self.coordinates.reserve(3 * reserve);
                self.sizes.reserve(reserve);
                self.rules.reserve(reserve);
            }
            "DataArray" => self.open_array(tag, src, offset, line)?,
            _ => {}
        }
        self.stack.push(name);
        Ok(())
    }

    fn parent(&self) -> Option<&str> {
        self.stack.last().map(String::as_str)
    }

    fn open_array(&mut self, tag: &BytesStart<'_>, src: &Source<'_>, offset: usize, line: usize) -> Result<(), Error> {
        let array_name = attribute(tag, "Name", src, offset)?.unwrap_or_default();
        let role = Role::of(self.parent(), &array_name);
        let skipped = Array { role: Role::Other, line, count: 0, storage: Storage::Ascii };
        if role == Role::Other {
            self.array = Some(skipped);
            return Ok(());
        }
        if matches!(role, Role::Points | Role::Radius | Role::Diameter | Role::Rule) && self.pieces == 0 {
            return Err(parse_error(line, "point data outside a <Piece>"));
        }
        if self.found.contains(&role) || (role == Role::Diameter && self.found.contains(&Role::Radius)) {
            // A radius array wins over any diameter array; further diameters are skipped.
            if matches!(role, Role::Diameter) {
                self.array = Some(skipped);
                return Ok(());
            }
            return Err(parse_error(line, format!("a second DataArray '{}'", role.label())));
        }
        if role == Role::Radius && self.found.contains(&Role::Diameter) {
            self.sizes.clear();
            self.found.retain(|&r| r != Role::Diameter);
            self.pending.retain(|p| p.role != Role::Diameter);
        }
        let storage = Self::storage(tag, src, offset, line, &array_name)?;
        let components = attribute(tag, "NumberOfComponents", src, offset)?.unwrap_or_else(|| "1".to_owned());
        let expected = if role == Role::Points { "3" } else { "1" };
        if components.trim() != expected {
            return Err(parse_error(
                line,
                format!("DataArray '{array_name}' has NumberOfComponents '{components}', expected {expected}"),
            ));
        }
        self.found.push(role);
        self.size_is_diameter |= role == Role::Diameter;
        if role == Role::Radius {
            self.size_is_diameter = false;
        }
        if role == Role::Box {
            self.box_line = line;
            self.box_values.clear();
        }
        self.array = Some(Array { role, line, count: 0, storage });
        Ok(())
    }

    /// The storage of an array from its `format`, `type` and `offset`.
    fn storage(
        tag: &BytesStart<'_>,
        src: &Source<'_>,
        offset: usize,
        line: usize,
        array_name: &str,
    ) -> Result<Storage, Error> {
        let format = attribute(tag, "format", src, offset)?.unwrap_or_else(|| "ascii".to_owned());
        if format == "ascii" {
            return Ok(Storage::Ascii);
        }
        let kind = attribute(tag, "type", src, offset)?.unwrap_or_default();
        let scalar = Scalar::from_name(&kind).ok_or_else(|| {
            parse_error(line, format!("DataArray '{array_name}' has type '{kind}', not a VTK number type"))
        })?;
        match format.as_str() {
            "binary" => Ok(Storage::Binary { scalar, text: Vec::new() }),
            "appended" => {
                let at = attribute(tag, "offset", src, offset)?.unwrap_or_default();
                let at = at.trim().parse::<usize>().map_err(|_| {
                    parse_error(line, format!("DataArray '{array_name}' has offset '{at}', not a non-negative integer"))
                })?;
                Ok(Storage::Appended { scalar, offset: at })
            }
            _ => Err(parse_error(
                line,
                format!("DataArray '{array_name}' is in format '{format}', not ascii, binary or appended"),
            )),
        }
    }

    /// Text of the current array, from a text node starting at `offset`.
    fn values(&mut self, chunk: &str, src: &Source<'_>, offset: usize) -> Result<(), Error> {
        // Text of elements inside the array (VTK's <InformationKey>) is not data.
        if self.parent() != Some("DataArray") {
            return Ok(());
        }
        let Some(array) = self.array.as_mut() else {
            return Ok(());
        };
        let role = array.role;
        match &mut array.storage {
            _ if role == Role::Other => return Ok(()),
            Storage::Binary { text, .. } => {
                text.extend(chunk.bytes().filter(|b| !b.is_ascii_whitespace()));
                return Ok(());
            }
            Storage::Appended { .. } => return Ok(()),
            Storage::Ascii => {}
        }
        let limit = self.expected(role);
        let mut rest = chunk;
        while let Some(start) = rest.find(|c: char| !c.is_ascii_whitespace()) {
            let token_end = rest[start..].find(|c: char| c.is_ascii_whitespace()).map_or(rest.len(), |e| start + e);
            let token = &rest[start..token_end];
            let token_offset = offset + (chunk.len() - rest.len()) + start;
            let array = self.array.as_mut().expect("an array is open");
            let index = array.count;
            array.count += 1;
            if index >= limit {
                let what = match role {
                    Role::Box => "3 values (width height length)".to_owned(),
                    Role::Unit => "1 value".to_owned(),
                    Role::Periodic => "3 values (0 or 1 for x, y, z)".to_owned(),
                    _ => format!("{limit} values (NumberOfPoints {})", self.count),
                };
                let line = src.line(token_offset);
                return Err(parse_error(line, format!("DataArray '{}' has more than {what}", role.label())));
            }
            self.accept(role, index, Item::Text(token), &|| src.line(token_offset))?;
            rest = &rest[token_end..];
        }
        Ok(())
    }

    fn close(&mut self, name: &[u8], line: usize) -> Result<(), Error> {
        self.stack.pop();
        if name != b"DataArray" {
            return Ok(());
        }
        let Some(array) = self.array.take() else {
            return Ok(());
        };
        if array.role == Role::Other {
            return Ok(());
        }
        match array.storage {
            Storage::Binary { scalar, text } => self.decode(array.role, array.line, scalar, Blob::Base64(&text), 0),
            Storage::Appended { scalar, offset } => {
                self.pending.push(Pending { role: array.role, line: array.line, scalar, offset });
                Ok(())
            }
            Storage::Ascii => {
                let expected = self.expected(array.role);
                if array.count == expected {
                    Ok(())
                } else {
                    Err(parse_error(
                        line,
                        format!(
                            "DataArray '{}' (line {}) has {} values, expected {expected}",
                            array.role.label(),
                            array.line,
                            array.count
                        ),
                    ))
                }
            }
        }
    }

    /// Decodes the appended arrays from the `<AppendedData>` tag at
    /// `offset` whose content starts at `content` of `bytes`.
    fn appended(&mut self, tag: &BytesStart<'_>, src: &Source<'_>, offset: usize, content: usize) -> Result<(), Error> {
        let line = src.line(offset);
        let encoding = attribute(tag, "encoding", src, offset)?.unwrap_or_else(|| "raw".to_owned());
        let rest = &src.bytes[content.min(src.bytes.len())..];
        let start = rest.iter().position(|b| !b.is_ascii_whitespace());
        let Some(data) = start.filter(|&i| rest[i] == b'_').map(|i| &rest[i + 1..]) else {
            return Err(parse_error(line, "<AppendedData> does not start with '_'"));
        };
        let blob = match encoding.as_str() {
            "raw" => Blob::Raw(data),
            "base64" => Blob::Base64(&data[..data.iter().position(|&b| b == b'<').unwrap_or(data.len())]),
            _ => return Err(parse_error(line, format!("AppendedData encoding '{encoding}' is not raw or base64"))),
        };
        for p in std::mem::take(&mut self.pending) {
            self.decode(p.role, p.line, p.scalar, blob, p.offset)?;
        }
        Ok(())
    }
}

/// Reads a VTK XML PolyData file, ASCII or binary: the points, a point-data
/// array `radius` (or `diameter`, halved), an optional point-data `rule`
/// (codes; [`Rule::Imported`] without it), and the box, the unit and the
/// periodic axes from field data `box`, `unit_in_metres` and `periodic` (as
/// [`write_vtp`](super::write_vtp) writes them). Other arrays, cells and attributes are ignored.
///
/// Every array may be ASCII, inline base64 (`format="binary"`) or appended
/// (raw or base64), uncompressed or in `vtkZLibDataCompressor` blocks, with
/// UInt32 or UInt64 headers, little- or big-endian, of any VTK number type
/// (Float32 points of another tool are read exactly as Float32 values): what
/// VTK and ParaView write. Other compressors (LZ4, LZMA) are refused with a
/// clear error.
///
/// `options.fracture` overrides the file's box; with `None` and no `box`
/// array, the box is inferred (see the [module docs](super)).
///
/// # Errors
/// [`Error::Parse`] (path `<input>`, 1-based line) for malformed XML, a file
/// that is not PolyData, a missing `Piece`, `Points` or `radius`, arrays of
/// the wrong length, binary data that is truncated or inconsistent with its
/// header, values that are not finite numbers, radii that are not positive,
/// unknown rule codes or a truncated file; [`Error::File`] for a failed read.
///
/// # Example
/// ```
/// use proppack_core::{io, Fracture};
/// let text = r#"<VTKFile type="PolyData"><PolyData><Piece NumberOfPoints="1">
///   <PointData><DataArray type="Float32" Name="radius" format="ascii">0.5</DataArray></PointData>
///   <Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">0.5 0.5 0.5</DataArray></Points>
/// </Piece></PolyData></VTKFile>"#;
/// let pack = io::read_vtp(text.as_bytes(), &io::ReadOptions::default())?.pack;
/// assert_eq!(pack.fracture, Fracture::new(1.0, 1.0, 1.0)); // no box stored: inferred
/// assert_eq!(pack.radii, [0.5]);
/// # Ok::<(), proppack_core::Error>(())
/// ```
pub fn read_vtp(mut input: impl BufRead, options: &ReadOptions) -> Result<Loaded, Error> {
    let mut bytes = Vec::new();
    input.read_to_end(&mut bytes).map_err(|e| io_error(INPUT, &e))?;
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(parse_error(1, "empty file: expected a VTK XML PolyData file"));
    }
    let src = Source::new(&bytes);
    let mut reader = Reader::from_reader(&bytes[..]);
    let mut state = State::default();
    let mut appended = false;
    loop {
        let before = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = reader.read_event().map_err(|e| {
            let at = usize::try_from(reader.error_position()).unwrap_or(usize::MAX);
            parse_error(src.line(at), format!("malformed XML: {e}"))
        })?;
        let after = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        match event {
            // Binary data follows: the XML reader stops here.
            Event::Start(tag) | Event::Empty(tag)
                if tag.local_name().as_ref() == b"AppendedData" && state.seen_root && state.array.is_none() =>
            {
                state.appended(&tag, &src, before, after)?;
                appended = true;
                break;
            }
            Event::Start(tag) => state.open(&tag, &src, before)?,
            Event::Empty(tag) => {
                state.open(&tag, &src, before)?;
                state.close(tag.local_name().as_ref(), src.line(before))?;
            }
            Event::End(tag) => state.close(tag.local_name().as_ref(), src.line(before))?,
            Event::Text(chunk) => {
                let chunk =
                    std::str::from_utf8(&chunk).map_err(|_| parse_error(src.line(before), "not valid UTF-8 text"))?;
                // Text events are slices of `bytes` ending where the reader stands.
                state.values(chunk, &src, after.saturating_sub(chunk.len()))?;
            }
            Event::CData(_) | Event::GeneralRef(_) if state.array.as_ref().is_some_and(|a| a.role != Role::Other) => {
                return Err(parse_error(src.line(before), "CDATA or an entity inside a DataArray is not supported"));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    let xml_end = if appended { usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX) } else { bytes.len() };
    let last_line = src.line(if appended { xml_end } else { bytes.trim_ascii_end().len() });
    if let (false, Some(open)) = (appended, state.stack.last()) {
        return Err(parse_error(last_line, format!("the file ends inside <{open}> (truncated?)")));
    }
    if !state.seen_root {
        return Err(parse_error(last_line, "no <VTKFile> element: not a VTK XML file"));
    }
    if let Some(p) = state.pending.first() {
        return Err(parse_error(
            p.line,
            format!("DataArray '{}' is appended but the file has no <AppendedData>", p.role.label()),
        ));
    }
    if state.pieces == 0 {
        return Err(parse_error(last_line, "no <Piece> in the PolyData"));
    }
    let line = state.count_line;
    if state.count > 0 {
        if !state.found.contains(&Role::Points) {
            return Err(parse_error(line, "the Piece has no <Points> array"));
        }
        if !state.found.contains(&Role::Radius) && !state.found.contains(&Role::Diameter) {
            return Err(parse_error(line, "the Piece has no point-data array 'radius' (or 'diameter')"));
        }
    }
    let stored = Stored {
        fracture: state
            .found
            .contains(&Role::Box)
            .then(|| Fracture::new(state.box_values[0], state.box_values[1], state.box_values[2])),
        unit: state.unit,
        periodic: match state.periodic.as_slice() {
            &[x, y, z] => Periodic([x, y, z]),
            _ => Periodic::NONE,
        },
    };
    let mut spheres = Spheres::with_capacity(state.count);
    let has_rules = state.found.contains(&Role::Rule);
    for (i, c) in state.coordinates.chunks_exact(3).enumerate() {
        let size = state.sizes[i];
        let r = if state.size_is_diameter { size / 2.0 } else { size };
        if !(r > 0.0 && r.is_finite()) {
            // Half of a tiny diameter can round to zero.
            check_radius(r, &Num(size).to_string(), line, "diameter")?;
        }
        let rule = if has_rules { state.rules[i] } else { Rule::Imported };
        spheres.push(point(c[0], c[1], c[2]), r, rule);
    }
    spheres.into_packing(options, stored, last_line)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pack::Packing;

    fn doc(piece: &str) -> String {
        format!("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\">\n<PolyData>\n{piece}\n</PolyData>\n</VTKFile>\n")
    }

    fn read(text: &str) -> Result<Packing, Error> {
        read_vtp(text.as_bytes(), &ReadOptions::default()).map(|l| l.pack)
    }

    fn err(text: &str) -> String {
        read(text).unwrap_err().to_string()
    }

    const RADIUS: &str = "<PointData><DataArray Name=\"radius\" format=\"ascii\">1 1</DataArray></PointData>";

    #[test]
    fn hostile_documents() {
        assert_eq!(err(""), "<input>:1: empty file: expected a VTK XML PolyData file");
        assert!(err("hello").starts_with("<input>:1: no <VTKFile> element"));
        assert!(err("<VTKFile type=\"UnstructuredGrid\">").contains("is not 'PolyData'"));
        assert!(
            err("<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"2\">")
                .contains("the file ends inside <Piece>")
        );
        assert!(err("<VTKFile type=\"PolyData\"><PolyData></Piece>").starts_with("<input>:1: malformed XML"));
        assert!(err(&doc("<Piece NumberOfPoints=\"-1\"></Piece>")).starts_with("<input>:4: NumberOfPoints '-1'"));
        let points = |values: &str| {
            format!(
                "<Piece NumberOfPoints=\"2\">\n{RADIUS}\n<Points><DataArray NumberOfComponents=\"3\" format=\"ascii\">\n{values}\n</DataArray></Points></Piece>"
            )
        };
        assert_eq!(err(&doc(&points("1 1 1\n3 1 abc"))), "<input>:8: column z: 'abc' is not a number");
        assert_eq!(err(&doc(&points("1 1 1\n3 NaN 1"))), "<input>:8: column y: 'NaN' is not a finite number");
        assert_eq!(err(&doc(&points("1 1 1\n3 1"))), "<input>:9: DataArray 'Points' (line 6) has 5 values, expected 6");
        assert!(
            err(&doc(&points("1 1 1 3 1 1 9"))).starts_with("<input>:7: DataArray 'Points' has more than 6 values")
        );
        let no_radius = "<Piece NumberOfPoints=\"1\"><Points><DataArray NumberOfComponents=\"3\">0 0 0</DataArray></Points></Piece>";
        assert!(err(&doc(no_radius)).contains("no point-data array 'radius'"));
        let binary = "<Piece NumberOfPoints=\"1\"><PointData><DataArray type=\"Float64\" Name=\"radius\" format=\"binary\">AAAA</DataArray></PointData></Piece>";
        assert_eq!(err(&doc(binary)), "<input>:4: DataArray 'radius': the base64 data ends early (truncated?)");
        let negative =
            "<Piece NumberOfPoints=\"1\"><PointData><DataArray Name=\"radius\">-2</DataArray></PointData></Piece>";
        assert_eq!(err(&doc(negative)), "<input>:4: column radius: '-2' is not a positive size");
        let huge = "<Piece NumberOfPoints=\"18446744073709551615\"><PointData><DataArray Name=\"radius\">1</DataArray></PointData></Piece>";
        assert!(err(&doc(huge)).contains("has 1 values, expected 18446744073709551615"));
    }

    #[test]
    fn box_and_diameter_arrays() {
        let text = doc("<FieldData><DataArray Name=\"box\" NumberOfTuples=\"3\">4 5 6</DataArray></FieldData>\
             <Piece NumberOfPoints=\"1\"><PointData><DataArray Name=\"diameter\">2</DataArray></PointData>\
             <Points><DataArray NumberOfComponents=\"3\">1 1 1</DataArray></Points></Piece>");
        let pack = read(&text).unwrap();
        assert_eq!(pack.fracture, Fracture::new(4.0, 5.0, 6.0));
        assert_eq!(pack.radii, [1.0]);
        let bad_box = doc("<FieldData><DataArray Name=\"box\">4 0 6</DataArray></FieldData>");
        assert_eq!(err(&bad_box), "<input>:4: box height '0' is not a positive finite number");
        let field = |array: &str| {
            doc(&format!(
                "<FieldData><DataArray Name=\"box\">1 1 1</DataArray>{array}</FieldData><Piece NumberOfPoints=\"0\"></Piece>"
            ))
        };
        let pack = read(&field(
            "<DataArray Name=\"unit_in_metres\">1e-6</DataArray><DataArray Name=\"periodic\">1 0 1</DataArray>",
        ))
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((pack.unit, pack.periodic), (LengthUnit::Micrometre, Periodic([true, false, true])));
        assert!(
            err(&field("<DataArray Name=\"unit_in_metres\">0.5</DataArray>"))
                .starts_with("<input>:4: unit_in_metres '0.5' is not the length of a known unit (m = 1, cm = 0.01")
        );
        assert_eq!(
            err(&field("<DataArray Name=\"periodic\">1 2 0</DataArray>")),
            "<input>:4: periodic flag '2' is not 0 or 1"
        );
        assert_eq!(
            err(&field("<DataArray Name=\"periodic\">1 0</DataArray>")),
            "<input>:4: DataArray 'periodic' (line 4) has 2 values, expected 3"
        );
    }
}
