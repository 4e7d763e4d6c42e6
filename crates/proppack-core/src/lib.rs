//! # proppack-core
//!
//! Exact packings of proppant grains (spheres) in a box-shaped hydraulic
//! fracture, built by the sequential deposition of *Computer 3D Simulation of
//! Proppant Particles*: a random bottom layer (corner spheres, Monte Carlo
//! slack along the edges, inward filling nearest to a side wall), then every
//! next sphere at the lowest position where it rests on three spheres, two
//! spheres and a wall, or one sphere and two walls, overlapping nothing.
//!
//! The entry point is [`simulate`]; [`check()`] verifies any pack
//! independently (no overlap, inside the box, every sphere held by
//! frictionless contact forces).
//!
//! ```
//! use proppack_core::{check, simulate, Options, Scene};
//!
//! // A 5 x 10 x 5 mm slice with 0.6 mm grains (lengths in one unit of your choice).
//! let scene = Scene::new(5.0, 10.0, 5.0, 0.6);
//! let pack = simulate(&scene, &Options::with_seed(42))?;
//! assert!(pack.len() > 700);
//! assert!(pack.summary.solid_fraction > 0.45 && pack.summary.solid_fraction < 0.65);
//! check(&pack)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Everything is at the root, one path per item, except two namespaces:
//! [`analysis`] (porosity, profiles, contacts, permeability estimates,
//! reports) and [`io`] (file formats). The inputs are [`Scene`] and
//! [`Options`], the result a [`Packing`]; [`check()`] and [`inspect`] verify
//! a pack; [`unit_cell`] and [`in_box`] build regular arrangements;
//! [`picture()`] says what a picture of a pack shows; [`tangency`] and
//! [`support`] are the geometric solvers; with the `nalgebra` feature,
//! `as_points3` / `from_points3` view points as nalgebra's.
//!
//! The lattice-Boltzmann permeability of a pack's pore space is a crate of
//! its own, `proppack-flow` (`proppack_flow::permeability`), built on this
//! one; the flow errors are variants of [`Error`].

#![deny(missing_docs)]

/// The Rust blocks of README.md and docs/lattices.md, run as doc tests so
/// that the documents' examples build and run as written.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
#[doc = include_str!("../../../docs/lattices.md")]
pub struct DocumentExamples;

pub mod analysis;
mod check;
#[cfg(feature = "nalgebra")]
mod convert;
mod error;
mod geometry;
pub mod io;
mod lattice;
mod material;
mod math;
mod pack;
mod packing;
mod picture;
mod quantities;
mod scene;
mod sizes;
mod units;
mod violations;

pub use analysis::{AnalysisOptions, Report, analyze};
pub use check::{CheckOptions, check, inspect};
#[cfg(feature = "nalgebra")]
pub use convert::{as_points3, from_points3};
pub use error::{Error, Value, positive};
pub use geometry::{
    CONTACT_TOLERANCE, FORCE_TOLERANCE, Fracture, OVERLAP_TOLERANCE, PLACEMENT_TOLERANCE, Wall, support, tangency,
};
pub use lattice::{CellOptions, Form, in_box, unit_cell};
pub use material::{Material, MaterialPreset};
pub use math::{Num, Point, Real, Vector, point};
pub use pack::{ClassSummary, Packing, Rule, StopReason, Summary, Support, Supports, size_class_indices};
pub use packing::{
    LoadedPacking, Loading, LoadingOptions, PROGRESS_INTERVAL, Progress, simulate, simulate_to_loading, simulate_with,
};
pub use picture::{Camera, ColorBy, Disc, Picture, Rgb, View, picture, rule_color, viridis};
pub use quantities::{ConcentrationUnit, StressUnit, WATER_DENSITY};
pub use scene::{
    BottomLayer, DEFAULT_PARTICLE_LIMIT, MAX_PARTICLE_LIMIT, MAX_SIDE_IN_DIAMETERS, MAX_SIZE_RATIO, Options, Periodic,
    Scene, TopRule,
};
pub use sizes::{
    Basis, CLASSES_RULE, DEFAULT_LOGNORMAL_CLASSES, GRADES, MAX_CLASSES, SIEVES, SizeClasses, Sizes, grade_sieves,
    mass_fractions_from_number, number_fractions_from_mass,
};
pub use units::LengthUnit;
pub use violations::{CheckReport, Violation, ViolationKind, Violations};
