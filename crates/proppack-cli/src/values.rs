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
use proppack_core::Error;
use proppack_core::Num;
use proppack_core::{CLASSES_RULE, DEFAULT_LOGNORMAL_CLASSES};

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

/// Formats a number the way a user would type it: the core's number format
/// (plain in the usual range, scientific outside it: `1e300`, `5e-324`).
pub fn show(x: f64) -> String {
    Num(x).to_string()
}

/// The rule a positive real breaks, if any: the core's positive-number rule
/// ([`proppack_core::positive`]), then `x <= max`.
pub fn positive_rule(x: f64, max: f64, max_rule: &str) -> Option<String> {
    match proppack_core::positive("", x) {
        Err(Error::InvalidParameter { rule, .. }) => Some(rule.to_owned()),
        Err(other) => Some(other.to_string()),
        Ok(_) if x > max => Some(max_rule.to_owned()),
        Ok(_) => None,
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

/// Parses a name by one of the core's name tables (`LengthUnit::parse`,
/// `TopRule::parse`, ...), so that the CLI accepts exactly the core's names
/// and aliases and words its errors the same way.
#[derive(Clone, Copy)]
pub struct Named<T>(pub fn(&str) -> Result<T, Error>);

impl<T: Clone + Send + Sync + 'static> TypedValueParser for Named<T> {
    type Value = T;

    fn parse_ref(&self, _: &clap::Command, _: Option<&clap::Arg>, value: &OsStr) -> Result<T, clap::Error> {
        (self.0)(&value.to_string_lossy()).map_err(|e| clap::Error::raw(ErrorKind::ValueValidation, format!("{e}\n")))
    }
}

/// `--unit`: the core's length-unit symbols.
pub const UNIT: Named<proppack_core::LengthUnit> = Named(|s| proppack_core::LengthUnit::parse("unit", s));

/// `--top`: the core's top-rule names.
pub const TOP: Named<proppack_core::TopRule> = Named(|s| proppack_core::TopRule::parse("top", s));

/// `--periodic`: the core's names of a simulated scene's periodic axes.
pub const PERIODIC: Named<proppack_core::Periodic> = Named(proppack_core::Scene::parse_periodic);
/// `--axis` of a flow run: the core's axis names.
pub const AXIS: Named<proppack_core::analysis::Axis> = Named(|s| proppack_core::analysis::Axis::parse("axis", s));

/// `--boundary`: the core's wall-treatment names.
pub const BOUNDARY: Named<proppack_flow::WallTreatment> = Named(|s| proppack_flow::WallTreatment::parse("boundary", s));

/// `--storage`: the flow solver's names of the populations' precision.
pub const STORAGE: Named<proppack_flow::Storage> = Named(|s| proppack_flow::Storage::parse("storage", s));

/// `--sample`: the core's names of the ways to make a flow window periodic.
pub const SAMPLE: Named<proppack_flow::Sample> = Named(|s| proppack_flow::Sample::parse("sample", s));

/// `--concentration-unit`: the core's areal-concentration units.
pub const CONCENTRATION_UNIT: Named<proppack_core::ConcentrationUnit> =
    Named(|s| proppack_core::ConcentrationUnit::parse("concentration-unit", s));

/// `--material`: the core's material presets.
pub const MATERIAL: Named<proppack_core::MaterialPreset> =
    Named(|s| proppack_core::MaterialPreset::parse("material", s));

/// `--size-basis`: the core's basis names.
pub const BASIS: Named<proppack_core::Basis> = Named(|s| proppack_core::Basis::parse("size-basis", s));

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

/// The `--sizes` value: `DIAMETER:FRACTION` pairs separated by commas.
#[derive(Debug, Clone, PartialEq)]
pub struct SizePairs(pub Vec<(f64, f64)>);

/// Parses `--sizes 0.8:0.3,0.4:0.7` (numbers only: their rules are the core's).
#[derive(Debug, Clone, Copy)]
pub struct Pairs;

impl Pairs {
    /// The pairs, or the rule the text breaks.
    fn check(s: &str) -> Result<SizePairs, &'static str> {
        const RULE: &str = "must be DIAMETER:FRACTION pairs separated by commas, e.g. 0.8:0.3,0.4:0.7";
        s.split(',')
            .map(|pair| {
                let (d, f) = pair.split_once(':').ok_or(RULE)?;
                Ok((d.trim().parse().map_err(|_| RULE)?, f.trim().parse().map_err(|_| RULE)?))
            })
            .collect::<Result<_, _>>()
            .map(SizePairs)
    }
}

impl TypedValueParser for Pairs {
    type Value = SizePairs;

