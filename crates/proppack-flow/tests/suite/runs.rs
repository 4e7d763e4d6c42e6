//! The rules of a run: bitwise the same on any number of threads, closed
//! pores, the choice of tau, interruption and step caps, bad options and
//! lattices too large, units, Richardson extrapolation, the modes that
//! must not grow, and a pack periodic along its height.

use std::ops::ControlFlow;

use proppack_core::analysis::Axis;
use proppack_core::unit_cell;
use proppack_core::{CellOptions, Error, Form, Fracture, Options, Packing, Periodic, Real, Scene, check, simulate};
use proppack_flow::{
    FlowOptions, FlowStatus, Sample, WallTreatment, permeability, permeability_extrapolated, permeability_with,
};

use crate::{cubic_cell, pack_with_nodes_walled_along_z, slit, tight};

#[test]
fn results_are_bitwise_identical_for_any_thread_count() {
    // Each lattice has more than three blocks of the kernel (1,024 nodes), so
    // the threads split the steps and the sums: 2 x 2 x 2 BCC cells (4,080
    // fluid nodes; one cell would be a single block), and a walled pack,
    // whose plane links get values handed over across the threads' blocks.
    let cells = unit_cell(Form::Bcc, &CellOptions { diameter: 1.0, solid_fraction: Some(0.3), cells: [2; 3] }).unwrap();
    let walled = simulate(&Scene::new(3.0, 3.0, 7.0, 1.0), &Options::with_seed(1)).unwrap();
    for pack in [cells, walled] {
        let run = |threads| {
            let options = FlowOptions { resolution: 6.0, threads: Some(threads), ..FlowOptions::default() };
            permeability(&pack, &options).unwrap()
        };
        let (one, three) = (run(1), run(3));
        assert!(one.fluid_nodes > 3 * 1024, "{} fluid nodes", one.fluid_nodes);
        assert_eq!(one.steps, three.steps);
        assert_eq!(one.k.unwrap().to_bits(), three.k.unwrap().to_bits());
    }
}

#[test]
fn closed_pores_have_no_permeability() {
    // Simple cubic spheres of radius 0.75 in a unit cell close every throat
    // (the channels along the axes close at r = sqrt(2)/2) and leave the
    // pores at the cell corners (open up to r = sqrt(3)/2) isolated.
    use proppack_core::point;
    let mut pack = Packing::from_arrays(Fracture::new(1.0, 1.0, 1.0), vec![point(0.5, 0.5, 0.5)], vec![0.75]).unwrap();
    pack.periodic = Periodic::ALL;
    let result = permeability(&pack, &FlowOptions { resolution: 16.0, ..FlowOptions::default() }).unwrap();
    assert_eq!(result.status, FlowStatus::NoPath);
    assert_eq!(result.k, Some(0.0));
    // The pockets are fluid, left out of the run: no flow passes them.
    assert!(result.fluid_nodes == 0 && result.closed_nodes > 0 && result.steps == 0, "{result:?}");
    assert!(result.node_porosity > 0.0);
}

#[test]
fn closed_pockets_beside_the_flow_are_left_out() {
    // The cell of the test above in a box twice as wide, walls at x = 0 and
    // 2, periodic along y and z: closed pockets at the corners of the face
    // x = 0, and an open slit beyond the sphere (1.25 < x < 2) that carries
    // the flow. The pockets are fluid at rest: counted in the lattice's
    // porosity, left out of the run (and of its mass refill).
    use proppack_core::point;
    let mut pack = Packing::from_arrays(Fracture::new(2.0, 1.0, 1.0), vec![point(0.5, 0.5, 0.5)], vec![0.75]).unwrap();
    pack.periodic = Periodic([false, true, true]);
    let options = FlowOptions { resolution: 18.0, tolerance: 1e-10, max_steps: 40_000, ..FlowOptions::default() };
    let result = permeability(&pack, &options).unwrap();
    assert!(result.closed_nodes > 0, "{result:?}");
    assert!(result.converged(), "{:?} after {} steps", result.status, result.steps);
    let lattice = result.nodes.iter().product::<usize>() as f64;
    let fluid = (result.fluid_nodes + result.closed_nodes) as f64;
    assert!((result.node_porosity - fluid / lattice).abs() < 1e-15);
}

