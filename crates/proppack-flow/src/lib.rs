//! # proppack-flow
//!
//! Permeability and fracture conductivity from the pore space of a
//! [`Packing`](proppack_core::Packing): a lattice-Boltzmann (LBM)
//! Stokes-flow solver on the exact geometry of a pack.
//!
//! The method: D3Q19, two-relaxation-time collision (TRT) with the magic
//! parameter `Lambda = (tau+ - 1/2)(tau- - 1/2) = 3/16`, for which halfway
//! bounce-back puts a plane wall exactly halfway between nodes at every
//! viscosity (Ginzburg, Verhaeghe & d'Humieres 2008, Commun. Comput. Phys.
//! 3, 427), driven by a uniform body force `g` along a periodic axis (Guo,
//! Zheng & Shi 2002), in fp64. At steady state Darcy's law gives
//! `k = nu <u> / g` with `<u>` the superficial velocity (flow rate over the
//! whole cross-section, solid included).
//!
//! Walls: [`WallTreatment::Halfway`] bounces populations back on the voxel
//! image (a node is solid when its centre lies inside a sphere), so every
//! wall sits halfway along the links that cross it: a staircase.
//! [`WallTreatment::Interpolated`] uses the exact distance `q` along each
//! cut link to the sphere surface or wall plane (computed from the spheres,
//! periodic and mirror images included, never from voxels) in the central
//! linear interpolation (CLI) of Ginzburg & d'Humieres (2003, Phys. Rev. E
//! 68, 066614), second order in the wall position; plane walls (fracture
//! faces, side walls) use a rule over the same two nodes that is exact for
//! parabolic profiles, with the nodes centred between them so that it is
//! stable (docs/flow.md, "Plane walls"); links without a fluid
//! node behind (gaps one node wide) and links with `q < 0.02` bounce back
//! (docs/flow.md, "Walls almost on a node"). Interpolated walls do not
//! conserve mass; each step puts back what they added or removed in the
//! step before, spread evenly over the fluid.
//!
//! Storage is sparse: only fluid nodes, each with the 18 indices of its
//! in-place (AA pattern) streaming, in one population array, so memory
//! follows the pore volume. The kernel is one fused
//! stream-and-collide loop, threaded with rayon over fixed blocks of nodes,
//! and bitwise identical for any number of threads. Before anything of a
//! lattice's size is allocated, its nodes and bytes are counted from the
//! box and the window's exact porosity, and a lattice beyond
//! [`FlowOptions::node_limit`], the memory available or the 32-bit indices
//! ([`MAX_FLUID_NODES`]) is refused with an error; every large buffer is
//! allocated fallibly, so a lattice runs or returns an error, never aborts.
//!
//! ```
//! use proppack_flow::{FlowOptions, permeability};
//! use proppack_core::{Fracture, Packing, Periodic, point};
//!
//! // A slit between plates at x = 0 and x = 1, periodic along y and z:
//! // k = 1/12, here the mean over the 8 nodes across of the exact
//! // parabola, 1/12 + dx^2/24.
//! let mut slit = Packing::from_arrays(Fracture::new(1.0, 0.25, 0.25), vec![], vec![])?;
//! slit.periodic = Periodic([false, true, true]);
//! let options = FlowOptions { resolution: 8.0, ..FlowOptions::default() };
//! let result = permeability(&slit, &options)?;
//! assert!(result.converged());
//! let dx = result.spacing;
//! assert!((result.k.unwrap() / (1.0 / 12.0 + dx * dx / 24.0) - 1.0).abs() < 1e-5);
//! # Ok::<(), proppack_core::Error>(())
//! ```
//!
//! Everything is at the root, one path per item: the options
//! ([`FlowOptions`], [`WallTreatment`], [`Sample`] and the defaults), the
//! runs ([`permeability`], [`permeability_with`],
//! [`permeability_extrapolated`]) and what they give ([`FlowResult`],
//! [`Extrapolated`], [`VelocityField`]; serde serialises the results as
//! the CLI's `--json` prints them). Errors are [`proppack_core::Error`]s.
//!
//! The source follows a run: `options` (what is asked), `domain` (the
//! lattice box: periodic axes, sample window, spheres and their images),
//! `mesh` (fluid nodes, the streaming table, the cut links), `walls` (one
//! file per wall rule: its link set-up and its correction of every step),
//! `kernel` (the hot loop) with `collision` (TRT with Guo forcing),
//! `result`; `run` strings them together, `plan` sizes a lattice before it
//! is built.

// Lattice code indexes velocities, populations and axes by number, as the
// formulas do.
#![allow(clippy::needless_range_loop)]
#![deny(missing_docs)]

mod buffers;
mod collision;
mod d3q19;
mod domain;
mod kernel;
mod layout;
mod mesh;
mod options;
mod plan;
mod result;
mod run;
mod trend;
mod walls;

pub use options::{
    AUTO_TAU_RANGE, DEFAULT_BUFFER, DEFAULT_MAX_STEPS, DEFAULT_NODE_LIMIT, DEFAULT_RESOLUTION, DEFAULT_TOLERANCE,
    FlowOptions, MIN_RESOLUTION, Sample, Storage, WallTreatment, auto_tau,
};
pub use plan::{MAX_BOX_NODES, MAX_FLUID_NODES, bytes_per_fluid_node};
pub use result::{
    CONVERGENCE_RATE_COEFFICIENT, ErrorBasis, ErrorEstimate, Extrapolated, FlowProgress, FlowResult, FlowStatus,
    HALFWAY_ERROR_FLOOR, VelocityField,
};
pub use run::{permeability, permeability_extrapolated, permeability_extrapolated_with, permeability_with};
