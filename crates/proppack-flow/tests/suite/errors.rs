//! The error estimate every converged result of a pack carries, and where
//! it comes from.

use proppack_flow::{
    CONVERGENCE_RATE_COEFFICIENT, ErrorBasis, ErrorEstimate, FlowOptions, HALFWAY_ERROR_FLOOR, WallTreatment,
    permeability, permeability_extrapolated,
};

use super::{cubic_cell, pack_with_nodes_walled_along_z, slit};

#[test]
fn a_single_run_estimates_its_error_from_the_convergence_rate() {
    let pack = cubic_cell("sc", 0.216);
    for walls in [WallTreatment::Interpolated, WallTreatment::Halfway] {
        let result = permeability(&pack, &FlowOptions { resolution: 8.0, walls, ..FlowOptions::default() }).unwrap();
        let e = result.error.expect("a converged pack has an estimate");
        assert_eq!(e.basis, ErrorBasis::ConvergenceRate);
        let floor = if walls == WallTreatment::Halfway { HALFWAY_ERROR_FLOOR } else { 0.0 };
        let rate = CONVERGENCE_RATE_COEFFICIENT / (result.resolution * result.resolution);
        assert!((e.relative - (rate + floor)).abs() < 1e-15, "{walls:?}: {e:?}");
        assert_eq!(e, ErrorEstimate::from_resolution(result.resolution, walls));
        let json: serde_json::Value = serde_json::from_str(&result.to_json()).unwrap();
        assert_eq!(
            (json["error_estimate"].as_f64(), json["error_basis"].as_str()),
            (Some(e.relative), Some("convergence_rate"))
        );
    }
}

#[test]
fn richardson_estimates_the_fine_runs_error_from_the_coarser_run() {
    let e =
        permeability_extrapolated(&cubic_cell("sc", 0.216), &FlowOptions { resolution: 9.0, ..FlowOptions::default() })
            .unwrap();
    let error = e.fine.error.unwrap();
    assert_eq!((error.basis, Some(error.relative)), (ErrorBasis::CoarserRun, e.relative_error));
    // The coarse run keeps its own estimate, from the rate.
    assert_eq!(e.coarse.error.unwrap().basis, ErrorBasis::ConvergenceRate);
}

#[test]
fn no_estimate_without_spheres_or_without_a_permeability() {
    let plates = permeability(&slit(1.0, 0.25), &FlowOptions { resolution: 8.0, ..FlowOptions::default() }).unwrap();
    assert!(plates.converged() && plates.error.is_none());
    let stopped = FlowOptions { resolution: 8.0, max_steps: 50, tolerance: 1e-13, ..FlowOptions::default() };
    let unconverged = permeability(&cubic_cell("sc", 0.216), &stopped).unwrap();
    assert!(!unconverged.converged() && unconverged.error.is_none());
}

#[test]
#[ignore = "a 3 x 3 x 6 d pack at 8 and 16 nodes per d: 10 s in release, minutes in debug; run in release (scripts/test.sh does)"]
fn the_rate_estimate_covers_the_error_of_a_random_pack() {
    // The estimate is the envelope of measured errors: at 8 nodes per d it
    // must cover the distance to the run at 16 plus that run's own estimate.
    let pack = pack_with_nodes_walled_along_z();
    let run = |resolution| permeability(&pack, &FlowOptions { resolution, ..FlowOptions::default() }).unwrap();
    let (coarse, fine) = (run(8.0), run(16.0));
    let gap = (coarse.k.unwrap() / fine.k.unwrap() - 1.0).abs();
    let (e8, e16) = (coarse.error.unwrap().relative, fine.error.unwrap().relative);
    assert!(
        gap <= e8 + e16,
        "k at 8 is {:.2} % from k at 16; estimates {:.2} % and {:.2} %",
        100.0 * gap,
        100.0 * e8,
        100.0 * e16
    );
}
