//! Sphere arrays: cubic cells against the literature, buffered windows
//! against periodic cells, spheres that overlap or cut the faces.

use proppack_core::analysis::{Axis, porosity};
use proppack_core::{CellOptions, Form, Fracture, Packing, Periodic, unit_cell};
use proppack_flow::{FlowOptions, FlowStatus, Sample, WallTreatment, permeability};

use crate::{cubic_cell, slit_walled_along_the_flow};

/// `k / k_ref - 1` for a cubic cell against the dimensionless drag `K` of
/// the literature, `k = d^2 / (18 c K)`.
fn drag_error(form: &str, c: f64, drag: f64, resolution: f64, walls: WallTreatment) -> f64 {
    let pack = cubic_cell(form, c);
    let d = 2.0 * pack.radii[0];
    let result = permeability(&pack, &FlowOptions { resolution, walls, ..FlowOptions::default() }).unwrap();
    assert!(result.converged());
    result.k.unwrap() / (d * d / (18.0 * c * drag)) - 1.0
}

#[test]
fn simple_cubic_against_zick_and_homsy() {
    // Zick & Homsy (1982), J. Fluid Mech. 115, Table 2. Measured errors
    // (interpolated): c = 0.216 at 12 nodes per d -1.0 %, at 8 +7.1 %;
    // touching spheres (c = 0.5236) at 8 nodes +1.7 %.
    let e = drag_error("sc", 0.216, 7.442, 12.0, WallTreatment::Interpolated);
    assert!(e.abs() < 0.015, "c 0.216, 12 nodes: {e}");
    let e = drag_error("sc", Form::Cubic.close_packing(), 42.1, 8.0, WallTreatment::Interpolated);
    assert!(e.abs() < 0.03, "touching, 8 nodes: {e}");
}

#[test]
fn the_touching_simple_cubic_cell_under_every_wall_rule() {
    // Zick & Homsy (1982): K = 42.1 at c = pi/6. The contact points make the
    // error swing with the resolution (where the nodes fall against them);
    // measured, interpolated: +1.7, -0.6, -2.5, +0.1 % at 8, 12, 16, 24
    // nodes per d; halfway: -0.5, -4.5, -9.6, +0.9 %.
    let c = Form::Cubic.close_packing();
    let mut worst = [0.0_f64; 2];
    for resolution in [8.0, 12.0, 16.0, 24.0] {
        for (rule, walls) in [WallTreatment::Interpolated, WallTreatment::Halfway].into_iter().enumerate() {
            let e = drag_error("sc", c, 42.1, resolution, walls);
            worst[rule] = worst[rule].max(e.abs());
        }
    }
    assert!(worst[0] < 0.03, "interpolated: {:.2} % at worst", 100.0 * worst[0]);
    assert!(worst[1] < 0.11, "halfway: {:.2} % at worst", 100.0 * worst[1]);
    assert!(worst[1] > 2.0 * worst[0], "halfway {worst:?}");
}

#[test]
fn body_centred_cubic_against_sangani_and_acrivos() {
    // Sangani & Acrivos (1982), Int. J. Multiphase Flow 8: c = 0.125, K = 4.446.
    // Measured: -1.6 % at 8 nodes per d (halfway bounce-back -10 %).
    let e = drag_error("bcc", 0.125, 4.446, 8.0, WallTreatment::Interpolated);
    assert!(e.abs() < 0.025, "{e}");
    let halfway = drag_error("bcc", 0.125, 4.446, 8.0, WallTreatment::Halfway);
    assert!(halfway.abs() > 2.0 * e.abs(), "halfway {halfway}, interpolated {e}");
}

