//! Helpers shared by the formats: errors on `<input>` / `<output>`, numbered
//! lines, checked fields, and the spheres read before the box is settled, so
//! that every reader words its errors and settles box and unit the same way.

use std::io::BufRead;

use super::{INPUT, Loaded, OUTPUT, PREALLOCATE_LIMIT, ReadOptions, ReadWarning};
use crate::error::Error;
use crate::geometry::Fracture;
use crate::math::{Point, Real};
use crate::pack::{Packing, Rule};
use crate::scene::Periodic;
use crate::units::LengthUnit;

/// A parse error of an in-memory reader.
pub(crate) fn parse_error(line: usize, message: impl Into<String>) -> Error {
    Error::Parse { path: INPUT.to_owned(), line, message: message.into() }
}

/// An OS error while reading or writing.
pub(crate) fn io_error(path: &str, error: &std::io::Error) -> Error {
    Error::File { path: path.to_owned(), message: error.to_string() }
}

/// Maps a failed write to [`Error::File`] on `<output>`.
pub(crate) fn write_error(error: &std::io::Error) -> Error {
    io_error(OUTPUT, error)
}

/// Lines of a text input, numbered from 1, with `\r\n` / `\n` stripped and
/// UTF-8 checked.
pub(crate) struct Lines<R> {
    input: R,
    buf: Vec<u8>,
    /// Number of the line last returned (0 before the first).
    pub number: usize,
}

impl<R: BufRead> Lines<R> {
    pub(crate) fn new(input: R) -> Self {
        Self { input, buf: Vec::new(), number: 0 }
    }

    /// The next line and its number, or `None` at the end of the input.
    pub(crate) fn next_line(&mut self) -> Result<Option<(usize, &str)>, Error> {
        self.buf.clear();
        let n = self.input.read_until(b'\n', &mut self.buf).map_err(|e| io_error(INPUT, &e))?;
        if n == 0 {
            return Ok(None);
        }
        self.number += 1;
        if self.buf.last() == Some(&b'\n') {
            self.buf.pop();
            if self.buf.last() == Some(&b'\r') {
                self.buf.pop();
            }
        }
        let mut text = std::str::from_utf8(&self.buf)
            .map_err(|e| parse_error(self.number, format!("not valid UTF-8 text (byte {})", e.valid_up_to() + 1)))?;
        if self.number == 1 {
            text = text.strip_prefix('\u{feff}').unwrap_or(text);
        }
        Ok(Some((self.number, text)))
    }
}

/// Parses a finite number from field `column` of line `line`.
pub(crate) fn parse_real(token: &str, line: usize, column: &str) -> Result<Real, Error> {
    let value: Real =
        token.parse().map_err(|_| parse_error(line, format!("column {column}: '{token}' is not a number")))?;
    if !value.is_finite() {
        return Err(parse_error(line, format!("column {column}: '{token}' is not a finite number")));
    }
    Ok(value)
}

/// Checks a radius read from a file.
pub(crate) fn check_radius(r: Real, token: &str, line: usize, column: &str) -> Result<Real, Error> {
    if r > 0.0 && r.is_finite() {
        Ok(r)
    } else {
        Err(parse_error(line, format!("column {column}: '{token}' is not a positive size")))
    }
}

/// A rule from its name (`three_spheres`) or its code (`4`).
pub(crate) fn parse_rule(token: &str, line: usize, column: &str) -> Result<Rule, Error> {
    let rule = match token.parse::<u8>() {
        Ok(code) => Rule::from_code(code),
        Err(_) => Rule::from_name(token),
    };
    rule.ok_or_else(|| {
        let names: Vec<&str> = Rule::ALL.iter().map(|r| r.name()).collect();
        parse_error(
            line,
            format!(
                "column {column}: '{token}' is not a rule (a code 0 to {} or one of {})",
                Rule::ALL.len() - 1,
                names.join(", ")
            ),
        )
    })
}

/// Checks a box side read from a file.
pub(crate) fn check_side(value: Real, token: &str, line: usize, name: &str) -> Result<Real, Error> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(parse_error(line, format!("box {name} '{token}' is not a positive finite number")))
    }
}

/// What a file records besides the spheres.
#[derive(Default, Clone, Copy)]
pub(crate) struct Stored {
    /// The box, in the file's unit.
    pub fracture: Option<Fracture>,
    /// The unit of the file's lengths.
    pub unit: Option<LengthUnit>,
    /// The periodic axes.
    pub periodic: Periodic,
}

/// The unit symbols, for error messages.
pub(crate) fn unit_symbols() -> String {
    LengthUnit::ALL.map(LengthUnit::symbol).join(", ")
}

