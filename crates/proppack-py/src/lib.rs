//! `proppack._proppack`: the Rust half of the Python package.
//!
//! It only converts arguments, calls `proppack_core` and `proppack_flow`
//! and hands back numpy arrays; the user-facing API is the pure-Python
//! package `proppack` (`python/proppack/`).
//!
//! Design: the Python `Packing` is a plain Python class holding numpy arrays
//! (the state dict of `packing::to_state`), and this module exposes plain
//! functions taking and returning arrays. That keeps one copy of the data
//! (numpy's), makes pickling the default pickling of a few arrays (so packs
//! travel to worker processes and across versions of this module), lets
//! users build packs from their own arrays, and leaves nothing here that
//! could get out of sync with the arrays. The price is that `check` and
//! friends rebuild a core pack from the arrays: one O(n) copy, small next to
//! the work they do.
//!
//! Every entry point runs in `errors::guard`, so a Rust panic becomes
//! `ProppackError`, never an abort; long work runs with the GIL released.

mod analysis;
mod convert;
mod errors;
mod files;
mod flow;
mod lattice;
mod loading;
mod options;
mod packing;
mod simulation;
mod viz;

use numpy::IntoPyArray;
use numpy::ndarray::Array1;
use proppack_core::DEFAULT_PARTICLE_LIMIT;
use proppack_core::{BottomLayer, CheckOptions, LengthUnit, Options, Rule, Scene, Sizes, TopRule, ViolationKind, Wall};
use proppack_core::{GRADES, MAX_CLASSES};
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict, PyTuple};

use crate::errors::{from_core, guard};
use crate::options::SimulateArgs;

/// Builds a packing; the state dict of a `Packing` (see `proppack.simulate`).
#[pyfunction]
#[pyo3(signature = (
    *, width, height, length, diameter, grade, sizes, seed, max_particles, bottom, top, particle_limit, unit, periodic,
    progress, concentration=None, concentration_unit=None, specific_gravity=None, density=None
))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    width: &Bound<'py, PyAny>,
    height: &Bound<'py, PyAny>,
    length: &Bound<'py, PyAny>,
    diameter: Option<&Bound<'py, PyAny>>,
    grade: Option<&Bound<'py, PyAny>>,
    sizes: Option<&Bound<'py, PyAny>>,
    seed: &Bound<'py, PyAny>,
    max_particles: Option<&Bound<'py, PyAny>>,
    bottom: &Bound<'py, PyAny>,
    top: &Bound<'py, PyAny>,
    particle_limit: &Bound<'py, PyAny>,
    unit: &Bound<'py, PyAny>,
    periodic: &Bound<'py, PyAny>,
    progress: Option<Bound<'py, PyAny>>,
    concentration: Option<&Bound<'py, PyAny>>,
    concentration_unit: Option<&Bound<'py, PyAny>>,
    specific_gravity: Option<&Bound<'py, PyAny>>,
    density: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(py, || {
        let density = loading::grain_density(py, specific_gravity, density)?;
        let args = SimulateArgs {
            width,
            height,
            length,
            diameter,
            grade,
            sizes,
            seed,
            max_particles,
            bottom,
            top,
            particle_limit,
            unit,
            periodic,
        };
        let (scene, options) = args.convert()?;
        let progress = progress.map(Bound::unbind);
        let Some(concentration) = concentration else {
            let state = packing::to_state(py, simulation::run(py, &scene, &options, progress.as_ref())?)?;
            state.set_item("density", density)?;
            return Ok(state);
        };
        let unit = concentration_unit.map(|u| loading::concentration_unit(py, u)).transpose()?.unwrap_or_default();
        let Some(density) = density else {
            return Err(errors::invalid_input(
                py,
                "concentration needs the grain density: give specific_gravity, density or a material",
            ));
        };
        // Checked in the user's unit, so that the message shows the value given.
        let given = convert::real("concentration", concentration)?;
        proppack_core::positive("concentration", given).map_err(|e| from_core(py, &e))?;
        let target = unit.to_si(given);
        let loading = proppack_core::Loading { concentration: target, density };
        let loaded = simulation::run_to_loading(py, &scene, &options, loading, progress.as_ref())?;
        let state = packing::to_state(py, loaded.pack)?;
        state.set_item("density", density)?;
        let info = PyDict::new(py);
        info.set_item("concentration", unit.from_si(loaded.concentration))?;
        info.set_item("target", unit.from_si(target))?;
        info.set_item("unit", unit.symbol())?;
        info.set_item("trials", loaded.trials)?;
        state.set_item("loading", info)?;
        Ok(state)
    })
}