#[test]
fn tau_is_chosen_from_the_geometry_unless_given() {
    use proppack_flow::{AUTO_TAU_RANGE, auto_tau};
    let [low, high] = AUTO_TAU_RANGE;
    // The rule: the viscosity where the viscous time k / (porosity nu) and
    // the pressure's porosity nu L^2 / (pi^2 cs^2 k) meet, times 4, clamped.
    let cs = (1.0f64 / 3.0).sqrt();
    let k_for = |tau: f64, porosity: f64, longest: f64| {
        (tau - 0.5) / 3.0 * porosity * longest / (4.0 * std::f64::consts::PI * cs)
    };
    assert_eq!(auto_tau(k_for(1.0, 0.4, 100.0), 0.4, 100.0), 1.0);
    assert_eq!(auto_tau(k_for(1.2, 0.4, 100.0), 0.4, 200.0), 0.85, "twice as long: half the viscosity");
    assert_eq!(auto_tau(1e3, 0.4, 10.0), high);
    assert_eq!(auto_tau(1e-3, 0.4, 1e3), low);
    assert_eq!(auto_tau(1.0, 0.0, 10.0), high, "no porosity: any tau, the run has no path");
    // A single periodic cell gets the top of the range, a pack sampled over
    // many grains the bottom; fewer steps, the same k.
    let cell =
        unit_cell(Form::Cubic, &CellOptions { diameter: 1.0, solid_fraction: Some(0.216), cells: [1; 3] }).unwrap();
    assert_eq!(permeability(&cell, &FlowOptions { resolution: 8.0, ..FlowOptions::default() }).unwrap().tau, high);
    let pack = pack_with_nodes_walled_along_z();
    let options = FlowOptions { resolution: 4.0, ..FlowOptions::default() };
    let chosen = permeability(&pack, &options).unwrap();
    let fixed = permeability(&pack, &FlowOptions { tau: Some(1.0), ..options }).unwrap();
    assert_eq!((chosen.tau, fixed.tau), (low, 1.0));
    assert!(chosen.steps < fixed.steps, "{} steps against {}", chosen.steps, fixed.steps);
    let change = chosen.k.unwrap() / fixed.k.unwrap() - 1.0;
    assert!(change.abs() < 1e-4, "k moved by {change:e}");
}

#[test]
fn an_interrupted_run_claims_no_permeability() {
    let pack = cubic_cell("sc", 0.216);
    let result =
        permeability_with(
            &pack,
            &FlowOptions { resolution: 8.0, ..FlowOptions::default() },
            |_| ControlFlow::Break(()),
        )
        .unwrap();
    assert_eq!(result.status, FlowStatus::Interrupted);
    assert!(!result.converged() && result.k.is_none() && result.darcy().is_none());
    let capped =
        permeability(&pack, &FlowOptions { resolution: 8.0, max_steps: 60, ..FlowOptions::default() }).unwrap();
    assert_eq!(capped.status, FlowStatus::StepLimit);
    assert_eq!(capped.steps, 60);
    assert!(capped.k.is_none() && capped.k_last > 0.0);
}

#[test]
fn bad_options_are_refused_with_the_value_and_the_limit() {
    let pack = cubic_cell("sc", 0.216);
    let err = |options: FlowOptions| permeability(&pack, &options).unwrap_err().to_string();
    assert_eq!(
        err(FlowOptions { resolution: 3.0, ..FlowOptions::default() }),
        "resolution 3 is invalid: must be at least 4 nodes per diameter"
    );
    assert!(err(FlowOptions { resolution: f64::NAN, ..FlowOptions::default() }).contains("NaN"));
    assert!(err(FlowOptions { tau: Some(0.5), ..FlowOptions::default() }).contains("tau 0.5"));
    let mut open = Packing::from_arrays(Fracture::new(1.0, 1.0, 1.0), vec![], vec![]).unwrap();
    open.periodic = Periodic::ALL;
    let unbounded = permeability(&open, &FlowOptions::default()).unwrap_err().to_string();
    assert!(unbounded.contains("permeability is unbounded"), "{unbounded}");
    let big = err(FlowOptions { resolution: 12.0, node_limit: 1000, ..FlowOptions::default() });
    assert!(big.contains("4096 nodes") && big.contains("limit of 1000"), "{big}");
}

