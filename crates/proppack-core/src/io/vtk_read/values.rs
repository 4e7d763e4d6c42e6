//! The arrays the `.vtp` reader knows (points, radius or diameter, rule, box,
//! unit, periodic): how many values each must hold, and each value, ASCII or
//! decoded, checked and stored with its line, so that every encoding gives
//! the same pack and the same errors.

use super::State;
use crate::error::Error;
use crate::io::vtk_xml::{Blob, Scalar};
use crate::io::{check_radius, check_side, parse_error, parse_real, parse_rule};
use crate::math::{Num, Real};
use crate::pack::Rule;
use crate::units::LengthUnit;

/// What a `DataArray` holds, from where it sits and its name.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Role {
    Points,
    Radius,
    Diameter,
    Rule,
    Box,
    Unit,
    Periodic,
    /// Anything else: skipped.
    Other,
}

impl Role {
    /// The role of a `DataArray` named `name` (in any case) inside element
    /// `parent`; [`Role::Other`] for an array the reader skips.
    pub(super) fn of(parent: Option<&str>, name: &str) -> Role {
        match (parent, name.to_ascii_lowercase().as_str()) {
            (Some("Points"), _) => Role::Points,
            (Some("PointData"), "radius" | "radii") => Role::Radius,
            (Some("PointData"), "diameter") => Role::Diameter,
            (Some("PointData"), "rule") => Role::Rule,
            (Some("FieldData"), "box") => Role::Box,
            (Some("FieldData"), "unit_in_metres") => Role::Unit,
            (Some("FieldData"), "periodic") => Role::Periodic,
            _ => Role::Other,
        }
    }

    /// The number of values of a field-data array.
    fn field_values(self) -> Option<usize> {
        match self {
            Role::Box | Role::Periodic => Some(3),
            Role::Unit => Some(1),
            _ => None,
        }
    }

    /// The array's name in error messages.
    pub(super) fn label(self) -> &'static str {
        match self {
            Role::Points => "Points",
            Role::Radius => "radius",
            Role::Diameter => "diameter",
            Role::Rule => "rule",
            Role::Box => "box",
            Role::Unit => "unit_in_metres",
            Role::Periodic => "periodic",
            Role::Other => "other",
        }
    }
}

/// One value of an array: a token of ASCII text or a decoded binary number.
#[derive(Clone, Copy)]
pub(super) enum Item<'a> {
    Text(&'a str),
    Number(Real),
}

impl State {
    /// The values a complete array must hold.
    pub(super) fn expected(&self, role: Role) -> usize {
        match role {
            Role::Points => 3usize.saturating_mul(self.count),
            role => role.field_values().unwrap_or(self.count),
        }
    }

    /// Takes value `index` of an array of `role`; `line` gives its line for errors.
    pub(super) fn accept(
        &mut self,
        role: Role,
        index: usize,
        item: Item<'_>,
        line: &dyn Fn() -> usize,
    ) -> Result<(), Error> {
        let shown = |x: Real| Num(x).to_string();
        let real = |column: &str| match item {
            Item::Text(token) => parse_real(token, line(), column),
            Item::Number(x) if x.is_finite() => Ok(x),
            Item::Number(x) => {
                Err(parse_error(line(), format!("column {column}: '{}' is not a finite number", shown(x))))
            }
        };
        let text = |x: Real| match item {
            Item::Text(token) => token.to_owned(),
            Item::Number(_) => shown(x),
        };
        match role {
            Role::Points => {
                let x = real(["x", "y", "z"][index % 3])?;
                self.coordinates.push(x);
            }
            Role::Radius | Role::Diameter => {
                let name = role.label();
                let x = real(name)?;
                if !(x > 0.0 && x.is_finite()) {
                    check_radius(x, &text(x), line(), name)?;
                }
                self.sizes.push(x);
            }
            Role::Rule => {
                let rule = match item {
                    Item::Number(x) if x.fract() == 0.0 && (0.0..256.0).contains(&x) => Rule::from_code(x as u8),
                    _ => None,
                };
                let rule = match (rule, item) {
                    (Some(rule), _) => rule,
                    (None, Item::Text(token)) => parse_rule(token, line(), "rule")?,
                    (None, Item::Number(x)) => parse_rule(&shown(x), line(), "rule")?,
                };
                self.rules.push(rule);
            }
            Role::Box => {
                let name = ["width", "height", "length"][index];
                let x = real(name)?;
                self.box_values.push(check_side(x, &text(x), line(), name)?);
            }
            Role::Unit => {
                let metres = real("unit_in_metres")?;
                self.unit = Some(LengthUnit::from_metres(metres).ok_or_else(|| {
                    parse_error(
                        line(),
                        format!(
                            "unit_in_metres '{}' is not the length of a known unit ({})",
                            text(metres),
                            LengthUnit::ALL.map(|u| format!("{u} = {}", Num(u.metres()))).join(", ")
                        ),
                    )
                })?);
            }
            Role::Periodic => {
                let flag = match item {
                    Item::Text(token) => token.to_owned(),
                    Item::Number(x) => shown(x),
                };
                match flag.as_str() {
                    "0" | "1" => self.periodic.push(flag == "1"),
                    _ => return Err(parse_error(line(), format!("periodic flag '{flag}' is not 0 or 1"))),
                }
            }
            Role::Other => {}
        }
        Ok(())
    }

    /// Takes the decoded values of a whole binary array.
    fn accept_all(&mut self, role: Role, line: usize, values: &[Real]) -> Result<(), Error> {
        let expected = self.expected(role);
        if values.len() != expected {
            return Err(parse_error(
                line,
                format!("DataArray '{}' (line {line}) has {} values, expected {expected}", role.label(), values.len()),
            ));
        }
        // The common case in one pass; otherwise value by value, for the message.
        match role {
            Role::Points if values.iter().all(|x| x.is_finite()) => {
                self.coordinates.extend_from_slice(values);
                return Ok(());
            }
            Role::Radius | Role::Diameter if values.iter().all(|&x| x > 0.0 && x.is_finite()) => {
                self.sizes.extend_from_slice(values);
                return Ok(());
            }
            // Backed by data actually read, unlike a count in a header.
            Role::Rule => self.rules.reserve(values.len()),
            _ => {}
        }
        for (index, &x) in values.iter().enumerate() {
            self.accept(role, index, Item::Number(x), &|| line)?;
        }
        Ok(())
    }

    /// Decodes the binary array of `role` at `offset` of `blob`.
    pub(super) fn decode(
        &mut self,
        role: Role,
        line: usize,
        scalar: Scalar,
        blob: Blob<'_>,
        offset: usize,
    ) -> Result<(), Error> {
        let label = role.label();
        let bytes = self.expected(role).checked_mul(scalar.size()).ok_or_else(|| {
            parse_error(line, format!("DataArray '{label}': NumberOfPoints {} is too large", self.count))
        })?;
        let data = blob
            .array(offset, self.layout, bytes)
            .map_err(|message| parse_error(line, format!("DataArray '{label}': {message}")))?;
        let values = scalar.to_reals(&data, self.layout.big_endian);
        self.accept_all(role, line, &values)
    }
}
