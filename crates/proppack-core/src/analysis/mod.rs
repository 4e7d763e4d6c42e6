//! Pack analysis: porosity, profiles, contacts, voxel images, permeability.
//!
//! Everything works on any [`Packing`](crate::Packing), built by proppack or
//! read from elsewhere: spheres may differ in size, poke out of the box or
//! overlap. The box is `[0, width] x [0, height] x [0, length]`; lengths are
//! in the pack's unit, [`Packing::unit`](crate::Packing::unit), which the
//! permeability converts to m^2 and darcy.
//!
//! - [`analyze`]: everything below in one [`Report`] (serde, JSON).
//! - [`porosity()`], [`porosity_in`], [`bulk_porosity`]: exact porosities of
//!   the box, of any sub-box [`Region`], and of the bulk away from the walls
//!   and the top of the pack, from exact sphere-box volumes ([`volume`]).
//! - [`porosity_profile`], [`porosity_profile_in`]: exact slab porosities
//!   along an [`Axis`].
//! - [`contacts()`]: sphere-sphere and sphere-wall contacts, coordination.
//! - [`voxelize`]: a boolean voxel image for `PoreSpy` and `OpenPNM`.
//! - [`permeability()`], [`kozeny_carman`]: Kozeny-Carman permeability and
//!   fracture conductivity.
//! - [`porosity_monte_carlo`]: a point-sampling estimate, for comparison.
//! - [`DARCY_M2`], [`MILLIDARCY_FOOT_M3`], [`DARCY_CENTIMETRE_M3`],
//!   [`FOOT_M`]: the units of permeability and conductivity in SI.
//!
//! ```
//! use proppack_core::analysis::{analyze, AnalysisOptions};
//! use proppack_core::{simulate, Options, Scene};
//!
//! let pack = simulate(&Scene::new(5.0, 5.0, 5.0, 0.6), &Options::with_seed(1))?;
//! let report = analyze(&pack, &AnalysisOptions::default())?; // lengths in mm
//! assert!(report.porosity.whole_box > report.porosity.bulk.unwrap());
//! let k = report.permeability.bulk.unwrap();
//! println!("bulk porosity {:.3}, k = {:.0} D, conductivity {:.0} mD.ft",
//!     k.porosity, k.darcy, k.conductivity_md_ft);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub(crate) mod cells;
mod contacts;
mod loading;
mod monte_carlo;
mod permeability;
mod porosity;
mod region;
mod report;
pub mod volume;
mod voxel;

pub use contacts::{ContactOptions, Contacts, SphereContact, WallContact, contacts};
pub use loading::{areal_concentration, concentration_window};
pub use monte_carlo::{MonteCarloEstimate, MonteCarloOptions, porosity_monte_carlo};
pub use permeability::{
    DARCY_CENTIMETRE_M3, DARCY_M2, FOOT_M, MILLIDARCY_FOOT_M3, Permeability, kozeny_carman, permeability,
};
pub use porosity::{
    MAX_PROFILE_BINS, Profile, bulk_porosity, bulk_region, pack_region, porosity, porosity_in, porosity_profile,
    porosity_profile_in, sauter_mean_diameter, top_of_pack, union_porosity_in,
};
pub use region::{Axis, Region};
pub use report::{
    AnalysisOptions, ContactReport, DEFAULT_BULK_MARGIN_DIAMETERS, DEFAULT_PROFILE_BINS_PER_DIAMETER, Diameters,
    PermeabilityReport, PorosityReport, Profiles, Report, analyze, default_profile_bin_width,
};
pub use voxel::{Phase, VoxelImage, VoxelOptions, voxelize};
