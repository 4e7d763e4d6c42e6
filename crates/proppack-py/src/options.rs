//! The arguments of `simulate` as a core [`Scene`] and [`Options`].
//!
//! This is the one place that knows how Python spells each option; when the
//! core's options grow (size distributions), they grow here, in
//! [`SimulateArgs`] and in `simulate`'s signature.

use proppack_core::{BottomLayer, Options, Scene};
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::convert;

/// The names of the regular bottom layers, as Python spells them.
pub const BOTTOM_NAMES: [&str; 3] = ["monte_carlo", "square", "hexagonal"];

/// The arguments of `simulate`, as Python objects (converted by [`SimulateArgs::convert`]).
pub struct SimulateArgs<'a, 'py> {
    pub width: &'a Bound<'py, PyAny>,
    pub height: &'a Bound<'py, PyAny>,
    pub length: &'a Bound<'py, PyAny>,
    pub diameter: &'a Bound<'py, PyAny>,
    pub seed: &'a Bound<'py, PyAny>,
    pub max_particles: Option<&'a Bound<'py, PyAny>>,
    pub bottom: &'a Bound<'py, PyAny>,
    pub top: &'a Bound<'py, PyAny>,
    pub particle_limit: &'a Bound<'py, PyAny>,
}

impl SimulateArgs<'_, '_> {
    /// The scene and options; a `TypeError` or `InvalidInputError` naming the
    /// argument for what the core types cannot hold. Ranges are left to the
    /// core's validation, which runs when the simulation starts.
    #[allow(clippy::needless_update)] // see `..Options::default()` below
    pub fn convert(&self) -> PyResult<(Scene, Options)> {
        let scene = Scene::new(
            convert::real("width", self.width)?,
            convert::real("height", self.height)?,
            convert::real("length", self.length)?,
            convert::real("diameter", self.diameter)?,
        );
        // 0 passes here, to get the core's own message for it.
        let max_particles = self
            .max_particles
            .map(|m| convert::count("max_particles", m, 0, "must be at least 1 (or None for no limit)"))
            .transpose()?;
        let options = Options {
            seed: convert::seed(self.seed)?,
            max_particles,
            bottom: bottom_layer(self.bottom)?,
            top: convert::top_rule(self.top)?,
            particle_limit: convert::count("particle_limit", self.particle_limit, 0, "must be a non-negative integer")?,
            // Options the core grows keep their defaults until they are wrapped here.
            ..Options::default()
        };
        Ok((scene, options))
    }
}

/// A bottom layer: a name from [`BOTTOM_NAMES`], or floor centres `(k, 2)`.
fn bottom_layer(value: &Bound<'_, PyAny>) -> PyResult<BottomLayer> {
    if value.is_instance_of::<PyString>() {
        return Ok(match convert::choice("bottom", value, &BOTTOM_NAMES)?.as_ref() {
            "square" => BottomLayer::Square,
            "hexagonal" => BottomLayer::Hexagonal,
            _ => BottomLayer::MonteCarlo,
        });
    }
    Ok(BottomLayer::Custom(convert::rows::<2>("bottom", value)?))
}
