//! The flow solver for a Python `Packing`: options from keywords (unset ones
//! take proppack-flow's defaults), the run without the GIL and
//! interruptible, the result as a dict for `proppack.FlowResult`: its serde
//! serialisation (the keys of `proppack permeability --json`) walked into
//! Python values, and the velocity field as a numpy array.

use std::ops::ControlFlow;

use numpy::IntoPyArray;
use numpy::ndarray::Array4;
use proppack_flow::{self as flow, FlowOptions, FlowProgress, Sample, Storage, VelocityField, WallTreatment};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;

use crate::errors::{from_core, guard, invalid_input, out_of_memory};
use crate::{convert, packing};

/// Flow options from the keywords of `proppack.permeability`.
#[allow(clippy::too_many_arguments)]
fn options(
    axis: &Bound<'_, PyAny>,
    resolution: Option<&Bound<'_, PyAny>>,
    boundary: Option<&Bound<'_, PyAny>>,
    tau: Option<&Bound<'_, PyAny>>,
    tolerance: Option<&Bound<'_, PyAny>>,
    max_steps: Option<&Bound<'_, PyAny>>,
    margin: Option<&Bound<'_, PyAny>>,
    window: Option<&Bound<'_, PyAny>>,
    sample: Option<&Bound<'_, PyAny>>,
    buffer: Option<&Bound<'_, PyAny>>,
    node_limit: Option<&Bound<'_, PyAny>>,
    storage: Option<&Bound<'_, PyAny>>,
    threads: Option<&Bound<'_, PyAny>>,
) -> PyResult<FlowOptions> {
    let mut o = FlowOptions { axis: convert::axis(axis)?, ..FlowOptions::default() };
    if let Some(v) = resolution {
        o.resolution = convert::real("resolution", v)?;
    }
    if let Some(v) = boundary {
        let names = WallTreatment::ALL.map(WallTreatment::name);
        let name = convert::choice("boundary", v, &names)?;
        o.walls = WallTreatment::from_name(&name).unwrap_or_default();
    }
    if let Some(v) = tau {
        o.tau = Some(convert::real("tau", v)?);
    }
    if let Some(v) = tolerance {
        o.tolerance = convert::real("tolerance", v)?;
    }
    if let Some(v) = max_steps {
        o.max_steps = convert::count("max_steps", v, 1, "must be an integer of at least 1")?;
    }
    if let Some(v) = margin {
        o.margin = convert::real("margin", v)?;
    }
    if let Some(v) = window {
        let values = convert::values("window", v)?;
        let [lo, hi] = values[..] else {
            return Err(invalid_input(v.py(), format!("window has {} values, expected 2 (lo, hi)", values.len())));
        };
        o.window = Some([lo, hi]);
    }
    if let Some(v) = sample {
        let name = convert::choice("sample", v, &Sample::NAMES)?;
        o.sample = Sample::from_name(&name).unwrap_or_default();
    }
    if let Some(v) = buffer {
        o.buffer = convert::real("buffer", v)?;
    }
    if let Some(v) = node_limit {
        o.node_limit = convert::count("node_limit", v, 1, "must be an integer of at least 1")?;
    }
    if let Some(v) = storage {
        let name = convert::choice("storage", v, &Storage::NAMES)?;
        o.storage = Storage::from_name(&name).unwrap_or_default();
    }
    if let Some(v) = threads {
        o.threads = Some(convert::count("threads", v, 1, "must be an integer of at least 1")?);
    }
    Ok(o)
}

/// The keys of an extrapolated result's serialisation that `proppack.FlowResult`
/// has no field for: the coarse run's own object (the dict keeps its
/// resolution, `coarse_resolution`) and the extrapolated k in darcy (it
/// follows from `k_extrapolated`).
const NOT_IN_FLOW_RESULT: [&str; 2] = ["coarse", "darcy_extrapolated"];

/// A JSON value as the Python value it reads as: `None`, `bool`, `int`,
/// `float`, `str`, `list`, `dict`.
fn to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    match value {
        Value::Null => Ok(py.None().into_bound(py)),
        Value::Bool(b) => b.into_bound_py_any(py),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_bound_py_any(py),
            (None, Some(i)) => i.into_bound_py_any(py),
            // Every other number serde_json holds is an f64, bit for bit.
            (None, None) => n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py),
        },
        Value::String(s) => s.into_bound_py_any(py),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            Ok(list.into_any())
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (key, item) in map {
                dict.set_item(key, to_python(py, item)?)?;
            }
            Ok(dict.into_any())
        }
    }
}

/// A serialisable result as a dict of plain values.
fn to_dict<'py>(py: Python<'py>, result: &impl serde::Serialize) -> PyResult<Bound<'py, PyDict>> {
    let value = serde_json::to_value(result).map_err(|e| invalid_input(py, e.to_string()))?;
    Ok(to_python(py, &value)?.cast_into::<PyDict>()?)
}

