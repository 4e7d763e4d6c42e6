//! Plane Poiseuille flow in a slit: the closed form every wall rule must
//! meet, with plates on and off the nodes, along and across the flow.

use proppack_core::analysis::Axis;
use proppack_core::{Fracture, Packing, Periodic};
use proppack_flow::{FlowOptions, FlowResult, FlowStatus, Sample, WallTreatment, permeability};

use crate::{cubic_cell, pack_with_nodes_walled_along_z, slit, slit_walled_along_the_flow, tight};

/// The positions across the slit (x) of the nodes of a result's field.
fn node_positions(result: &FlowResult) -> Vec<f64> {
    let field = result.velocity.as_ref().unwrap();
    (0..field.dims[0]).map(|i| field.origin[0] + (i as f64 + 0.5) * field.spacing).collect()
}

/// Largest deviation of the nodal profile `u(x_i)` across the slit from the
/// parabola `x (w - x)`, relative to its peak, after the best-fitting scale.
fn profile_error(result: &FlowResult, w: f64) -> f64 {
    let field = result.velocity.as_ref().unwrap();
    let u: Vec<f64> = (0..field.dims[0]).map(|i| field.velocity[i][result.axis.index()]).collect();
    let exact: Vec<f64> = node_positions(result).iter().map(|x| x * (w - x)).collect();
    let scale = exact.iter().zip(&u).map(|(e, u)| e * u).sum::<f64>() / u.iter().map(|u| u * u).sum::<f64>();
    let peak = exact.iter().copied().fold(0.0, f64::max);
    u.iter().zip(&exact).map(|(u, e)| (u * scale - e).abs() / peak).fold(0.0, f64::max)
}

#[test]
fn slit_halfway_is_exact_for_every_tau() {
    // TRT with Lambda = 3/16 puts the halfway wall exactly between nodes at
    // every tau, so the nodal velocities are the exact parabola (Ginzburg,
    // Verhaeghe & d'Humieres 2008). The mean over the nodes is the midpoint
    // rule of that parabola: k = w^2/12 + dx^2/24 exactly, which tends to
    // w^2/12 as dx^2 (0.8 % at 8 nodes across).
    for tau in [0.55, 0.8, 1.0, 1.5, 2.0] {
        let mut options = tight(8.0, WallTreatment::Halfway, tau);
        options.keep_velocity = true;
        let result = permeability(&slit(1.0, 0.25), &options).unwrap();
        assert_eq!(result.status, FlowStatus::Converged, "tau {tau}");
        assert_eq!(result.nodes[0], 8);
        let dx = result.spacing;
        let k = result.k.unwrap();
        let exact = 1.0 / 12.0 + dx * dx / 24.0;
        assert!((k / exact - 1.0).abs() < 1e-9, "tau {tau}: k = {k}, relative error {:e}", k / exact - 1.0);
        let shape = profile_error(&result, 1.0);
        assert!(shape < 1e-9, "tau {tau}: profile off the parabola by {shape:e}");
    }
}

#[test]
fn slit_along_y_with_interpolated_walls_halfway_between_nodes() {
    // Walls exactly halfway (q = 1/2): the interpolated rule is bounce-back.
    let mut options = tight(6.0, WallTreatment::Interpolated, 1.0);
    options.axis = Axis::Y;
    let result = permeability(&slit(1.0, 0.5), &options).unwrap();
    let dx = result.spacing;
    let exact = 1.0 / 12.0 + dx * dx / 24.0;
    assert!((result.k.unwrap() / exact - 1.0).abs() < 1e-9, "{:?}", result.k);
}

#[test]
fn slit_with_plates_off_the_nodes_is_exact() {
    // A gap of 8 + f spacings: the nodes are centred in it, both plates at a
    // fraction q = (1 + f) / 2 of their links, and the plane-wall rule is
    // exact for the parabola at every tau: the nodal velocities are the
    // exact profile, and k is the node mean of it, `(dx / w) sum x (w - x) / 2`
    // (which tends to w^2/12 as dx^2). The central linear rule was 0.6-2.8 %
    // off here; halfway bounce-back, which sees a gap of whole nodes, is off
    // by 1-16 %.
    for f in [0.1, 0.3, 0.5, 0.7, 0.9, 0.99] {
        let resolution = 8.0 + f;
        let dx = 1.0 / resolution;
        for tau in [0.55, 1.0, 2.0] {
            let mut options = tight(resolution, WallTreatment::Interpolated, tau);
            options.keep_velocity = true;
            let result = permeability(&slit(1.0, 2.0 * dx), &options).unwrap();
            assert_eq!(result.status, FlowStatus::Converged, "f {f}, tau {tau}");
            let x = node_positions(&result);
            assert_eq!(x.len(), 8);
            assert!((x[0] - 0.5 * (1.0 + f) * dx).abs() < 1e-12 && (1.0 - x[7] - x[0]).abs() < 1e-12, "{x:?}");
            let exact = dx * x.iter().map(|x| x * (1.0 - x)).sum::<f64>() / 2.0;
            let k = result.k.unwrap();
            assert!((k / exact - 1.0).abs() < 1e-9, "f {f}, tau {tau}: k = {k}, relative error {:e}", k / exact - 1.0);
            let shape = profile_error(&result, 1.0);
            assert!(shape < 1e-9, "f {f}, tau {tau}: profile off the parabola by {shape:e}");
        }
        let halfway = permeability(&slit(1.0, 2.0 * dx), &tight(resolution, WallTreatment::Halfway, 1.0)).unwrap();
        let reference = 1.0 / 12.0;
        assert!((halfway.k.unwrap() / reference - 1.0).abs() > 3e-3, "f {f}: halfway {:?}", halfway.k);
    }
    // A gap meant to be whole that rounding puts a hair below it (0.1 /
    // (0.1 / 11) = 10.999999999999998) holds 11 nodes with the plates
    // halfway, and is exact too.
    let gap = 0.1;
    let mut options = tight(11.0, WallTreatment::Interpolated, 1.0);
    options.keep_velocity = true;
    let result = permeability(&slit(gap, 2.0 * gap / 11.0), &options).unwrap();
    assert_eq!(result.nodes[0], 11);
    let x = node_positions(&result);
    assert!((x[0] - 0.5 * result.spacing).abs() < 1e-15, "{x:?}");
    let exact = result.spacing * x.iter().map(|x| x * (gap - x)).sum::<f64>() / (2.0 * gap);
    assert!((result.k.unwrap() / exact - 1.0).abs() < 1e-9, "k = {:?}, exact {exact}", result.k);
}