#[test]
fn a_lattice_beyond_memory_or_indices_is_an_error_not_an_abort() {
    // About 5e11 nodes, 1e14 bytes: refused from its plan, before anything
    // of its size is allocated (the run would abort or take hours).
    let pack = simulate(&Scene::new(3.0, 3.0, 6.0, 1.0), &Options::with_seed(1)).unwrap();
    let options = FlowOptions { resolution: 3000.0, node_limit: usize::MAX, ..FlowOptions::default() };
    let error = permeability(&pack, &options).unwrap_err();
    if cfg!(target_os = "linux") {
        // Linux says how much memory is available.
        let Error::FlowOutOfMemory { nodes, fluid_nodes, bytes, available: Some(available) } = error else {
            panic!("{error:?}")
        };
        assert!(nodes > 500_000_000_000 && fluid_nodes > nodes / 3 && bytes > available as f64, "{error:?}");
        assert!(error.to_string().contains("bytes are available"), "{error}");
    } else {
        assert!(matches!(error, Error::LatticeIndexLimit { .. }), "{error:?}");
    }
}

#[test]
fn absurd_resolutions_are_errors_not_overflows() {
    // Node counts beyond usize along one axis, mirrored or framed by buffers.
    let pack = simulate(&Scene::new(3.0, 3.0, 6.0, 1.0), &Options::with_seed(1)).unwrap();
    for resolution in [1e18, 1e19, 1e25] {
        for sample in Sample::ALL {
            let options = FlowOptions { resolution, sample, node_limit: usize::MAX, ..FlowOptions::default() };
            assert!(permeability(&pack, &options).is_err(), "{resolution} {sample:?}");
        }
    }
}

#[test]
fn units_of_the_result() {
    // k in the pack's unit squared; darcy and conductivity from it.
    let mut pack = slit(1.0, 0.25);
    pack.unit = proppack_core::LengthUnit::Millimetre;
    let result = permeability(&pack, &tight(8.0, WallTreatment::Halfway, 1.0)).unwrap();
    let k = result.k.unwrap();
    assert!((result.k_m2().unwrap() / (k * 1e-6) - 1.0).abs() < 1e-12);
    assert!((result.darcy().unwrap() / (k * 1e-6 / 9.869_233e-13) - 1.0).abs() < 1e-12);
    // k w with w = 1 mm, in mD.ft (1 mD.ft = 9.869233e-16 m^2 * 0.3048 m).
    let md_ft = k * 1e-6 * 1e-3 / (9.869_233e-16 * 0.3048);
    assert!((result.conductivity_md_ft().unwrap() / md_ft - 1.0).abs() < 1e-12);
}

#[test]
fn richardson_estimate_from_two_resolutions() {
    // A slit with halfway walls on the node boundaries at both resolutions
    // (16 and 11 nodes across a gap of 1, in a box of side 1) has k = w^2/12
    // + dx^2/24 exactly: an error of pure second order, which the
    // extrapolation removes, so it lands on w^2/12, and the error estimate is
    // the fine run's distance to it. (Interpolated walls make the slit's
    // nodal velocities exact, and what is left, the node mean's offset,
    // changes with where the nodes fall: no clean order. On sphere arrays the
    // error also oscillates with the resolution, and the estimate is only an
    // indication: BENCHMARKS.md.)
    let options = FlowOptions { resolution: 16.0, tolerance: 1e-12, ..tight(16.0, WallTreatment::Halfway, 1.0) };
    let e = permeability_extrapolated(&slit(1.0, 1.0), &options).unwrap();
    let (fine, k) = (e.fine.k.unwrap(), e.k.unwrap());
    let exact = 1.0 / 12.0;
    assert_eq!((e.fine.nodes[0], e.coarse.nodes[0]), (16, 11));
    assert!((fine / (exact + 1.0 / (24.0 * 256.0)) - 1.0).abs() < 1e-9, "fine {fine}");
    assert!((k / exact - 1.0).abs() < 1e-9, "fine {fine}, extrapolated {k}");
    assert!((e.relative_error.unwrap() - (fine - k).abs() / k).abs() < 1e-15);
    let low = permeability_extrapolated(&slit(1.0, 0.7), &FlowOptions { resolution: 5.0, ..FlowOptions::default() });
    assert!(low.unwrap_err().to_string().contains("at least 6 nodes per diameter"));
}