/// The size classes of `diameter`, `grade` or `sizes` (see `proppack.size_classes`).
#[pyfunction]
#[pyo3(signature = (*, diameter=None, grade=None, sizes=None, unit=None))]
fn size_classes<'py>(
    py: Python<'py>,
    diameter: Option<&Bound<'py, PyAny>>,
    grade: Option<&Bound<'py, PyAny>>,
    sizes: Option<&Bound<'py, PyAny>>,
    unit: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(py, || {
        let unit = unit.map(|u| convert::length_unit("unit", u)).transpose()?.unwrap_or_default();
        let classes = options::sizes(diameter, grade, sizes)?.classes(unit).map_err(|e| from_core(py, &e))?;
        let out = PyDict::new(py);
        out.set_item("sauter_diameter", classes.sauter_diameter())?;
        out.set_item("diameters", Array1::from_vec(classes.diameters).into_pyarray(py))?;
        out.set_item("number_fractions", Array1::from_vec(classes.number_fractions).into_pyarray(py))?;
        out.set_item("mass_fractions", Array1::from_vec(classes.mass_fractions).into_pyarray(py))?;
        Ok(out)
    })
}

/// The state dict of a `Packing` built from arrays (see `Packing.from_arrays`).
#[pyfunction]
#[pyo3(signature = (centers, radii, r#box, unit, *, periodic=None))]
fn from_arrays<'py>(
    py: Python<'py>,
    centers: &Bound<'py, PyAny>,
    radii: &Bound<'py, PyAny>,
    r#box: &Bound<'py, PyAny>,
    unit: &Bound<'py, PyAny>,
    periodic: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(py, || {
        let mut pack = packing::from_arrays(py, centers, radii, r#box)?;
        pack.unit = convert::length_unit("unit", unit)?;
        if let Some(periodic) = periodic {
            pack.periodic = convert::periodic(periodic)?;
        }
        packing::to_state(py, pack)
    })
}

/// Checks a `Packing`; raises `CheckError` with the checker's summary.
#[pyfunction]
fn check(py: Python<'_>, pack: &Bound<'_, PyAny>) -> PyResult<()> {
    guard(py, || {
        let pack = packing::from_python(pack)?;
        py.detach(|| proppack_core::check(&pack)).map_err(|e| from_core(py, &e))
    })
}

/// The checker's report on a `Packing`, as a dict.
#[pyfunction]
#[pyo3(signature = (pack, *, overlap_tolerance=None, contact_tolerance=None, max_listed=None))]
fn inspect<'py>(
    py: Python<'py>,
    pack: &Bound<'py, PyAny>,
    overlap_tolerance: Option<&Bound<'py, PyAny>>,
    contact_tolerance: Option<&Bound<'py, PyAny>>,
    max_listed: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(py, || {
        let mut options = CheckOptions::default();
        if let Some(t) = overlap_tolerance {
            options.overlap_tolerance = convert::real("overlap_tolerance", t)?;
        }
        if let Some(t) = contact_tolerance {
            options.contact_tolerance = convert::real("contact_tolerance", t)?;
        }
        if let Some(m) = max_listed {
            options.max_listed = convert::count("max_listed", m, 0, "must be a non-negative integer")?;
        }
        let pack = packing::from_python(pack)?;
        let report = py.detach(|| proppack_core::inspect(&pack, &options)).map_err(|e| from_core(py, &e))?;
        packing::report(py, &report)
    })
}

/// The core's defaults, under the names of `simulate`'s arguments (the
/// Python signature spells them out; a test keeps the two equal).
#[pyfunction]
fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    guard(py, || {
        let scene = Scene::default();
        let options = Options::default();
        let out = PyDict::new(py);
        out.set_item("width", scene.fracture.width)?;
        out.set_item("height", scene.fracture.height)?;
        out.set_item("length", scene.fracture.length)?;
        if let Sizes::Single(diameter) = scene.sizes {
            out.set_item("diameter", diameter)?;
        }
        out.set_item("seed", options.seed)?;
        out.set_item("max_particles", options.max_particles)?;
        out.set_item("bottom", options.bottom.name())?;
        out.set_item("top", options.top.name())?;
        out.set_item("particle_limit", options.particle_limit)?;
        out.set_item("unit", scene.unit.symbol())?;
        let periodic = if scene.periodic.any() { scene.periodic.name() } else { Scene::PERIODIC_NAMES[0].to_owned() };
        out.set_item("periodic", periodic)?;
        Ok(out)
    })
}

