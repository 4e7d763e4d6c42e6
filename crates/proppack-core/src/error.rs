//! The one error type of the core crate.

use crate::math::Real;

/// Everything that can go wrong when building or reading a packing.
///
/// Messages are lowercase and name the offending value and the limit, so they
/// can be shown to a user as they are.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A numeric parameter is NaN, infinite, zero, negative, subnormal or
    /// otherwise outside the range its rule allows.
    #[error("{name} {value} is invalid: {rule}")]
    InvalidParameter {
        /// The parameter's name, as the user spells it (`width`, `diameter`, ...).
        name: &'static str,
        /// The value that was given, typed: `max_particles 0`, `width 0.5`.
        value: Value,
        /// The rule it breaks, in words.
        rule: &'static str,
    },
    /// A value above the largest its context allows (a profile bin wider
    /// than the box).
    #[error("{name} {value} is invalid: must be at most {what}, {limit}")]
    TooLarge {
        /// The parameter's name, as the user spells it.
        name: &'static str,
        /// The value that was given.
        value: Value,
        /// What bounds it, in words (`the box's largest side`).
        what: &'static str,
        /// The bound.
        limit: Value,
    },
    /// A name (a unit symbol, a layer, a rule, ...) that is not one of the known names.
    #[error("{name} {value:?} is invalid: must be one of {expected}")]
    InvalidName {
        /// The parameter's name, as the user spells it (`unit`, `bottom`, ...).
        name: &'static str,
        /// The name that was given.
        value: String,
        /// The known names, comma-separated.
        expected: String,
    },
    /// The box is narrower than one particle along one of its axes.
    #[error("{name} {value:?} is smaller than the particle diameter {diameter:?}")]
    BoxTooSmall {
        /// `width`, `height` or `length`.
        name: &'static str,
        /// The box size along that axis.
        value: Real,
        /// The (largest) particle diameter.
        diameter: Real,
    },
    /// A periodic box side too short for its largest spheres: below two
    /// diameters a sphere could touch two images of one neighbour, or its
    /// own image.
    #[error(
        "{name} {value:?} is too short to be periodic: the shortest periodic {name} is {minimum:?}, \
         two largest particle diameters"
    )]
    PeriodTooShort {
        /// The periodic side (`height`).
        name: &'static str,
        /// Its size.
        value: Real,
        /// The shortest allowed size: twice the largest diameter.
        minimum: Real,
    },
    /// The scene would hold more spheres than the configured limit.
    #[error(
        "the scene would hold about {estimate:.3e} spheres (about {bytes_estimate:.3e} bytes), \
         more than the limit of {limit} spheres; set `max_particles` or raise `particle_limit`"
    )]
    TooManyParticles {
        /// Estimated number of spheres.
        estimate: Real,
        /// Estimated peak memory in bytes.
        bytes_estimate: Real,
        /// The limit (`Options::particle_limit`).
        limit: usize,
    },
    /// A sphere of a user-supplied bottom layer or of an imported pack is not usable.
    #[error("sphere {index}: {reason}")]
    InvalidSphere {
        /// Index of the sphere in the input.
        index: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A size specification cannot be used (unknown grade, bad sieve table, too many classes).
    #[error("{reason}")]
    InvalidSize {
        /// What is wrong, naming the value and the rule.
        reason: String,
    },
    /// A file could not be opened, read or written.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: String,
        /// What the operating system or the format said.
        message: String,
    },
    /// A pack file is malformed.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The file (or `<input>` for in-memory data).
        path: String,
        /// 1-based line number where the problem was found.
        line: usize,
        /// What is wrong, naming the field and the value.
        message: String,
    },
    /// The JSON sidecar of a CSV pack file (`pack.csv.json`, see
    /// [`io::CsvSidecar`](crate::io::CsvSidecar)) is malformed, or disagrees
    /// with the CSV it describes.
    #[error("{path}: {}", sidecar_message(*.field, .message))]
    Sidecar {
        /// The sidecar file (or `<sidecar>` for in-memory text).
        path: String,
        /// The field at fault (`unit`, `box`, `periodic`, `spheres`, ...);
        /// `None` where the file as a whole is (not JSON, not an object).
        field: Option<&'static str>,
        /// What is wrong, naming the value found and the one expected.
        message: String,
    },
    /// The checker found overlaps, spheres outside the box, or suspended
    /// spheres (the full report is inside).
    #[error("{0}")]
    InvalidPack(Box<crate::violations::Violations>),
    /// A lattice form name that proppack does not know.
    #[error("unknown lattice form {name:?}: expected one of {known}")]
    UnknownForm {
        /// The name given.
        name: String,
        /// The known names and aliases, comma-separated.
        known: String,
    },
    /// A lattice's solid fraction above its close packing (touching spheres).
    #[error(
        "solid_fraction {value:?} is above the close packing of the {form} lattice, {maximum:.12} (spheres would overlap)"
    )]
    AboveClosePacking {
        /// The form's name.
        form: &'static str,
        /// The solid fraction given.
        value: Real,
        /// The form's close-packing solid fraction.
        maximum: Real,
    },
    /// A box side shorter than one repeat unit of a lattice form.
    #[error("{name} {value:?} is smaller than one cell of the {form} lattice, {cell:?}")]
    BoxSmallerThanCell {
        /// `width`, `height` or `length`.
        name: &'static str,
        /// The box size along that axis.
        value: Real,
        /// The repeat unit's side along that axis.
        cell: Real,
        /// The form's name.
        form: &'static str,
    },
    /// No pack width carries the requested areal concentration.
    #[error(
        "concentration {target:.6} kg/m2 cannot be reached: {reason} (the closest pack carries {reached:.6} kg/m2)"
    )]
    LoadingNotReached {
        /// The target, in kg/m².
        target: Real,
        /// The concentration of the closest pack built, in kg/m².
        reached: Real,
        /// Why, in words.
        reason: &'static str,
    },
    /// Arrays given together have different lengths.
    #[error("{name} has {found} entries, expected {expected}")]
    LengthMismatch {
        /// Name of the array.
        name: &'static str,
        /// Its length.
        found: usize,
        /// The length it should have.
        expected: usize,
    },
    /// The flow solver's lattice would exceed the configured node limit.
    #[error(
        "the flow lattice would have {nodes} nodes (up to about {bytes_estimate:.3e} bytes), more than the limit of \
         {limit} nodes; lower the resolution, take a smaller window, or raise `node_limit`"
    )]
    TooManyNodes {
        /// Lattice nodes in the box.
        nodes: usize,
        /// The planned memory of the lattice's buffers, in bytes.
        bytes_estimate: Real,
        /// The limit (`FlowOptions::node_limit`).
        limit: usize,
    },
    /// The flow solver's lattice needs more memory than is available: found
    /// before allocating, from the planned size of its buffers against the
    /// memory available (Linux: `MemAvailable` of `/proc/meminfo`), or when
    /// an allocation fails.
    #[error(
        "the flow lattice needs about {bytes:.3e} bytes for about {fluid_nodes:.3e} fluid nodes ({nodes:.3e} nodes \
         in its box); {}; lower the resolution or take a smaller window",
        available_words(*.available)
    )]
    FlowOutOfMemory {
        /// Lattice nodes in the box.
        nodes: usize,
        /// Fluid nodes planned.
        fluid_nodes: usize,
        /// The planned memory of the lattice's buffers, in bytes.
        bytes: Real,
        /// The memory available when it was checked, in bytes; `None` where
        /// the system does not say (an allocation failed).
        available: Option<u64>,
    },
    /// The flow solver's lattice has more nodes than its 32-bit indices can
    /// address (`proppack_flow::MAX_FLUID_NODES`, `proppack_flow::MAX_BOX_NODES`).
    #[error(
        "the flow lattice would have {count} {what}, more than the {limit} that the solver's 32-bit indices can \
         address; lower the resolution or take a smaller window"
    )]
    LatticeIndexLimit {
        /// What is counted: `fluid nodes` or `nodes in its box`.
        what: &'static str,
        /// How many there would be (planned from the porosity, or counted).
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// A flow run blew up (NaN, or a Mach number above the stability bound).
    #[error("the flow solver became unstable at step {step} (Mach number {mach:.3e}): {advice}")]
    FlowUnstable {
        /// The step at which it was seen.
        step: usize,
        /// The largest Mach number then.
        mach: Real,
        /// What to change.
        advice: &'static str,
    },
}