#[test]
#[ignore = "twice 160,000 steps of 584 fluid nodes: 20 s in release; run in release (scripts/test.sh does)"]
fn nodes_with_many_wall_links_do_not_grow_a_mode() {
    // At 4 nodes per d this pack has nodes with 12 of their 18 links in
    // walls. With the linear rule of Bouzidi et al. on the links without a
    // fluid node behind, a mode on them grew by e every ~10,000 steps: k
    // drifted from 1.0856e-3 (converged at the default tolerance, 700 steps)
    // to 1.0913e-3 at 100,000 steps and the run failed as unstable at step
    // 152,150 (Mach 0.35), at tau = 1. Those links bounce back now; held
    // past convergence the run stays where it converged, at tau = 1 and at
    // the tau the solver picks for this pack (0.6).
    let pack = pack_with_nodes_walled_along_z();
    for tau in [Some(1.0), None] {
        let options = FlowOptions { resolution: 4.0, tau, ..FlowOptions::default() };
        let converged = permeability(&pack, &options).unwrap();
        assert!(converged.converged());
        let held = permeability(&pack, &FlowOptions { tolerance: 1e-300, max_steps: 160_000, ..options }).unwrap();
        // A bitwise-steady state would stop it early as converged, which passes too.
        assert!(held.steps == 160_000 || held.converged(), "{tau:?}: {:?} at step {}", held.status, held.steps);
        let drift = held.k_last / converged.k.unwrap() - 1.0;
        assert!(drift.abs() < 1e-4, "{tau:?}: k moved by {drift:e} after convergence");
    }
}

#[test]
#[ignore = "6000 steps of 3216 nodes: 2.5 s in release, a minute in debug; run in release (scripts/test.sh does)"]
fn walls_almost_on_a_node_do_not_grow_a_mode() {
    // A fracture two grains wide at 6 nodes per d has crevices where a node
    // sits almost on the wall (q = 0.004) in several directions. The central
    // interpolation's weights there (1, kappa, -kappa with kappa = 0.985) fed
    // a mode that grew until the run blew up: on this short window at
    // tau = 2, at step 3700 (Mach 0.31; at tau = 1 at step 12,400). Links
    // below q = 0.02 now bounce back; the run stays at Mach 1.7e-4 for 30,000
    // steps. A step cap of 6000 and a tolerance no run meets: the mode has
    // room to grow.
    let pack = simulate(&Scene::new(2.0, 8.0, 14.0, 1.0), &Options::with_seed(1)).unwrap();
    check(&pack).unwrap();
    let options = FlowOptions {
        resolution: 6.0,
        tau: Some(2.0),
        window: Some([8.5, 9.7]),
        tolerance: 1e-300,
        max_steps: 6000,
        ..FlowOptions::default()
    };
    let result = permeability(&pack, &options).unwrap();
    assert_eq!(result.status, FlowStatus::StepLimit);
    assert_eq!(result.steps, 6000);
    assert!(result.mach < 1e-3, "Mach {}", result.mach);
    assert!(result.k_last > 0.0);
}

