//! What a run is asked to do: the flow axis, the resolution, the wall
//! treatment, the sample window and its periodic closure, convergence and
//! the limits, each with its default; and the relaxation time chosen when
//! none is given ([`auto_tau`]).

use proppack_core::analysis::{Axis, DEFAULT_BULK_MARGIN_DIAMETERS};
use proppack_core::{Error, Real, positive};

use crate::d3q19::CS2;

/// How walls (sphere surfaces and planes) enter the lattice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WallTreatment {
    /// Halfway bounce-back on the voxel image: first order in the wall position.
    Halfway,
    /// Interpolated bounce-back with the exact wall distance of each cut
    /// link: the central linear rule on spheres (second order), a rule
    /// exact for parabolic profiles on plane walls, between which the nodes
    /// are centred.
    #[default]
    Interpolated,
}

impl WallTreatment {
    /// Every treatment.
    pub const ALL: [WallTreatment; 2] = [WallTreatment::Halfway, WallTreatment::Interpolated];

    /// `halfway` or `interpolated`.
    pub const fn name(self) -> &'static str {
        match self {
            WallTreatment::Halfway => "halfway",
            WallTreatment::Interpolated => "interpolated",
        }
    }

    /// Their names, in [`WallTreatment::ALL`]'s order.
    pub const NAMES: [&'static str; 2] = [WallTreatment::Halfway.name(), WallTreatment::Interpolated.name()];

    /// The treatment with the given name.
    pub fn from_name(name: &str) -> Option<WallTreatment> {
        WallTreatment::ALL.into_iter().find(|w| w.name() == name)
    }

    /// [`WallTreatment::from_name`], or [`Error::InvalidName`] for the
    /// option `name` listing the names.
    ///
    /// # Errors
    /// As said.
    pub fn parse(name: &'static str, value: &str) -> Result<WallTreatment, Error> {
        WallTreatment::from_name(value).ok_or_else(|| Error::InvalidName {
            name,
            value: value.to_owned(),
            expected: WallTreatment::NAMES.join(", "),
        })
    }
}

/// How a sample window along a walled flow axis is made periodic.
///
/// Measured against each other on random packs in BENCHMARKS.md ("Mirror
/// or buffers"); mirroring is the default.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sample {
    /// The window and its mirror image form one periodic length: the pore
    /// space is continuous across both seams, every node samples the pack,
    /// and `k = nu <u> / g` over the whole lattice.
    #[default]
    Mirror,
    /// A layer of free fluid [`FlowOptions::buffer`] diameters long before
    /// and after the window, the whole length periodic (spheres are cut at
    /// the window's faces). The permeability is that of the window alone:
    /// its superficial velocity over the body force plus the mean pressure
    /// drop across it, `k = nu <u>_w / (g + (p_in - p_out) / L)`.
    Buffers,
}

impl Sample {
    /// Every sample kind.
    pub const ALL: [Sample; 2] = [Sample::Mirror, Sample::Buffers];

    /// Their names, in [`Sample::ALL`]'s order.
    pub const NAMES: [&'static str; 2] = [Sample::Mirror.name(), Sample::Buffers.name()];

    /// `mirror` or `buffers`.
    pub const fn name(self) -> &'static str {
        match self {
            Sample::Mirror => "mirror",
            Sample::Buffers => "buffers",
        }
    }

    /// The sample kind with the given name.
    pub fn from_name(name: &str) -> Option<Sample> {
        Sample::ALL.into_iter().find(|s| s.name() == name)
    }

    /// [`Sample::from_name`], or [`Error::InvalidName`] for the option `name`
    /// listing the names.
    ///
    /// # Errors
    /// As said.
    pub fn parse(name: &'static str, value: &str) -> Result<Sample, Error> {
        Sample::from_name(value).ok_or_else(|| Error::InvalidName {
            name,
            value: value.to_owned(),
            expected: Sample::NAMES.join(", "),
        })
    }
}

