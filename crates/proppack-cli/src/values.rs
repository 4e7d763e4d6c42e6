//! Parsing and validation of numeric flags.
//!
//! Every numeric flag goes through one of these parsers, so that a bad value
//! (NaN, an infinity, zero, a negative, a subnormal, 1e300, text) ends as one
//! line naming the flag, the value as typed, and the rule:
//! `error: width-px 0 is invalid: must be a whole number from 1 to 16384`.
//!
//! The scene sizes (`--width`, `--diameter`, ...) are only parsed here: their
//! rules live in the core (`Scene` validation), which phrases its errors the
//! same way, so a rule is never written twice.

use std::ffi::OsStr;

use clap::builder::TypedValueParser;
use clap::error::ErrorKind;

/// The name of the flag a value belongs to, as the user typed it (without dashes).
fn flag_name(arg: Option<&clap::Arg>) -> String {
    arg.map_or_else(|| "value".to_owned(), |a| a.get_long().map_or_else(|| a.get_id().to_string(), str::to_owned))
}

/// A one-line clap error: `NAME VALUE is invalid: RULE`.
fn invalid(arg: Option<&clap::Arg>, value: &str, rule: &str) -> clap::Error {
    clap::Error::raw(ErrorKind::ValueValidation, format!("{} {value} is invalid: {rule}\n", flag_name(arg)))
}

/// The value as text, or an error if it is not UTF-8.
fn text<'a>(arg: Option<&clap::Arg>, value: &'a OsStr) -> Result<&'a str, clap::Error> {
    value.to_str().map(str::trim).ok_or_else(|| invalid(arg, &value.to_string_lossy(), "must be a number"))
}

/// Formats a number the way a user would type it: plain in the usual range,
/// scientific outside it (`1e300`, `5e-324`), `NaN`, `inf`.
pub fn show(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) || !x.is_finite() { format!("{x}") } else { format!("{x:e}") }
}

/// The rule a positive real breaks, if any (the same rules, in the same
/// order and words, as the core's scene validation).
pub fn positive_rule(x: f64, max: f64, max_rule: &str) -> Option<String> {
    if x.is_nan() {
        Some("must be a number, not NaN".to_owned())
    } else if x.is_infinite() {
        Some("must be finite".to_owned())
    } else if x <= 0.0 {
        Some("must be greater than 0".to_owned())
    } else if !x.is_normal() {
        Some("must be a normal floating-point number (it is subnormal)".to_owned())
    } else if x > max {
        Some(max_rule.to_owned())
    } else {
        None
    }
}

/// Parses any real number, NaN and infinities included, for flags whose
/// rules the core checks (the scene sizes).
#[derive(Debug, Clone, Copy)]
pub struct Real;

impl TypedValueParser for Real {
    type Value = f64;

    fn parse_ref(&self, _: &clap::Command, arg: Option<&clap::Arg>, value: &OsStr) -> Result<f64, clap::Error> {
        let s = text(arg, value)?;
        s.parse().map_err(|_| invalid(arg, &format!("'{s}'"), "must be a number"))
    }
}

/// Parses a finite, normal, positive real of at most `max`.
#[derive(Debug, Clone, Copy)]
pub struct Positive {
    max: f64,
    max_rule: &'static str,
}

/// A parser for a finite, normal real in `(0, max]`; `max_rule` is the
/// message for a value above `max`.
pub const fn positive(max: f64, max_rule: &'static str) -> Positive {
    Positive { max, max_rule }
}

impl TypedValueParser for Positive {
    type Value = f64;

    fn parse_ref(&self, _: &clap::Command, arg: Option<&clap::Arg>, value: &OsStr) -> Result<f64, clap::Error> {
        let s = text(arg, value)?;
        let x: f64 = s.parse().map_err(|_| invalid(arg, &format!("'{s}'"), "must be a number"))?;
        match positive_rule(x, self.max, self.max_rule) {
            Some(rule) => Err(invalid(arg, s, &rule)),
            None => Ok(x),
        }
    }
}

/// Parses a whole number in `[min, max]`. Scientific notation is accepted
/// for exact whole numbers (`--max-particles 1e6`).
#[derive(Debug, Clone, Copy)]
pub struct Count {
    min: u64,
    max: u64,
}

