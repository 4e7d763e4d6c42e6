//! `proppack permeability`: a converged k as text and JSON, the velocity
//! field file, Ctrl-C (exit 130, no permeability), bad options and
//! lattices too large for the machine (exit 2), and exactly the keys of
//! the result in `--json`.

use proppack_core::{Fracture, Packing, Periodic};

use crate::{proppack, temp};

/// The keys of `--json`: proppack-flow's serialisation of a result, sorted
/// (its own tests list them too, `crates/proppack-flow/tests/suite/json.rs`,
/// and the Python dict has the same, `tests/python/test_flow_fields.py`).
const JSON_KEYS: [&str; 32] = [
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

/// What `--richardson --json` adds to them.
const RICHARDSON_KEYS: [&str; 4] = ["coarse", "coarse_resolution", "darcy_extrapolated", "k_extrapolated"];

/// A periodic simple cubic cell (c = 0.216) written by `proppack lattice`.
fn cell(dir: &std::path::Path) {
    proppack(dir, &["lattice", "--form", "sc", "--solid-fraction", "0.216", "-o", "cell.vtp"]).expect(0);
}

#[test]
fn a_periodic_cell_against_zick_and_homsy() {
    let dir = temp();
    cell(dir.path());
    let run = proppack(dir.path(), &["permeability", "cell.vtp", "--resolution", "12", "--json", "-q"]).expect(0);
    let json = run.json();
    assert_eq!(json["status"], "converged");
    assert_eq!(json["converged"], true);
    let k = json["k"].as_f64().unwrap();
    let d = 2.0 * (0.216 * 3.0 / (4.0 * std::f64::consts::PI)).cbrt();
    let reference = d * d / (18.0 * 0.216 * 7.442); // Zick & Homsy (1982)
    assert!((k / reference - 1.0).abs() < 0.015, "{k} against {reference}");
    assert!(json["conductivity_md_ft"].is_null(), "a periodic cell has no fracture width");
    assert!((json["darcy"].as_f64().unwrap() / (k * 1e-6 / 9.869_233e-13) - 1.0).abs() < 1e-12);
}

#[test]
fn text_output_and_the_velocity_field() {
    let dir = temp();
    cell(dir.path());
    let run =
        proppack(dir.path(), &["permeability", "cell.vtp", "--resolution", "6", "--field", "flow.vti", "-q"]).expect(0);
    assert!(run.stdout.contains("permeability k_z: "), "{}", run.stdout);
    assert!(run.stdout.contains(" D\n"), "{}", run.stdout);
    assert!(run.stdout.contains("(converged)"), "{}", run.stdout);
    let field = std::fs::read(dir.path().join("flow.vti")).unwrap();
    assert!(field.starts_with(b"<?xml") && field.windows(9).any(|w| w == b"ImageData"));
    assert!(field.windows(21).any(|w| w == b"vtkZLibDataCompressor"), "zlib, the default");
    let args =
        ["permeability", "cell.vtp", "--resolution", "6", "--field", "text.vti", "--vtk-encoding", "ascii", "-q"];
    proppack(dir.path(), &args).expect(0);
    let text = std::fs::read_to_string(dir.path().join("text.vti")).unwrap();
    assert!(text.contains(r#"Name="velocity" NumberOfComponents="3" format="ascii""#), "{text}");
}

#[test]
fn ctrl_c_claims_no_permeability() {
    let dir = temp();
    cell(dir.path());
    let run = proppack(dir.path(), &["permeability", "cell.vtp", "--resolution", "8", "--stop-after", "5", "-q"]);
    let run = run.expect(130);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    assert!(run.stderr.contains("interrupted") && run.stderr.contains("no permeability"), "{}", run.stderr);
}

#[test]
fn ctrl_c_stops_both_runs_of_richardson() {
    // Stopped in the first run: the second stops at its first look, and
    // there is no permeability.
    let dir = temp();
    cell(dir.path());
    let args = ["permeability", "cell.vtp", "--resolution", "8", "--richardson", "--stop-after", "5", "-q"];
    let run = proppack(dir.path(), &args).expect(130);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    assert!(run.stderr.contains("interrupted after") && run.stderr.contains("no permeability"), "{}", run.stderr);
}

#[test]
fn bad_options_are_one_line_errors() {
    let dir = temp();
    cell(dir.path());
    let run = proppack(dir.path(), &["permeability", "cell.vtp", "--resolution", "3"]).expect(2);
    assert_eq!(run.stderr.trim(), "error: resolution 3 is invalid: must be at least 4 nodes per diameter");
    let run = proppack(dir.path(), &["permeability", "cell.vtp", "--max-steps", "50", "-q"]).expect(2);
    assert!(run.stderr.contains("not converged after 50 steps"), "{}", run.stderr);
    assert!(run.stdout.contains("none (step_limit)"), "{}", run.stdout);
}

#[test]
fn a_lattice_too_large_for_the_machine_is_a_one_line_error() {
    // About 6.5e10 nodes (1.2e13 bytes): refused from its plan, before
    // anything of its size is allocated, with the core's message.
    let dir = temp();
    cell(dir.path());
    let args = ["permeability", "cell.vtp", "--resolution", "3000", "--node-limit", "10000000000000", "-q"];
    let run = proppack(dir.path(), &args).expect(2);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    assert_eq!(run.stderr.lines().count(), 1, "{}", run.stderr);
    let line = run.stderr.trim();
    let words: &[&str] = if cfg!(target_os = "linux") {
        // Linux says how much memory is available.
        &[
            "error: the flow lattice needs about ",
            " bytes for about ",
            " fluid nodes (",
            " nodes in its box); ",
            " bytes are available; lower the resolution or take a smaller window",
        ]
    } else {
        &["error: the flow lattice would have ", " that the solver's 32-bit indices can address"]
    };
    for w in words {
        assert!(line.contains(w), "{w:?} missing from {line}");
    }
}

#[test]
fn richardson_gives_both_resolutions_the_extrapolation_and_the_error() {
    let dir = temp();
    cell(dir.path());
    let args = ["permeability", "cell.vtp", "--resolution", "6", "--richardson", "-q"];
    let run = proppack(dir.path(), &[&args[..], &["--json"]].concat()).expect(0);
    let json = run.json();
    let fine = json["k"].as_f64().unwrap();
    let coarse = json["coarse"]["k"].as_f64().unwrap();
    let (r_fine, r_coarse) = (json["resolution"].as_f64().unwrap(), json["coarse"]["resolution"].as_f64().unwrap());
    assert_eq!(json["coarse_resolution"].as_f64(), Some(r_coarse));
    // 2/3 of the resolution, as near as the cell allows (it takes whole nodes).
    assert!((r_coarse / r_fine - 2.0 / 3.0).abs() < 0.1, "{r_fine} {r_coarse}");
    // Richardson for a second-order method, from the two reported runs.
    let ratio = r_fine / r_coarse;
    let k = json["k_extrapolated"].as_f64().unwrap();
    assert!((k - (fine + (fine - coarse) / (ratio * ratio - 1.0))).abs() <= 1e-12 * k, "{k}");
    let error = json["error_estimate"].as_f64().unwrap();
    assert!((error - (fine - k).abs() / k).abs() < 1e-12, "{error}");
    assert!((json["darcy_extrapolated"].as_f64().unwrap() / (k * 1e-6 / 9.869_233e-13) - 1.0).abs() < 1e-12);
    let text = proppack(dir.path(), &args).expect(0).stdout;
    for line in ["permeability k_z: ", "coarse run: k_z ", "extrapolated k_z: ", "error estimate of the fine run: "] {
        assert!(text.contains(line), "{line:?} missing from\n{text}");
    }
    let run = proppack(dir.path(), &["permeability", "cell.vtp", "--resolution", "5", "--richardson"]).expect(2);
    assert!(run.stderr.contains("at least 6 nodes per diameter"), "{}", run.stderr);
}

#[test]
fn buffers_instead_of_the_mirror() {
    // A walled box of simple cubic spheres (d = 1): the window along z, 1 d
    // from the floor and the top, framed by 1 d of free fluid on each side.
    let dir = temp();
    let lattice = ["lattice", "--form", "sc", "--width", "2", "--height", "2", "--length", "5", "-o", "box.vtp"];
    proppack(dir.path(), &lattice).expect(0);
    let base = ["permeability", "box.vtp", "--resolution", "4", "--margin", "1", "--json", "-q"];
    let mirror = proppack(dir.path(), &base).expect(0).json();
    assert_eq!(mirror["sample"], "mirror");
    let run = proppack(dir.path(), &[&base[..], &["--sample", "buffers", "--buffer", "1"]].concat()).expect(0);
    let buffers = run.json();
    assert_eq!(buffers["sample"], "buffers");
    assert_eq!(buffers["window"], mirror["window"]);
    // Mirrored: twice the window's 12 layers; buffered: 12 + 2 * 4.
    assert_eq!(mirror["nodes"][2], 24);
    assert_eq!(buffers["nodes"][2], 20);
    assert!(buffers["k"].as_f64().unwrap() > 0.0);
    let run = proppack(dir.path(), &["permeability", "box.vtp", "--sample", "reservoir"]).expect(2);
    assert!(run.stderr.contains("mirror, buffers"), "{}", run.stderr);
}

/// A slit of gap 1 between plates at x = 0 and x = 1, periodic along y and
/// z (no spheres), written to `dir/slit.vtp`.
fn slit(dir: &std::path::Path) {
    let mut pack = Packing::from_arrays(Fracture::new(1.0, 0.5, 0.5), vec![], vec![]).unwrap();
    pack.periodic = Periodic([false, true, true]);
    proppack_core::io::write(&dir.join("slit.vtp"), &pack).unwrap();
}

/// The keys of a JSON object.
fn keys(json: &serde_json::Value) -> Vec<&str> {
    json.as_object().expect("an object").keys().map(String::as_str).collect()
}

#[test]
fn the_json_has_exactly_the_keys_of_the_result() {
    let dir = temp();
    slit(dir.path());
    let args = ["permeability", "slit.vtp", "--resolution", "6", "--json", "-q"];
    let run = proppack(dir.path(), &args).expect(0);
    assert_eq!(run.stdout.lines().count(), 1, "{}", run.stdout);
    let json = run.json();
    assert_eq!(keys(&json), JSON_KEYS);
    assert_eq!((json["status"].as_str(), json["sample"].as_str()), (Some("converged"), None));
    let run = proppack(dir.path(), &[&args[..], &["--richardson"]].concat()).expect(0);
    let json = run.json();
    let mut expected: Vec<&str> = JSON_KEYS.iter().chain(&RICHARDSON_KEYS).copied().collect();
    expected.sort_unstable();
    assert_eq!(keys(&json), expected);
    assert_eq!(keys(&json["coarse"]), JSON_KEYS);
}
