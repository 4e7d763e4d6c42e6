//! The serialisation of a result: the keys of `proppack permeability
//! --json` and of the Python dict, written out here, so that a field that
//! goes missing on either side (or a new one nobody lists) fails a test.

use proppack_flow::{FlowOptions, FlowResult, WallTreatment, permeability, permeability_extrapolated};

use crate::slit;

/// The keys of a result, in the order of `FlowResult::to_json` (sorted).
const RESULT_KEYS: [&str; 32] = [
    "axis",
    "boundary",
    "bytes",
    "closed_nodes",
    "conductivity_d_cm",
    "conductivity_md_ft",
    "converged",
    "darcy",
    "error_basis",
    "error_estimate",
    "fluid_nodes",
    "k",
    "k_last",
    "k_m2",
    "mach",
    "millidarcy",
    "mlups",
    "node_porosity",
    "nodes",
    "porosity",
    "resolution",
    "reynolds",
    "sample",
    "seconds",
    "spacing",
    "status",
    "steps",
    "storage",
    "tau",
    "unit",
    "width",
    "window",
];

/// What an extrapolated result adds to the fine run's keys.
const EXTRAPOLATED_KEYS: [&str; 4] = ["coarse", "coarse_resolution", "darcy_extrapolated", "k_extrapolated"];

fn keys(json: &str) -> Vec<String> {
    let value: serde_json::Value = serde_json::from_str(json).unwrap();
    value.as_object().unwrap().keys().cloned().collect()
}

fn tiny_run() -> FlowResult {
    let options = FlowOptions { resolution: 6.0, walls: WallTreatment::Halfway, ..FlowOptions::default() };
    permeability(&slit(1.0, 0.5), &options).unwrap()
}

#[test]
fn a_result_serialises_to_exactly_the_listed_keys() {
    let result = tiny_run();
    assert_eq!(keys(&result.to_json()), RESULT_KEYS);
    // The serialisation itself, in the fields' order, has the same keys.
    let direct: serde_json::Value = serde_json::from_str(&serde_json::to_string(&result).unwrap()).unwrap();
    assert_eq!(direct, serde_json::from_str::<serde_json::Value>(&result.to_json()).unwrap());
}

#[test]
fn the_json_holds_the_values_of_the_result() {
    let result = tiny_run();
    let json: serde_json::Value = serde_json::from_str(&result.to_json()).unwrap();
    // Names as strings, the wall treatment as `boundary`.
    assert_eq!(json["axis"], "z");
    assert_eq!(json["status"], "converged");
    assert_eq!(json["boundary"], "halfway");
    assert_eq!(json["unit"], "mm");
    assert!(json["sample"].is_null(), "the slit is periodic along the flow");
    assert_eq!(json["converged"], true);
    // Numbers read back to the same bits (serde_json's float_roundtrip).
    assert_eq!(json["k"].as_f64().unwrap().to_bits(), result.k.unwrap().to_bits());
    assert_eq!(json["darcy"].as_f64().unwrap().to_bits(), result.darcy().unwrap().to_bits());
    assert_eq!(json["conductivity_md_ft"].as_f64(), result.conductivity_md_ft());
    assert_eq!(json["nodes"], serde_json::json!(result.nodes));
    assert_eq!(json["window"], serde_json::json!(result.window));
    assert_eq!(json["bytes"].as_u64(), Some(result.bytes as u64));
    // Not converged: no permeability, no darcy.
    let capped =
        permeability(&slit(1.0, 0.5), &FlowOptions { resolution: 6.0, max_steps: 10, ..FlowOptions::default() })
            .unwrap();
    let json: serde_json::Value = serde_json::from_str(&capped.to_json()).unwrap();
    assert_eq!((json["status"].as_str(), json["converged"].as_bool()), (Some("step_limit"), Some(false)));
    assert!(json["k"].is_null() && json["darcy"].is_null() && json["k_last"].is_f64());
}

#[test]
fn an_extrapolated_result_serialises_to_the_fine_runs_keys_and_the_extrapolation() {
    let options = FlowOptions { resolution: 6.0, walls: WallTreatment::Halfway, ..FlowOptions::default() };
    let e = permeability_extrapolated(&slit(1.0, 0.5), &options).unwrap();
    let json: serde_json::Value = serde_json::from_str(&e.to_json()).unwrap();
    let mut expected: Vec<&str> = RESULT_KEYS.iter().chain(&EXTRAPOLATED_KEYS).copied().collect();
    expected.sort_unstable();
    assert_eq!(keys(&e.to_json()), expected);
    assert_eq!(keys(&json["coarse"].to_string()), RESULT_KEYS);
    assert_eq!(json["coarse"], serde_json::from_str::<serde_json::Value>(&e.coarse.to_json()).unwrap());
    assert_eq!(json["k_extrapolated"].as_f64(), e.k);
    assert_eq!(json["darcy_extrapolated"].as_f64(), e.darcy());
    assert_eq!(json["error_estimate"].as_f64(), e.relative_error);
    assert_eq!(json["coarse_resolution"].as_f64(), Some(e.coarse.resolution));
    let fine: serde_json::Value = serde_json::from_str(&e.fine.to_json()).unwrap();
    for key in RESULT_KEYS {
        assert_eq!(json[key], fine[key], "{key}");
    }
}