#[test]
fn a_touching_bcc_cell_converges_at_a_tight_tolerance() {
    // Its interpolated walls leak mass; before the solver put it back the
    // mean density fell at a steady rate, the mean flow crept by 3.8e-6 per
    // 50 steps and a tolerance of 1e-6 was never met (20,000 steps).
    let pack = unit_cell(Form::Bcc, &CellOptions { diameter: 1.0, solid_fraction: None, cells: [1; 3] }).unwrap();
    let options = FlowOptions { resolution: 12.0, tolerance: 1e-8, max_steps: 20_000, ..FlowOptions::default() };
    let result = permeability(&pack, &options).unwrap();
    assert!(result.converged(), "{:?} after {} steps", result.status, result.steps);
}

/// Simple cubic spheres at solid fraction `c` on a unit lattice, `cells`
/// layers high, periodic along x and y and walled along z.
fn cubic_column(c: f64, cells: usize) -> Packing {
    use proppack_core::point;
    let r = (3.0 * c / (4.0 * std::f64::consts::PI)).cbrt();
    let centers = (0..cells).map(|k| point(0.5, 0.5, k as f64 + 0.5)).collect();
    let mut pack = Packing::from_arrays(Fracture::new(1.0, 1.0, cells as f64), centers, vec![r; cells]).unwrap();
    pack.periodic = Periodic([true, true, false]);
    pack
}

#[test]
fn buffered_window_of_a_cubic_array_against_the_periodic_cell() {
    // A window of whole cells (faces on the gap planes z = 1 and z = 5) of a
    // simple cubic column. Mirrored, it is the periodic array again: the
    // same k as the unit cell. With buffers of free fluid (no walls across:
    // the buffer offers no resistance) the window is driven by the body
    // force plus the pressure drop across it; only that correction gives
    // the array's k (without it the window would be credited with the force
    // on the buffers' fluid too). What remains is the entrance and exit of
    // the flow at the faces; measured: -1.5 % at 8 nodes per d.
    let c = 0.216;
    let resolution = 8.0;
    let options = FlowOptions { resolution, window: Some([1.0, 5.0]), ..FlowOptions::default() };
    let cell = permeability(&cubic_cell("sc", c), &options).unwrap().k.unwrap();
    let column = cubic_column(c, 6);
    let mirrored = permeability(&column, &options).unwrap();
    assert_eq!(mirrored.spacing, 1.0 / mirrored.nodes[0] as f64);
    assert!((mirrored.k.unwrap() / cell - 1.0).abs() < 1e-5, "mirrored {:?}, cell {cell}", mirrored.k);
    let buffered = permeability(&column, &FlowOptions { sample: Sample::Buffers, ..options }).unwrap();
    assert_eq!(buffered.status, FlowStatus::Converged);
    assert_eq!(buffered.window[2], [1.0, 5.0]);
    let e = buffered.k.unwrap() / cell - 1.0;
    eprintln!("buffered window vs cell: {e:+.4}");
    assert!(e.abs() < 0.03, "buffered {:?}, cell {cell}: {e:+.4}", buffered.k);
}

#[test]
fn a_buffer_must_be_positive() {
    let pack = slit_walled_along_the_flow();
    let err = permeability(&pack, &FlowOptions { sample: Sample::Buffers, buffer: 0.0, ..FlowOptions::default() })
        .unwrap_err()
        .to_string();
    assert_eq!(err, "buffer 0 is invalid: must be greater than 0");
}

/// The volume of a cap of height `h` of a sphere of radius `r`.
fn cap_volume(r: f64, h: f64) -> f64 {
    std::f64::consts::PI * h * h * (3.0 * r - h) / 3.0
}