/// A parser for a whole number from `min` to `max`.
pub const fn count(min: u64, max: u64) -> Count {
    Count { min, max }
}

/// 2^64: the first whole number a `u64` cannot hold.
const U64_LIMIT: f64 = 18_446_744_073_709_551_616.0;

impl Count {
    /// The value, or the rule it breaks.
    fn check(self, s: &str) -> Result<u64, String> {
        let range = || {
            if self.max == u64::MAX && self.min > 0 {
                format!("must be a whole number of at least {}", self.min)
            } else {
                format!("must be a whole number from {} to {}", self.min, self.max)
            }
        };
        if let Ok(n) = s.parse::<u64>() {
            return if n < self.min {
                Err(format!("must be at least {}", self.min))
            } else if n > self.max {
                Err(format!("must be at most {}", self.max))
            } else {
                Ok(n)
            };
        }
        // Larger than u64, negative, fractional, or in scientific notation.
        let Ok(x) = s.parse::<f64>() else { return Err(range()) };
        if x.is_nan() {
            Err(format!("{}, not NaN", range()))
        } else if x.is_infinite() {
            Err(format!("{}, not infinite", range()))
        } else if x < self.min as f64 {
            Err(format!("must be at least {}", self.min))
        } else if x.fract() != 0.0 {
            Err(range())
        } else if x >= U64_LIMIT || x as u64 > self.max {
            Err(format!("must be at most {}", self.max))
        } else {
            Ok(x as u64)
        }
    }
}

impl TypedValueParser for Count {
    type Value = u64;

    fn parse_ref(&self, _: &clap::Command, arg: Option<&clap::Arg>, value: &OsStr) -> Result<u64, clap::Error> {
        let s = text(arg, value)?;
        self.check(s).map_err(|rule| invalid(arg, s, &rule))
    }
}

/// A count as a `usize` (counts are capped at `usize::MAX` by their parser).
pub fn to_usize(n: u64) -> usize {
    usize::try_from(n).unwrap_or(usize::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_accept_whole_numbers_only() {
        let c = count(1, 100);
        assert_eq!(c.check("7"), Ok(7));
        assert_eq!(c.check("1e2"), Ok(100));
        assert!(c.check("0").unwrap_err().contains("at least 1"));
        assert!(c.check("-3").unwrap_err().contains("at least 1"));
        assert!(c.check("2.5").unwrap_err().contains("whole number"));
        assert!(c.check("1e-310").unwrap_err().contains("at least 1"));
        assert!(c.check("NaN").unwrap_err().contains("not NaN"));
        assert!(c.check("inf").unwrap_err().contains("not infinite"));
        assert!(c.check("1e300").unwrap_err().contains("at most 100"));
        assert!(c.check("abc").unwrap_err().contains("whole number"));
        let seed = count(0, u64::MAX);
        assert_eq!(seed.check("0"), Ok(0));
        assert_eq!(seed.check("18446744073709551615"), Ok(u64::MAX));
        assert!(seed.check("1e300").unwrap_err().contains("at most"));
    }

    #[test]
    fn positive_rules_match_the_core() {
        assert_eq!(positive_rule(1.0, 2.0, "big"), None);
        assert_eq!(positive_rule(3.0, 2.0, "big").as_deref(), Some("big"));
        assert!(positive_rule(f64::NAN, 2.0, "").unwrap().contains("NaN"));
        assert!(positive_rule(f64::NEG_INFINITY, 2.0, "").unwrap().contains("finite"));
        assert!(positive_rule(-1.0, 2.0, "").unwrap().contains("greater than 0"));
        assert!(positive_rule(1e-310, 2.0, "").unwrap().contains("subnormal"));
    }

    #[test]
    fn numbers_show_as_typed() {
        assert_eq!(show(0.6), "0.6");
        assert_eq!(show(1e300), "1e300");
        assert_eq!(show(-2.0), "-2");
        assert_eq!(show(f64::NAN), "NaN");
        assert_eq!(show(5e-324), "5e-324");
    }
}