/// The precision in which the populations are stored between steps; the
/// arithmetic is in fp64 either way.
///
/// fp32 stores 30 % fewer bytes per fluid node (4 instead of 8 per
/// population) and keeps 24 bits of the deviations from rest (`h = f - w`,
/// the small Stokes-flow signal): its steady `k` is within 1e-9 of fp64's
/// on sphere arrays and random packs and within 1e-5 on slits at low
/// viscosity, where rounding builds up over the slow relaxation
/// (BENCHMARKS.md, "fp32 or fp64 populations"), and it cannot converge to
/// tolerances below about 1e-8. fp64 is the default.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Storage {
    /// 4 bytes a population.
    F32,
    /// 8 bytes a population.
    #[default]
    F64,
}

impl Storage {
    /// Every storage.
    pub const ALL: [Storage; 2] = [Storage::F32, Storage::F64];

    /// `f32` or `f64`.
    pub const fn name(self) -> &'static str {
        match self {
            Storage::F32 => "f32",
            Storage::F64 => "f64",
        }
    }

    /// Their names, in [`Storage::ALL`]'s order.
    pub const NAMES: [&'static str; 2] = [Storage::F32.name(), Storage::F64.name()];

    /// Bytes of one stored population.
    pub const fn bytes(self) -> usize {
        match self {
            Storage::F32 => 4,
            Storage::F64 => 8,
        }
    }

    /// The storage with the given name.
    pub fn from_name(name: &str) -> Option<Storage> {
        Storage::ALL.into_iter().find(|s| s.name() == name)
    }

    /// [`Storage::from_name`], or [`Error::InvalidName`] for the option
    /// `name` listing the names.
    ///
    /// # Errors
    /// As said.
    pub fn parse(name: &'static str, value: &str) -> Result<Storage, Error> {
        Storage::from_name(value).ok_or_else(|| Error::InvalidName {
            name,
            value: value.to_owned(),
            expected: Storage::NAMES.join(", "),
        })
    }
}

/// Default [`FlowOptions::buffer`]: free fluid before and after a buffered
/// window, in Sauter diameters.
pub const DEFAULT_BUFFER: Real = 2.0;
/// Default [`FlowOptions::resolution`]: lattice nodes per Sauter mean diameter.
pub const DEFAULT_RESOLUTION: Real = 12.0;
/// Range of the relaxation time chosen when [`FlowOptions::tau`] is `None`
/// (see [`auto_tau`]): the range over which the steady `k` was found not to
/// depend on tau (BENCHMARKS.md, "Choosing tau"), and every run in it was
/// stable.
pub const AUTO_TAU_RANGE: [Real; 2] = [0.6, 1.5];
/// Smallest accepted resolution.
pub const MIN_RESOLUTION: Real = 4.0;
/// Default [`FlowOptions::tolerance`]: it stops within 1e-4 of the steady k,
/// a hundredth of the lattice's own error at the resolutions that reach 1 %
/// (BENCHMARKS.md, "Convergence in time: the default tolerance").
pub const DEFAULT_TOLERANCE: Real = 1e-5;
/// Default [`FlowOptions::max_steps`].
pub const DEFAULT_MAX_STEPS: usize = 200_000;
/// Default [`FlowOptions::node_limit`]: 50 million lattice nodes in the box
/// (about 19 GB at most, when all of them are fluid).
pub const DEFAULT_NODE_LIMIT: usize = 50_000_000;

/// How a permeability is computed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlowOptions {
    /// The flow direction.
    pub axis: Axis,
    /// Lattice nodes per Sauter mean diameter (the spacing is adjusted so that
    /// periodic sides hold whole numbers of nodes; the result says what was used).
    pub resolution: Real,
    /// How walls enter the lattice.
    pub walls: WallTreatment,
    /// Relaxation time `tau+` of the symmetric moments (viscosity `(tau -
    /// 1/2)/3`). The steady state does not depend on it (TRT at the magic
    /// parameter), only the number of steps to reach it does; `None` (the
    /// default) picks the one for the fewest steps from the geometry
    /// ([`auto_tau`]). The result says which was used.
    pub tau: Option<Real>,
    /// Converged when the relative change of the mean flow over 50 steps
    /// stays below this for three looks in a row.
    pub tolerance: Real,
    /// Stop, unconverged, after this many steps.
    pub max_steps: usize,
    /// Bulk margin: sample windows end this many Sauter diameters from the
    /// floor, the top of the pack, and walls across the flow.
    pub margin: Real,
    /// The sample window `[lo, hi]` along the flow axis, instead of the bulk.
    pub window: Option<[Real; 2]>,
    /// How the window along a walled flow axis is made periodic (mirrored
    /// or framed by free fluid). Periodic flow axes ignore it, and the
    /// deposition axis z across the flow is always mirrored.
    pub sample: Sample,
    /// With [`Sample::Buffers`]: the free fluid before and after the window,
    /// in Sauter diameters (for a pack without spheres, in the narrowest
    /// walled gap).
    pub buffer: Real,
    /// Refuse lattices of more nodes than this, before allocating.
    pub node_limit: usize,
    /// The precision of the stored populations.
    pub storage: Storage,
    /// Keep the velocity field in the result.
    pub keep_velocity: bool,
    /// Worker threads (`None`: one per core). The result does not depend on it.
    pub threads: Option<usize>,
}