/// Spheres read from a file, before the box is settled.
#[derive(Default)]
pub(crate) struct Spheres {
    pub centers: Vec<Point>,
    pub radii: Vec<Real>,
    pub rules: Vec<Rule>,
}

impl Spheres {
    /// Room for `count` spheres, but at most [`PREALLOCATE_LIMIT`].
    pub(crate) fn with_capacity(count: usize) -> Self {
        let n = count.min(PREALLOCATE_LIMIT);
        Self { centers: Vec::with_capacity(n), radii: Vec::with_capacity(n), rules: Vec::with_capacity(n) }
    }

    pub(crate) fn push(&mut self, center: Point, radius: Real, rule: Rule) {
        self.centers.push(center);
        self.radii.push(radius);
        self.rules.push(rule);
    }

    pub(crate) fn len(&self) -> usize {
        self.centers.len()
    }

    /// The pack, with what the file records (`stored`) and what the caller
    /// gives (`options`): the box `options.fracture` (in the pack's unit),
    /// else the file's, else the inferred one; the unit as the [module
    /// docs](super) say. `last_line` is named when there is no box to be had.
    pub(crate) fn into_packing(self, options: &ReadOptions, stored: Stored, last_line: usize) -> Result<Loaded, Error> {
        let mut warnings = Vec::new();
        let file_unit = stored.unit.or(options.unit).unwrap_or_else(|| {
            warnings.push(ReadWarning::NoUnit { assumed: LengthUnit::default() });
            LengthUnit::default()
        });
        let unit = options.unit.unwrap_or(file_unit);
        let box_inferred = options.fracture.is_none() && stored.fracture.is_none();
        let fracture = match (options.fracture, stored.fracture) {
            // The given box is in the pack's unit; the spheres are converted below.
            (Some(f), _) => {
                let back = |x: Real| unit.convert(x, file_unit);
                Fracture::new(back(f.width), back(f.height), back(f.length))
            }
            (None, Some(f)) => f,
            (None, None) => self.inferred_box(last_line)?,
        };
        let mut pack = Packing::from_arrays(fracture, self.centers, self.radii)?;
        pack.rules = self.rules;
        pack.unit = file_unit;
        pack.periodic = stored.periodic;
        let mut pack = pack.in_unit(unit);
        if let Some(given) = options.fracture {
            if pack.fracture != given {
                pack.fracture = given;
                pack.summary.solid_fraction = crate::pack::solid_fraction(&given, &pack.radii);
            }
        }
        Ok(Loaded { pack, warnings, box_inferred })
    }

    fn inferred_box(&self, last_line: usize) -> Result<Fracture, Error> {
        if self.centers.is_empty() {
            return Err(parse_error(
                last_line,
                "the file holds no sphere and no box, so the box cannot be inferred; give the box",
            ));
        }
        let mut hi = [Real::NEG_INFINITY; 3];
        for (c, &r) in self.centers.iter().zip(&self.radii) {
            for (h, x) in hi.iter_mut().zip(c.to_array()) {
                *h = h.max(x + r);
            }
        }
        let fracture = Fracture::new(hi[0], hi[1], hi[2]);
        fracture.validate().map_err(|e| {
            parse_error(
                last_line,
                format!("the box inferred from the spheres, [0, max(x + r)] etc., is not usable ({e}); give the box"),
            )
        })?;
        Ok(fracture)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_strip_endings_and_bom() {
        let mut lines = Lines::new(&b"\xef\xbb\xbfa\r\nb\n\nc"[..]);
        assert_eq!(lines.next_line().unwrap(), Some((1, "a")));
        assert_eq!(lines.next_line().unwrap(), Some((2, "b")));
        assert_eq!(lines.next_line().unwrap(), Some((3, "")));
        assert_eq!(lines.next_line().unwrap(), Some((4, "c")));
        assert_eq!(lines.number, 4);
        assert_eq!(lines.next_line().unwrap(), None);
        let mut bad = Lines::new(&b"ok\n\xff\n"[..]);
        bad.next_line().unwrap();
        assert!(matches!(bad.next_line(), Err(Error::Parse { line: 2, .. })));
    }

    #[test]
    fn rules_by_name_or_code() {
        assert_eq!(parse_rule("three_spheres", 1, "rule").unwrap(), Rule::ThreeSpheres);
        assert_eq!(parse_rule("4", 1, "rule").unwrap(), Rule::ThreeSpheres);
        assert!(parse_rule("9", 3, "rule").unwrap_err().to_string().contains("'9' is not a rule"));
    }
}