    fn parse_ref(&self, _: &clap::Command, arg: Option<&clap::Arg>, value: &OsStr) -> Result<SizePairs, clap::Error> {
        let s = text(arg, value)?;
        Pairs::check(s).map_err(|rule| invalid(arg, &format!("'{s}'"), rule))
    }
}

/// The `--lognormal` value: the median, the geometric standard deviation
/// and the number of classes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogNormalSpec {
    /// Mass median diameter.
    pub d50: f64,
    /// Geometric standard deviation.
    pub sigma: f64,
    /// Number of classes.
    pub classes: usize,
}

/// Parses `--lognormal D50,SIGMA[,CLASSES]` (numbers only: their rules are the core's).
#[derive(Debug, Clone, Copy)]
pub struct LogNormal;

impl LogNormal {
    /// The distribution, or the rule the text breaks.
    fn check(s: &str) -> Result<LogNormalSpec, String> {
        const RULE: &str = "must be D50,SIGMA or D50,SIGMA,CLASSES, e.g. 0.6,1.2 or 0.6,1.2,6";
        let rule = |_| RULE.to_owned();
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        let (d50, sigma, classes) = match parts.as_slice() {
            [d50, sigma] => (d50, sigma, None),
            [d50, sigma, classes] => (d50, sigma, Some(classes)),
            _ => return Err(RULE.to_owned()),
        };
        let classes = match classes {
            Some(c) => c.parse().map_err(|_| format!("CLASSES must be a whole number ({CLASSES_RULE})"))?,
            None => DEFAULT_LOGNORMAL_CLASSES,
        };
        Ok(LogNormalSpec { d50: d50.parse().map_err(rule)?, sigma: sigma.parse().map_err(rule)?, classes })
    }
}

impl TypedValueParser for LogNormal {
    type Value = LogNormalSpec;

    fn parse_ref(
        &self,
        _: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<LogNormalSpec, clap::Error> {
        let s = text(arg, value)?;
        LogNormal::check(s).map_err(|rule| invalid(arg, &format!("'{s}'"), &rule))
    }
}

/// A count as a `usize` (counts are capped at `usize::MAX` by their parser).
pub fn to_usize(n: u64) -> usize {
    usize::try_from(n).unwrap_or(usize::MAX)
}

/// Parses a VTK encoding by the core's names (`ascii`, `base64`, `binary`, `zlib`).
pub fn vtk_encoding() -> impl TypedValueParser<Value = proppack_core::io::VtkEncoding> {
    use proppack_core::io::VtkEncoding;
    clap::builder::PossibleValuesParser::new(VtkEncoding::NAMES)
        .map(|name| VtkEncoding::from_name(&name).expect("one of the listed names"))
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
    fn positive_rules_are_the_cores_then_the_maximum() {
        assert_eq!(positive_rule(1.0, 2.0, "big"), None);
        assert_eq!(positive_rule(3.0, 2.0, "big").as_deref(), Some("big"));
        for x in [f64::NAN, f64::NEG_INFINITY, -1.0, 0.0, 1e-310] {
            let core = proppack_core::positive("x", x).unwrap_err().to_string();
            let rule = positive_rule(x, 2.0, "").unwrap();
            assert!(core.ends_with(&format!("is invalid: {rule}")), "{core} / {rule}");
        }
    }

    #[test]
    fn size_pairs_and_lognormal_parse() {
        assert_eq!(Pairs::check("0.8:0.3, 0.4:0.7"), Ok(SizePairs(vec![(0.8, 0.3), (0.4, 0.7)])));
        assert_eq!(Pairs::check("0.6:1"), Ok(SizePairs(vec![(0.6, 1.0)])));
        for bad in ["", "0.8", "0.8:0.3,", "0.8-0.3", "a:b", "0.8:0.3:1"] {
            assert!(Pairs::check(bad).unwrap_err().contains("DIAMETER:FRACTION"), "{bad}");
        }
        assert_eq!(LogNormal::check("0.6,1.2"), Ok(LogNormalSpec { d50: 0.6, sigma: 1.2, classes: 6 }));
        assert_eq!(LogNormal::check("0.6, 1.2, 4"), Ok(LogNormalSpec { d50: 0.6, sigma: 1.2, classes: 4 }));
        assert!(LogNormal::check("0.6").unwrap_err().contains("D50,SIGMA"));
        assert!(LogNormal::check("0.6,1.2,4,5").unwrap_err().contains("D50,SIGMA"));
        assert!(LogNormal::check("0.6,1.2,4.5").unwrap_err().contains("CLASSES"));
        assert!(LogNormal::check("0.6,x").unwrap_err().contains("D50,SIGMA"));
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