#[test]
fn the_fluid_volume_of_spheres_embedded_in_the_faces_converges_to_the_exact_one() {
    // A unit box walled along x, periodic along y and z, with a sphere of
    // radius r centred on the face x = 0 (half of it in the rock) and one
    // centred r/2 inside the face x = 1 (a cap of height r/2 in the rock).
    // The box is a whole number of spacings wide, so the nodes' cells tile
    // it and the fluid nodes times dx^3 is a quadrature of the pore volume:
    // box minus a half sphere minus a sphere less its cap. Measured error
    // of the spheres' part: 1.3 % at 12 nodes across, 0.67 % at 24, 0.25 %
    // at 48 (an embedded sphere lost, or counted whole, is 37 % or more).
    use proppack_core::point;
    let r = 0.25;
    let centers = vec![point(0.0, 0.3, 0.5), point(1.0 - 0.5 * r, 0.7, 0.5)];
    let mut pack = Packing::from_arrays(Fracture::new(1.0, 1.0, 1.0), centers, vec![r; 2]).unwrap();
    pack.periodic = Periodic([false, true, true]);
    let solid = cap_volume(r, r) + cap_volume(r, 2.0 * r) - cap_volume(r, 0.5 * r);
    let exact = 1.0 - solid;
    assert!((porosity(&pack) - exact).abs() < 1e-12);
    let errors = [12, 24, 48].map(|n| {
        let fluid = WallTreatment::ALL.map(|walls| {
            let options = FlowOptions { resolution: 2.0 * r * n as f64, walls, max_steps: 1, ..FlowOptions::default() };
            let result = permeability(&pack, &options).unwrap();
            assert_eq!(result.nodes, [n; 3]);
            assert_eq!(result.closed_nodes, 0);
            (result.fluid_nodes, result.spacing)
        });
        // The same nodes under both wall rules: the walls sit on the cells' faces.
        assert_eq!(fluid[0], fluid[1]);
        let (nodes, dx) = fluid[0];
        (nodes as f64 * dx.powi(3) - exact).abs() / solid
    });
    eprintln!("error of the embedded spheres' volume at 12, 24, 48 nodes: {errors:?}");
    assert!(errors[0] > errors[1] && errors[1] > errors[2], "{errors:?}");
    assert!(errors[2] < 5e-3, "{errors:?}");
}

/// Simple cubic spheres of radius `r` above 1/2 on a unit lattice: squeezed
/// past touching, each overlapping its six neighbours (a periodic cell).
fn squeezed_cubic_cell(r: f64) -> Packing {
    use proppack_core::point;
    let mut pack = Packing::from_arrays(Fracture::new(1.0, 1.0, 1.0), vec![point(0.5, 0.5, 0.5)], vec![r]).unwrap();
    pack.periodic = Periodic::ALL;
    pack
}

/// Radii of [`squeezed_cubic_cell`]: solid fractions from 0.67 to 0.83
/// (above touching's pi/6), the channels along the cell's edges still open
/// (they close at r = sqrt(2)/2).
const SQUEEZED_RADII: [f64; 3] = [0.55, 0.575, 0.6];

/// k of each [`SQUEEZED_RADII`] cell at `n` nodes across it, under the
/// halfway and the interpolated walls; asserts that each is finite and
/// positive and that it falls as the spheres overlap more.
fn squeezed_permeabilities(n: usize) -> [[f64; 2]; 3] {
    let k = SQUEEZED_RADII.map(|r| {
        WallTreatment::ALL.map(|walls| {
            let options = FlowOptions { resolution: 2.0 * r * n as f64, walls, ..FlowOptions::default() };
            let result = permeability(&squeezed_cubic_cell(r), &options).unwrap();
            assert_eq!(result.nodes, [n; 3]);
            assert_eq!(result.status, FlowStatus::Converged, "r {r}, {walls:?}");
            let k = result.k.unwrap();
            assert!(k.is_finite() && k > 0.0, "r {r}, {walls:?}: k = {k}");
            k
        })
    });
    for pair in k.windows(2) {
        assert!(pair[1][0] < pair[0][0] && pair[1][1] < pair[0][1], "{k:?}");
    }
    k
}

/// The largest relative gap `|k_halfway / k_interpolated - 1|` over the cells.
fn largest_gap(k: &[[f64; 2]; 3]) -> f64 {
    k.iter().map(|[halfway, interpolated]| (halfway / interpolated - 1.0).abs()).fold(0.0, f64::max)
}