/// Adds the velocity field to a result's dict: `velocity` as a numpy array
/// `(nx, ny, nz, 3)`, `velocity_origin`, `velocity_spacing`.
fn add_velocity(py: Python<'_>, out: &Bound<'_, PyDict>, field: &VelocityField) -> PyResult<()> {
    let [nx, ny, nz] = field.dims;
    // Stored x fastest; numpy gets (nx, ny, nz, 3) indexed [i, j, k],
    // written in its own order: one copy, allocated fallibly.
    let mut flat: Vec<f64> = Vec::new();
    flat.try_reserve_exact(3 * field.velocity.len()).map_err(|_| {
        let bytes = (24 * field.velocity.len()) as f64;
        out_of_memory(py, format!("the velocity field's array needs {bytes:.3e} bytes; the allocation failed"))
    })?;
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                flat.extend(field.velocity[i + nx * (j + ny * k)]);
            }
        }
    }
    let array = Array4::from_shape_vec((nx, ny, nz, 3), flat).map_err(|e| invalid_input(py, e.to_string()))?;
    out.set_item("velocity", array.into_pyarray(py))?;
    out.set_item("velocity_origin", field.origin.to_vec())?;
    out.set_item("velocity_spacing", field.spacing)?;
    Ok(())
}

/// Permeability of a `Packing` (see `proppack.permeability`).
#[pyfunction]
#[pyo3(signature = (
    pack, *, axis, resolution, boundary, tau, tolerance, max_steps, margin, window, sample, buffer, node_limit,
    storage, threads, velocity, richardson, progress
))]
#[allow(clippy::too_many_arguments)]
fn permeability<'py>(
    py: Python<'py>,
    pack: &Bound<'py, PyAny>,
    axis: &Bound<'py, PyAny>,
    resolution: Option<&Bound<'py, PyAny>>,
    boundary: Option<&Bound<'py, PyAny>>,
    tau: Option<&Bound<'py, PyAny>>,
    tolerance: Option<&Bound<'py, PyAny>>,
    max_steps: Option<&Bound<'py, PyAny>>,
    margin: Option<&Bound<'py, PyAny>>,
    window: Option<&Bound<'py, PyAny>>,
    sample: Option<&Bound<'py, PyAny>>,
    buffer: Option<&Bound<'py, PyAny>>,
    node_limit: Option<&Bound<'py, PyAny>>,
    storage: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
    velocity: bool,
    richardson: bool,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(py, || {
        let mut options = options(
            axis, resolution, boundary, tau, tolerance, max_steps, margin, window, sample, buffer, node_limit, storage,
            threads,
        )?;
        options.keep_velocity = velocity;
        let pack = packing::from_python(pack)?;
        let progress = progress.map(Bound::unbind);
        let mut failure: Option<PyErr> = None;
        if richardson {
            // Both runs report to the one callback; an exception (Ctrl-C)
            // stops the run in progress, and the next at its first look.
            let result = py.detach(|| {
                flow::permeability_extrapolated_with(&pack, &options, |_, p| {
                    observe(progress.as_ref(), p, &mut failure)
                })
            });
            if let Some(err) = failure {
                return Err(err);
            }
            let result = result.map_err(|e| from_core(py, &e))?;
            let out = to_dict(py, &result)?;
            for key in NOT_IN_FLOW_RESULT {
                out.del_item(key)?;
            }
            if let Some(field) = &result.fine.velocity {
                add_velocity(py, &out, field)?;
            }
            return Ok(out);
        }
        let result =
            py.detach(|| flow::permeability_with(&pack, &options, |p| observe(progress.as_ref(), p, &mut failure)));
        if let Some(err) = failure {
            return Err(err);
        }
        let result = result.map_err(|e| from_core(py, &e))?;
        let out = to_dict(py, &result)?;
        if let Some(field) = &result.velocity {
            add_velocity(py, &out, field)?;
        }
        Ok(out)
    })
}

/// One call of the solver's observer: pending signals (Ctrl-C), then
/// `progress(step, max_steps, residual, tolerance, expected_steps)`; an
/// exception stops the run.
fn observe(progress: Option<&Py<PyAny>>, p: FlowProgress, failure: &mut Option<PyErr>) -> ControlFlow<()> {
    if failure.is_some() {
        return ControlFlow::Break(());
    }
    Python::attach(|py| {
        let outcome = py.check_signals().and_then(|()| match progress {
            Some(callback) => {
                callback.call1(py, (p.step, p.max_steps, p.residual, p.tolerance, p.expected_steps)).map(drop)
            }
            None => Ok(()),
        });
        match outcome {
            Ok(()) => ControlFlow::Continue(()),
            Err(err) => {
                *failure = Some(err);
                ControlFlow::Break(())
            }
        }
    })
}

/// proppack-flow's defaults, by keyword.
#[pyfunction]
fn flow_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let o = FlowOptions::default();
    let out = PyDict::new(py);
    out.set_item("axis", o.axis.name())?;
    out.set_item("resolution", o.resolution)?;
    out.set_item("boundary", o.walls.name())?;
    out.set_item("tau", o.tau)?;
    out.set_item("tolerance", o.tolerance)?;
    out.set_item("max_steps", o.max_steps)?;
    out.set_item("margin", o.margin)?;
    out.set_item("sample", o.sample.name())?;
    out.set_item("buffer", o.buffer)?;
    out.set_item("node_limit", o.node_limit)?;
    out.set_item("storage", o.storage.name())?;
    Ok(out)
}

/// Adds the flow functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(permeability, m)?)?;
    m.add_function(wrap_pyfunction!(flow_defaults, m)?)?;
    Ok(())
}