/// Runs the `proppack` command line on `args` (the program name first) and
/// returns its exit status: the Python package's console command. The CLI
/// takes over Ctrl-C for the process, so this is for that command only.
#[pyfunction]
fn cli_main(py: Python<'_>, args: Vec<String>) -> u8 {
    py.detach(|| proppack_cli::exit_status(proppack_cli::run(args)))
}

/// Panics inside Rust, to test that the panic becomes `ProppackError`.
#[pyfunction]
fn _panic_for_tests(py: Python<'_>) -> PyResult<()> {
    guard(py, || panic!("deliberate panic for tests"))
}

/// The Rust half of proppack (see the `proppack` package for the API).
#[pymodule]
fn _proppack(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(from_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(inspect, m)?)?;
    m.add_function(wrap_pyfunction!(defaults, m)?)?;
    m.add_function(wrap_pyfunction!(size_classes, m)?)?;
    analysis::register(m)?;
    files::register(m)?;
    viz::register(m)?;
    flow::register(m)?;
    lattice::register(m)?;
    loading::register(m)?;
    m.add_function(wrap_pyfunction!(cli_main, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_tests, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("RULE_NAMES", PyTuple::new(py, Rule::ALL.map(Rule::name))?)?;
    m.add("WALL_NAMES", PyTuple::new(py, Wall::ALL.map(Wall::name))?)?;
    m.add("BOTTOM_NAMES", PyTuple::new(py, BottomLayer::NAMES)?)?;
    m.add("TOP_NAMES", PyTuple::new(py, TopRule::NAMES)?)?;
    m.add("PERIODIC_NAMES", PyTuple::new(py, Scene::PERIODIC_NAMES)?)?;
    m.add("TOP_ALIASES", TopRule::ALIASES.into_py_dict(py)?)?;
    m.add("BOTTOM_ALIASES", BottomLayer::ALIASES.into_py_dict(py)?)?;
    m.add("BASIS_NAMES", PyTuple::new(py, proppack_core::Basis::NAMES)?)?;
    m.add("VIOLATION_NAMES", PyTuple::new(py, ViolationKind::NAMES)?)?;
    m.add("PROGRESS_INTERVAL", proppack_core::PROGRESS_INTERVAL)?;
    m.add("DEFAULT_PARTICLE_LIMIT", DEFAULT_PARTICLE_LIMIT)?;
    m.add("GRADES", PyTuple::new(py, GRADES)?)?;
    m.add("UNIT_NAMES", PyTuple::new(py, LengthUnit::ALL.map(LengthUnit::symbol))?)?;
    m.add("VTK_ENCODING_NAMES", PyTuple::new(py, proppack_core::io::VtkEncoding::NAMES)?)?;
    m.add("AXIS_NAMES", PyTuple::new(py, proppack_core::analysis::Axis::NAMES)?)?;
    m.add("BOUNDARY_NAMES", PyTuple::new(py, proppack_flow::WallTreatment::NAMES)?)?;
    m.add("SAMPLE_NAMES", PyTuple::new(py, proppack_flow::Sample::NAMES)?)?;
    m.add("STORAGE_NAMES", PyTuple::new(py, proppack_flow::Storage::NAMES)?)?;
    m.add("DEFAULT_VTK_ENCODING", proppack_core::io::VtkEncoding::default().name())?;
    m.add("UNIT_SYMBOLS", LengthUnit::ALL.map(|u| (u.name(), u.symbol())).into_py_dict(py)?)?;
    m.add("MAX_CLASSES", MAX_CLASSES)?;
    m.add("DEFAULT_BULK_MARGIN_DIAMETERS", proppack_core::analysis::DEFAULT_BULK_MARGIN_DIAMETERS)?;
    m.add("DEFAULT_LOGNORMAL_CLASSES", proppack_core::DEFAULT_LOGNORMAL_CLASSES)?;
    Ok(())
}
