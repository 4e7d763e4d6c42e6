//! The permeability of a window framed by free-fluid buffers
//! ([`crate::Sample::Buffers`]).
//!
//! The body force `g` drives the whole periodic length, buffers included.
//! The buffers resist the flow less than the pack, so at steady state the
//! pressure rises along them and falls across the window: the window is
//! driven by `g` plus its mean pressure gradient. Darcy's law over the
//! window alone (lattice units, `rho_0 = 1`, `p = c_s^2 rho`):
//!
//! `k = nu <u>_w / (g + (p_in - p_out) / L)`
//!
//! - `<u>_w`: the superficial velocity of the window, the flow component
//!   summed over the fluid nodes of its `L` node layers over `L` times the
//!   cross-section (solid included);
//! - `p_in`, `p_out`: the pressure on the window's inlet and outlet faces,
//!   each the mean of the two node layers either side of the face (the last
//!   buffer layer and the first window layer), each layer averaged over its
//!   fluid nodes;
//! - `L`: the window's length in node spacings (the faces lie on node
//!   boundaries).

use std::collections::TryReserveError;
use std::ops::Range;

use proppack_core::Real;

use crate::collision::Collision;
use crate::d3q19::CS2;
use crate::domain::Domain;
use crate::kernel::{self, Populations};
use crate::mesh::Mesh;

/// `k` of the window `layers` along `axis`, in lattice units, or the error
/// of the allocation that failed.
pub(crate) fn window_permeability(
    mesh: &Mesh,
    domain: &Domain,
    collision: &Collision,
    state: &Populations,
    axis: usize,
    layers: &Range<usize>,
    nu: Real,
) -> Result<Real, TryReserveError> {
    let n = domain.n;
    let velocity = kernel::velocities(mesh, collision, state)?;
    let layer_of = |cell: u32| {
        let cell = cell as usize;
        [cell % n[0], (cell / n[0]) % n[1], cell / (n[0] * n[1])][axis]
    };
    // Pressure sums and fluid-node counts of the four layers next to the faces.
    let probes = [layers.start - 1, layers.start, layers.end - 1, layers.end];
    let mut pressure = [0.0; 4];
    let mut count = [0usize; 4];
    let mut flow = 0.0;
    for (node, (&cell, u)) in mesh.cell.iter().zip(&velocity).enumerate() {
        let layer = layer_of(cell);
        if layers.contains(&layer) {
            flow += u[axis];
        }
        for (p, &probe) in probes.iter().enumerate() {
            if layer == probe {
                // Populations are stored as deviations from the rest state:
                // their sum is the density deviation.
                let drho: Real = state.node(mesh, node).iter().sum();
                pressure[p] += CS2 * drho;
                count[p] += 1;
            }
        }
    }
    let mean = |p: usize| if count[p] == 0 { 0.0 } else { pressure[p] / count[p] as Real };
    let p_in = 0.5 * (mean(0) + mean(1));
    let p_out = 0.5 * (mean(2) + mean(3));
    let length = layers.len() as Real;
    // The true cross-section in spacings (along a walled axis the gap need
    // not hold a whole number of nodes), as for the main k.
    let section: Real = (0..3).filter(|&a| a != axis).map(|a| domain.extent[a] / domain.dx).product();
    let superficial = flow / (length * section);
    Ok(nu * superficial / (collision.force[axis] + (p_in - p_out) / length))
}