#[test]
fn a_simple_cubic_array_squeezed_past_touching_flows_under_both_wall_rules() {
    // k falls with the overlap under both rules; they agree within 15 % at
    // 12 nodes across the cell (measured: 12.7 %, 3.5 %, 9.8 %; interpolated
    // k = 7.89e-4, 4.72e-4, 1.71e-4). Halfway walls are a staircase whose
    // error swings with where the nodes fall on the spheres, so their gap
    // to the interpolated ones shrinks in envelope, not at every step
    // (`the_wall_rules_converge_together_on_squeezed_simple_cubic_arrays`).
    let k = squeezed_permeabilities(12);
    let gap = largest_gap(&k);
    assert!(gap < 0.15, "{k:?}: gap {gap}");
}

#[test]
#[ignore = "six runs of up to 36,000 fluid nodes: 7 s in release, minutes in debug; run in release (scripts/test.sh does)"]
fn the_wall_rules_converge_together_on_squeezed_simple_cubic_arrays() {
    // Measured gaps at 48 nodes across: 4.0 %, 0.03 %, 1.6 % (at 12: 12.7 %,
    // 3.5 %, 9.8 %).
    let coarse = largest_gap(&squeezed_permeabilities(12));
    let fine = largest_gap(&squeezed_permeabilities(48));
    assert!(fine < 0.06 && fine < 0.5 * coarse, "gap {coarse} at 12 nodes, {fine} at 48");
}

/// Fracture pack of compacted grains: four columns of spheres of diameter
/// 1 across a fracture 2.3 wide, 0.85 apart (each overlapping its
/// neighbours by 0.15), the first column's centres 0.1 outside the face x
/// = 0 and the last's 0.15 beyond the face x = 2.3, with small jitters.
fn compacted_fracture_pack() -> Packing {
    use proppack_core::point;
    let a = 0.85;
    let mut centers = Vec::new();
    for k in 0..6 {
        for j in 0..3 {
            for i in 0..4 {
                let n = f64::from(i + 4 * j + 12 * k);
                let jitter = |s: f64| 0.04 * (s * n).sin();
                let (i, j, k) = (f64::from(i), f64::from(j), f64::from(k));
                centers.push(point(-0.1 + a * i + jitter(1.3), 0.45 + a * j + jitter(2.9), 0.5 + a * k + jitter(4.1)));
            }
        }
    }
    let n = centers.len();
    Packing::from_arrays(Fracture::new(2.3, 2.7, 6.0), centers, vec![0.5; n]).unwrap()
}

#[test]
fn a_compacted_pack_with_grains_in_the_faces_flows_end_to_end() {
    let pack = compacted_fracture_pack();
    let w = pack.fracture.width;
    let crosses = |face: f64| pack.centers.iter().filter(|c| (c.x - face).abs() < 0.5).count();
    assert!(crosses(0.0) == 18 && crosses(w) == 18);
    assert!(pack.centers.iter().any(|c| c.x > w), "a centre in the rock");
    for (axis, walls) in [
        (Axis::Z, WallTreatment::Halfway),
        (Axis::Z, WallTreatment::Interpolated),
        (Axis::Y, WallTreatment::Interpolated),
    ] {
        // Along y the pack is 2.7 long: a window of 1.7 between margins of half a diameter.
        let margin = if axis == Axis::Y { 0.5 } else { FlowOptions::default().margin };
        let options = FlowOptions { axis, resolution: 6.0, walls, margin, ..FlowOptions::default() };
        let result = permeability(&pack, &options).unwrap();
        eprintln!(
            "{axis:?} {walls:?}: k {:?}, {} fluid nodes, {} closed",
            result.k, result.fluid_nodes, result.closed_nodes
        );
        assert_eq!(result.status, FlowStatus::Converged, "{axis:?} {walls:?}");
        let k = result.k.unwrap();
        assert!(k.is_finite() && k > 0.0, "{axis:?} {walls:?}: k = {k}");
        assert!(result.fluid_nodes > 0);
    }
}