#[test]
fn interpolated_walls_do_not_depend_on_tau() {
    // CLI with TRT at a fixed magic parameter: the steady state is the same
    // for every tau (to the convergence tolerance).
    let pack = cubic_cell("sc", 0.216);
    let k = |tau| {
        permeability(&pack, &FlowOptions { resolution: 8.0, tau: Some(tau), ..FlowOptions::default() })
            .unwrap()
            .k
            .unwrap()
    };
    let (a, b) = (k(0.6), k(1.2));
    assert!((a / b - 1.0).abs() < 1e-4, "{a} {b}");
}

#[test]
#[ignore = "three runs of 5,500 nodes to 1e-7: 3 s in release, minutes in debug; run in release (scripts/test.sh does)"]
fn interpolated_walls_do_not_depend_on_tau_in_a_random_pack() {
    // A coarse random pack has gaps one node wide, whose links have no fluid
    // node behind for the central interpolation. They bounce back; the
    // linear rule of Bouzidi et al. used there before moved k by -2.4 % at
    // tau = 0.6 and +2.4 % at 1.5 against tau = 1 on this pack.
    let pack = pack_with_nodes_walled_along_z();
    let k = |tau| {
        let options = FlowOptions { resolution: 8.0, tau: Some(tau), tolerance: 1e-7, ..FlowOptions::default() };
        permeability(&pack, &options).unwrap().k.unwrap()
    };
    let at_one = k(1.0);
    for tau in [0.6, 1.5] {
        let change = k(tau) / at_one - 1.0;
        assert!(change.abs() < 1e-5, "tau {tau}: k / k(tau = 1) - 1 = {change:e}");
    }
}

#[test]
fn sample_kinds_by_name() {
    for sample in Sample::ALL {
        assert_eq!(Sample::from_name(sample.name()), Some(sample));
    }
    assert_eq!(Sample::from_name("buffers"), Some(Sample::Buffers));
    assert_eq!(Sample::from_name("reservoir"), None);
    assert_eq!(FlowOptions::default().sample, Sample::Mirror);
}

#[test]
fn slit_with_buffers_along_the_flow_is_still_plane_poiseuille() {
    // Buffers of free fluid before and after the window are more slit: the
    // flow is uniform along z, there is no pressure drop, and k is the
    // node average of the parabola, w^2/12 + dx^2/24, as without buffers.
    let pack = slit_walled_along_the_flow();
    for sample in Sample::ALL {
        let options = FlowOptions { sample, ..tight(8.0, WallTreatment::Halfway, 1.0) };
        let result = permeability(&pack, &options).unwrap();
        assert_eq!(result.status, FlowStatus::Converged, "{sample:?}");
        assert_eq!(result.sample, Some(sample));
        let dx = result.spacing;
        let exact = 1.0 / 12.0 + dx * dx / 24.0;
        let k = result.k.unwrap();
        assert!((k / exact - 1.0).abs() < 1e-9, "{sample:?}: k = {k}, relative error {:e}", k / exact - 1.0);
        assert_eq!(result.window[2], [0.0, 2.0], "{sample:?}");
        // 16 window layers, mirrored (32) or with 2 gaps of buffer on each side (16 + 2 * 16).
        let along = if sample == Sample::Mirror { 32 } else { 48 };
        assert_eq!(result.nodes, [8, 2, along], "{sample:?}");
    }
    // Interpolated walls with a gap of 8.3 spacings: 8 nodes centred in it,
    // the first 0.65 dx from the face; both samples give the node mean of
    // the exact parabola over the true gap.
    let mut pack = Packing::from_arrays(Fracture::new(1.0, 2.0 / 8.3, 2.0), vec![], vec![]).unwrap();
    pack.periodic = Periodic([false, true, false]);
    for sample in Sample::ALL {
        let options = FlowOptions { sample, ..tight(8.3, WallTreatment::Interpolated, 1.0) };
        let result = permeability(&pack, &options).unwrap();
        let dx = result.spacing;
        assert!((dx - 1.0 / 8.3).abs() < 1e-15 && result.nodes[0] == 8, "{sample:?}: {dx} {:?}", result.nodes);
        let exact: f64 = (0..8).map(|i| (0.65 + f64::from(i)) * dx).map(|x| x * (1.0 - x) / 2.0).sum::<f64>() * dx;
        let k = result.k.unwrap();
        assert!((k / exact - 1.0).abs() < 1e-9, "{sample:?}: k = {k}, relative error {:e}", k / exact - 1.0);
    }
}
