//! Integration tests of proppack-flow, one binary (as proppack-core's):
//! the solver against closed forms and the literature, the runs' rules
//! (threads, limits, errors, interruption) and the serialisation of its
//! results.

mod arrays;
mod errors;
mod json;
mod runs;
mod slits;
mod storage;

use proppack_core::analysis::porosity;
use proppack_core::{CellOptions, Form, Fracture, Options, Packing, Periodic, Scene, simulate, unit_cell};
use proppack_flow::{FlowOptions, WallTreatment};

/// A slit of gap `w` between plates at x = 0 and x = w, periodic along y and z.
fn slit(w: f64, side: f64) -> Packing {
    let mut pack = Packing::from_arrays(Fracture::new(w, side, side), vec![], vec![]).unwrap();
    pack.periodic = Periodic([false, true, true]);
    pack
}

fn tight(resolution: f64, walls: WallTreatment, tau: f64) -> FlowOptions {
    FlowOptions { resolution, walls, tau: Some(tau), tolerance: 1e-13, max_steps: 400_000, ..FlowOptions::default() }
}

/// A periodic unit cell of simple cubic (one sphere) or body-centred cubic
/// (two) spheres at solid fraction `c` (close packing for `None`).
fn cubic_cell(form: &str, c: f64) -> Packing {
    let form = Form::from_name(form).unwrap();
    let solid_fraction = (c < form.close_packing()).then_some(c);
    let pack = unit_cell(form, &CellOptions { diameter: 1.0, solid_fraction, cells: [1, 1, 1] }).unwrap();
    assert_eq!(pack.periodic, Periodic::ALL);
    assert!((1.0 - porosity(&pack) - c).abs() < 1e-12);
    pack
}

/// A coarse random pack where some fluid nodes have every link with a z
/// component in a wall: their z momentum swings between two values forever
/// (bounce-back reverses it, the force adds to it).
fn pack_with_nodes_walled_along_z() -> Packing {
    simulate(&Scene::new(3.0, 3.0, 6.0, 1.0), &Options::with_seed(1)).unwrap()
}

/// A slit between plates at x = 0 and x = 1, periodic along y, walled along
/// z (the flow axis): the window along z is the whole slit.
fn slit_walled_along_the_flow() -> Packing {
    let mut pack = Packing::from_arrays(Fracture::new(1.0, 0.25, 2.0), vec![], vec![]).unwrap();
    pack.periodic = Periodic([false, true, false]);
    pack
}