/// The memory available, in words, for [`Error::FlowOutOfMemory`].
fn available_words(available: Option<u64>) -> String {
    match available {
        Some(bytes) => format!("{bytes:.3e} bytes are available"),
        None => "the allocation failed".to_owned(),
    }
}

impl Error {
    /// The same error with the parameter `from` called `to`: an entry point
    /// that takes a value under another name (an option field) reports it
    /// under the name its caller used. Other errors pass unchanged.
    pub(crate) fn renamed(self, from: &'static str, to: &'static str) -> Error {
        match self {
            Error::InvalidParameter { name, value, rule } if name == from => {
                Error::InvalidParameter { name: to, value, rule }
            }
            other => other,
        }
    }
}

/// The message of an [`Error::Sidecar`]: `field box: ...`, or the message alone.
fn sidecar_message(field: Option<&str>, message: &str) -> String {
    match field {
        Some(field) => format!("field {field}: {message}"),
        None => message.to_owned(),
    }
}

/// The value of an [`Error::InvalidParameter`], as it was given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A real number (shown in its shortest round-trip form: `0.5`, `1e300`, `NaN`).
    Real(Real),
    /// A count (shown as a whole number: `0`, `17`).
    Count(u64),
}

impl From<Real> for Value {
    fn from(x: Real) -> Value {
        Value::Real(x)
    }
}

impl From<usize> for Value {
    fn from(n: usize) -> Value {
        Value::Count(n as u64)
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Value::Real(x) => write!(f, "{}", crate::math::Num(x)),
            Value::Count(n) => write!(f, "{n}"),
        }
    }
}

/// Checks that `value` is a finite, normal, strictly positive number: the
/// one rule of every size, tolerance and density of proppack (the CLI's flag
/// parsers call it too).
///
/// # Errors
/// [`Error::InvalidParameter`] naming `name`, the value and the rule broken.
///
/// # Example
/// ```
/// use proppack_core::positive;
/// assert_eq!(positive("width", 2.5), Ok(2.5));
/// assert_eq!(positive("width", -1.0).unwrap_err().to_string(), "width -1 is invalid: must be greater than 0");
/// ```
pub fn positive(name: &'static str, value: Real) -> Result<Real, Error> {
    if value.is_nan() {
        return Err(Error::InvalidParameter { name, value: value.into(), rule: "must be a number, not NaN" });
    }
    if value.is_infinite() {
        return Err(Error::InvalidParameter { name, value: value.into(), rule: "must be finite" });
    }
    if value <= 0.0 {
        return Err(Error::InvalidParameter { name, value: value.into(), rule: "must be greater than 0" });
    }
    if !value.is_normal() {
        return Err(Error::InvalidParameter {
            name,
            value: value.into(),
            rule: "must be a normal floating-point number (it is subnormal)",
        });
    }
    Ok(value)
}