impl Default for FlowOptions {
    fn default() -> Self {
        Self {
            axis: Axis::Z,
            resolution: DEFAULT_RESOLUTION,
            walls: WallTreatment::default(),
            tau: None,
            tolerance: DEFAULT_TOLERANCE,
            max_steps: DEFAULT_MAX_STEPS,
            margin: DEFAULT_BULK_MARGIN_DIAMETERS,
            window: None,
            sample: Sample::Mirror,
            buffer: DEFAULT_BUFFER,
            node_limit: DEFAULT_NODE_LIMIT,
            storage: Storage::default(),
            keep_velocity: false,
            threads: None,
        }
    }
}

impl FlowOptions {
    /// Refuses options that no run can take.
    pub(crate) fn validate(&self) -> Result<(), Error> {
        let resolution = positive("resolution", self.resolution)?;
        if resolution < MIN_RESOLUTION {
            return Err(Error::InvalidParameter {
                name: "resolution",
                value: resolution.into(),
                rule: "must be at least 4 nodes per diameter",
            });
        }
        if let Some(tau) = self.tau
            && !(tau > 0.5 && tau.is_finite())
        {
            return Err(Error::InvalidParameter {
                name: "tau",
                value: tau.into(),
                rule: "must be finite and above 0.5",
            });
        }
        positive("tolerance", self.tolerance)?;
        if !(self.margin.is_finite() && self.margin >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "margin",
                value: self.margin.into(),
                rule: "must be a finite number of diameters, at least 0",
            });
        }
        positive("buffer", self.buffer)?;
        if self.max_steps == 0 {
            return Err(Error::InvalidParameter {
                name: "max_steps",
                value: 0usize.into(),
                rule: "must be at least 1",
            });
        }
        Ok(())
    }
}

/// The relaxation time that reaches the steady state in the fewest steps,
/// from the first guess `k` of the permeability (lattice units), the node
/// porosity and the longest side of the lattice box (nodes), within
/// [`AUTO_TAU_RANGE`].
///
/// Two slow modes decide the steps: the flow in a pore settles by viscous
/// diffusion, in a time of about `k / (porosity nu)` (faster for a larger
/// viscosity `nu`), and the pressure evens out over the sample by the
/// diffusion of density through the pore space, with a diffusivity
/// `cs^2 k / (porosity nu)` (slower for a larger `nu`), in a time of about
/// `porosity nu L^2 / (pi^2 cs^2 k)`. They are equal at `nu* = pi cs k /
/// (porosity L)`; the viscosity used is four times that, a factor chosen
/// on the touching simple cubic cell, the one case between the two limits.
/// It gives the fewest steps at both ends: 0.6 for a dense random pack
/// sampled over many grains, the top of the range for a single periodic
/// cell (BENCHMARKS.md, "Choosing tau"). Without a finite value (no fluid:
/// the run has no path) it returns the top of the range.
pub fn auto_tau(k: Real, porosity: Real, longest: Real) -> Real {
    let nu = 4.0 * std::f64::consts::PI * CS2.sqrt() * k / (porosity * longest);
    // To two decimals: a choice of speed, not of accuracy.
    let tau = (100.0 * (0.5 + nu / CS2)).round() / 100.0;
    if tau.is_finite() { tau.clamp(AUTO_TAU_RANGE[0], AUTO_TAU_RANGE[1]) } else { AUTO_TAU_RANGE[1] }
}