#[test]
fn the_flow_is_measured_over_two_steps_so_a_swinging_node_does_not_bias_k() {
    // Measured on one step, k changed by 20 % from the converged step S to
    // S + 1 here (and was 9 % below the two-step mean): found by comparing
    // with lbmpy on the same voxels (benches/flow_compare.py).
    let pack = pack_with_nodes_walled_along_z();
    for walls in [WallTreatment::Halfway, WallTreatment::Interpolated] {
        let options = FlowOptions { resolution: 4.0, walls, ..FlowOptions::default() };
        let at_s = permeability(&pack, &options).unwrap();
        assert!(at_s.converged(), "{walls:?}: {:?}", at_s.status);
        let next =
            permeability(&pack, &FlowOptions { tolerance: 1e-300, max_steps: at_s.steps + 1, ..options.clone() })
                .unwrap();
        let change = next.k_last / at_s.k.unwrap() - 1.0;
        assert!(change.abs() < 1e-4, "{walls:?}: k(S + 1) / k(S) - 1 = {change:e}");
        // The velocity field is averaged over two steps too: one step later
        // it is the same field, while one step alone flips the swinging nodes.
        let fields = [at_s.steps, at_s.steps + 1].map(|max_steps| {
            let run = FlowOptions { keep_velocity: true, tolerance: 1e-300, max_steps, ..options.clone() };
            permeability(&pack, &run).unwrap().velocity.unwrap().velocity
        });
        let largest = fields[0].iter().map(|u| u[2].abs()).fold(0.0, f64::max);
        let moved = fields[0].iter().zip(&fields[1]).map(|(a, b)| (a[2] - b[2]).abs()).fold(0.0, f64::max);
        assert!(moved < 1e-3 * largest, "{walls:?}: the field moved by {moved} of {largest} in one step");
    }
}

#[test]
fn a_pack_periodic_along_y_is_periodic_along_y_in_the_lattice() {
    // (Issue 15.) A coarse run along y: the lattice spans the whole periodic height (no
    // mirrored window, no walls at y = 0 and y = H).
    let p = simulate(&Scene::new(2.5, 3.0, 3.0, 1.0).with_periodic(Periodic::Y), &Options::with_seed(1)).unwrap();
    check(&p).unwrap();
    let options =
        FlowOptions { axis: Axis::Y, resolution: 4.0, margin: 0.5, max_steps: 2000, ..FlowOptions::default() };
    let result = permeability(&p, &options).unwrap();
    assert_eq!(result.window[1], [0.0, 3.0]);
    assert!((result.nodes[1] as Real * result.spacing - 3.0).abs() < 1e-12, "{:?}", result.nodes);
    assert!(result.k_last > 0.0);
    // The walled reading of the same spheres mirrors a window along y.
    let mut walled = p.clone();
    walled.periodic = Periodic::NONE;
    let result = permeability(&walled, &options).unwrap();
    assert!(result.window[1][0] > 0.0 && result.window[1][1] < 3.0, "{:?}", result.window);
}

#[test]
fn progress_expects_the_step_of_convergence_from_the_residual_trend() {
    // The touching-free SC cell converges smoothly: late in the run the
    // expected step is near the one it stops at, and it never leaves the
    // range [step, cap].
    let pack = cubic_cell("sc", 0.216);
    let options = FlowOptions { resolution: 8.0, tolerance: 1e-8, ..FlowOptions::default() };
    let mut seen = Vec::new();
    let result = proppack_flow::permeability_with(&pack, &options, |p| {
        seen.push((p.step, p.expected_steps));
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    assert!(result.converged(), "{:?}", result.status);
    let estimates: Vec<(usize, usize)> = seen.iter().filter_map(|&(s, e)| Some((s, e?))).collect();
    assert!(!estimates.is_empty(), "no estimate in {} looks", seen.len());
    assert!(estimates.iter().all(|&(s, e)| s <= e && e <= options.max_steps), "{estimates:?}");
    let late = estimates.iter().filter(|&&(s, _)| 2 * s >= result.steps);
    for &(s, e) in late {
        let error = (e as f64 / result.steps as f64 - 1.0).abs();
        assert!(error < 0.25, "at step {s}: expected {e}, converged at {}", result.steps);
    }
}
