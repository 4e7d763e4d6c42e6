//! What a run gives: how it ended, the permeability in the pack's unit and
//! in darcy, the conductivity, the lattice and the run's figures, the
//! velocity field when asked for, and the serialisation of it all (the
//! CLI's `--json`, the Python dict).

use proppack_core::analysis::{Axis, DARCY_CENTIMETRE_M3, DARCY_M2, MILLIDARCY_FOOT_M3};
use proppack_core::io::ImageGrid;
use proppack_core::{LengthUnit, Real};
use serde::{Serialize, Serializer};

use crate::options::{Sample, Storage, WallTreatment};

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlowStatus {
    /// The mean flow stopped changing: the permeability is valid.
    Converged,
    /// No fluid path crosses the sample along the flow: `k = 0` exactly.
    NoPath,
    /// [`FlowOptions::max_steps`](crate::FlowOptions::max_steps) reached first: no permeability.
    StepLimit,
    /// The progress observer asked to stop (Ctrl-C): no permeability.
    Interrupted,
}

impl FlowStatus {
    /// A short snake_case name.
    pub const fn name(self) -> &'static str {
        match self {
            FlowStatus::Converged => "converged",
            FlowStatus::NoPath => "no_path",
            FlowStatus::StepLimit => "step_limit",
            FlowStatus::Interrupted => "interrupted",
        }
    }
}

/// Where an [`ErrorEstimate`] comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ErrorBasis {
    /// The known convergence of the wall rule with the resolution
    /// ([`ErrorEstimate::from_resolution`]).
    ConvergenceRate,
    /// A second run at 2/3 of the resolution ([`Extrapolated`]).
    CoarserRun,
}

impl ErrorBasis {
    /// `convergence_rate` or `coarser_run`.
    pub const fn name(self) -> &'static str {
        match self {
            ErrorBasis::ConvergenceRate => "convergence_rate",
            ErrorBasis::CoarserRun => "coarser_run",
        }
    }
}

/// Coefficient of the convergence-rate estimate: the relative error of `k`
/// at `R` nodes per Sauter diameter is at most about `C / R^2` on dense
/// random packs with interpolated walls. The envelope of the errors
/// measured against runs at 24-48 nodes per d (BENCHMARKS.md, "Random
/// packs" and "How fine is fine enough"): +4.7 % at 12 at most (`C / 144
/// = 4.9 %`), +6.6 % at 8 (10.9 %), +1.9 % at 16 (2.7 %), +1.0 % at 24
/// (1.2 %). Periodic arrays come out closer (within 1-2 % at 12).
pub const CONVERGENCE_RATE_COEFFICIENT: Real = 7.0;

/// What halfway bounce-back adds to the convergence-rate estimate: the
/// voxel image's staircase leaves k 1-3 % off up to 48 nodes per d on random
/// packs, erratically in the resolution (BENCHMARKS.md, "Wall rules").
pub const HALFWAY_ERROR_FLOOR: Real = 0.03;

/// An estimate of the relative error of a permeability against the
/// converged one (infinitely fine lattice), and where it comes from: an
/// indication of how far to trust `k`, not a bound or a correction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorEstimate {
    /// `|k - k_converged| / k_converged`, estimated.
    pub relative: Real,
    /// How it was estimated.
    pub basis: ErrorBasis,
}

impl ErrorEstimate {
    /// The estimate from the resolution alone:
    /// [`CONVERGENCE_RATE_COEFFICIENT`]` / resolution^2`, plus
    /// [`HALFWAY_ERROR_FLOOR`] for halfway walls.
    pub fn from_resolution(resolution: Real, walls: WallTreatment) -> ErrorEstimate {
        let rate = CONVERGENCE_RATE_COEFFICIENT / (resolution * resolution);
        let floor = if walls == WallTreatment::Halfway { HALFWAY_ERROR_FLOOR } else { 0.0 };
        ErrorEstimate { relative: rate + floor, basis: ErrorBasis::ConvergenceRate }
    }
}

/// Where a run stands, handed to the observer every few milliseconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowProgress {
    /// Steps done.
    pub step: usize,
    /// The step cap.
    pub max_steps: usize,
    /// Relative change of the mean flow over the last 50 steps.
    pub residual: Real,
    /// The tolerance it must fall below.
    pub tolerance: Real,
    /// The step at which the run is expected to converge, from the trend of
    /// the residual (`None` until it falls steadily); the time estimate of
    /// a progress bar.
    pub expected_steps: Option<usize>,
}

/// The velocity field on the lattice: node `(i, j, k)` at
/// `origin + ((i + 1/2) dx, (j + 1/2) dx, (k + 1/2) dx)`, zero in the solid.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityField {
    /// Nodes along each axis.
    pub dims: [usize; 3],
    /// Low corner of the lattice box, in the pack's coordinates (mirrored
    /// halves continue past the sample window).
    pub origin: [Real; 3],
    /// Node spacing, in the pack's unit.
    pub spacing: Real,
    /// Velocity per node, x fastest, in units of the superficial velocity
    /// (so that the mean of the flow component over the box is 1).
    pub velocity: Vec<[Real; 3]>,
}

impl VelocityField {
    /// The lattice the field lives on, as the `.vti` writer takes it
    /// (`proppack_core::io::write_vti(path, &field.grid(), &field.velocity, encoding)`).
    pub fn grid(&self) -> ImageGrid {
        ImageGrid { dims: self.dims, origin: self.origin, spacing: self.spacing }
    }
}

/// A permeability and how it was obtained.
///
/// It serialises (serde) to one object, the keys of `proppack permeability
/// --json` and of the Python `proppack.FlowResult`: every field but the
/// velocity field, the axis, status, unit (its symbol), wall treatment (as
/// `boundary`) and sample by their names, with `converged`, `k_m2`,
/// `darcy`, `millidarcy`, `conductivity_md_ft` and `conductivity_d_cm`
/// beside them ([`FlowResult::to_json`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FlowResult {
    /// The flow direction.
    pub axis: Axis,
    /// How the run ended.
    pub status: FlowStatus,
    /// Permeability along the axis in the pack's unit squared; `None` unless
    /// [`FlowResult::converged`] (0 for [`FlowStatus::NoPath`]).
    pub k: Option<Real>,
    /// The last value of `k` seen, converged or not (for diagnostics only).
    pub k_last: Real,
    /// The pack's length unit.
    pub unit: LengthUnit,
    /// Fracture width (the pack's x side) for conductivity, when the x faces
    /// are walls; `None` for periodic cells.
    pub width: Option<Real>,
    /// Exact porosity of the sample window, with the union of the spheres as
    /// the solid (overlaps of compacted packs count once: `union_porosity_in`).
    pub porosity: Real,
    /// Fraction of lattice nodes that are fluid.
    pub node_porosity: Real,
    /// Lattice nodes per Sauter mean diameter actually used (for a pack
    /// without spheres, per the narrowest walled gap, else the smallest side).
    pub resolution: Real,
    /// Node spacing, in the pack's unit.
    pub spacing: Real,
    /// Nodes along each axis of the lattice box.
    pub nodes: [usize; 3],
    /// Fluid nodes simulated: those of the pore space that carries flow
    /// along the axis.
    pub fluid_nodes: usize,
    /// Fluid nodes left out of the run: closed pockets and other pore space
    /// that does not connect across the window along the axis, whose fluid
    /// is at rest in the steady state (counted in `node_porosity`).
    pub closed_nodes: usize,
    /// How walls entered the lattice.
    pub walls: WallTreatment,
    /// The precision the populations were stored in.
    pub storage: Storage,
    /// How the window along the flow was made periodic; `None` when the
    /// flow axis is periodic in the pack.
    pub sample: Option<Sample>,
    /// The sample window in the pack's coordinates (`[lo, hi]` per axis).
    pub window: [[Real; 2]; 3],
    /// Relaxation time used.
    pub tau: Real,
    /// Time steps run.
    pub steps: usize,
    /// Wall-clock seconds of the run (set-up included).
    pub seconds: Real,
    /// Million fluid-node updates per second of the time loop.
    pub mlups: Real,
    /// Reynolds number of the superficial velocity and the Sauter diameter.
    pub reynolds: Real,
    /// Largest Mach number in the field.
    pub mach: Real,
    /// Bytes held by the lattice.
    pub bytes: usize,
    /// The estimated error of `k`: from the wall rule's convergence rate for
    /// a converged run of a pack with spheres, from the coarser run for the
    /// fine run of an [`Extrapolated`]; `None` without a positive permeability, and
    /// for packs without spheres (plates), where no rate is known.
    pub error: Option<ErrorEstimate>,
    /// The velocity field, when [`FlowOptions::keep_velocity`](crate::FlowOptions::keep_velocity) is set.
    pub velocity: Option<VelocityField>,
}

impl FlowResult {
    /// The result as one JSON object, keys sorted: its serialisation (every
    /// scalar field, `walls` as `boundary`, plus `converged`, `k_m2`,
    /// `darcy`, `millidarcy`, `conductivity_md_ft` and `conductivity_d_cm`,
    /// null when not converged or not a fracture pack); not the velocity
    /// field. What `proppack permeability --json` prints.
    pub fn to_json(&self) -> String {
        serde_json::to_value(self).unwrap_or_default().to_string()
    }

    /// Whether `k` is a valid permeability (converged, or no path: 0).
    pub fn converged(&self) -> bool {
        matches!(self.status, FlowStatus::Converged | FlowStatus::NoPath)
    }

    /// Permeability in m^2.
    pub fn k_m2(&self) -> Option<Real> {
        let m = self.unit.metres();
        self.k.map(|k| k * m * m)
    }

    /// Permeability in darcy.
    pub fn darcy(&self) -> Option<Real> {
        self.k_m2().map(|k| k / DARCY_M2)
    }

    /// Permeability in millidarcy.
    pub fn millidarcy(&self) -> Option<Real> {
        self.darcy().map(|k| 1e3 * k)
    }

    /// Fracture conductivity `k w` in mD.ft (fracture packs only).
    pub fn conductivity_md_ft(&self) -> Option<Real> {
        Some(self.k_m2()? * self.width? * self.unit.metres() / MILLIDARCY_FOOT_M3)
    }

    /// Fracture conductivity `k w` in D.cm (fracture packs only).
    pub fn conductivity_d_cm(&self) -> Option<Real> {
        Some(self.k_m2()? * self.width? * self.unit.metres() / DARCY_CENTIMETRE_M3)
    }
}

/// A permeability with an error estimate from a second run at 2/3 of the
/// resolution: Richardson extrapolation for a second-order method,
/// `k = k_fine + (k_fine - k_coarse) / ((r_fine / r_coarse)^2 - 1)`
/// (Khirevich & Patzek 2018, Phys. Fluids 30, 093604, use it for LBM
/// permeabilities). On very regular lattices the error also oscillates with
/// the resolution, and on dense random packs it does not follow second
/// order, so the estimate over- or understates the error: a reason to
/// refine, not a bound or a correction to apply (BENCHMARKS.md, "How fine
/// is fine enough: the default scene's slab").
#[derive(Debug, Clone, PartialEq)]
pub struct Extrapolated {
    /// The run at the requested resolution.
    pub fine: FlowResult,
    /// The run at 2/3 of it.
    pub coarse: FlowResult,
    /// The extrapolated permeability (pack unit squared); `None` unless both runs converged.
    pub k: Option<Real>,
    /// `|k_fine - k| / k`: the estimated relative error of the fine run.
    pub relative_error: Option<Real>,
}

impl Extrapolated {
    /// The extrapolated permeability in darcy.
    pub fn darcy(&self) -> Option<Real> {
        let m = self.fine.unit.metres();
        self.k.map(|k| k * m * m / DARCY_M2)
    }

    /// The fine run's [`FlowResult::to_json`] object (its `error_estimate`
    /// the one from the coarser run) with `k_extrapolated`,
    /// `darcy_extrapolated`, `coarse_resolution` and `coarse` (the coarse
    /// run's object) added, keys sorted: its serialisation.
    pub fn to_json(&self) -> String {
        serde_json::to_value(self).unwrap_or_default().to_string()
    }
}

impl Serialize for FlowResult {
    /// Every scalar field and the derived values, names as strings; not
    /// the velocity field (see [`FlowResult::to_json`]).
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        Record::of(self).serialize(serializer)
    }
}

impl Serialize for Extrapolated {
    /// The fine run's fields, the extrapolation, and the coarse run as an
    /// object of its own (see [`Extrapolated::to_json`]).
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let Extrapolated { fine, coarse, k: _, relative_error: _ } = self;
        ExtrapolatedRecord {
            fine: Record::of(fine),
            k_extrapolated: self.k,
            darcy_extrapolated: self.darcy(),
            coarse_resolution: coarse.resolution,
            coarse: Record::of(coarse),
        }
        .serialize(serializer)
    }
}

/// The serialised form of a [`FlowResult`], the keys of the CLI's `--json`
/// and of the Python dict: the fields under their names (`walls` as
/// `boundary`; the axis, status, unit symbol, wall treatment and sample by
/// their names), with the derived values beside them.
#[derive(Serialize)]
struct Record<'a> {
    axis: &'static str,
    status: &'static str,
    converged: bool,
    k: Option<Real>,
    k_last: Real,
    unit: &'static str,
    k_m2: Option<Real>,
    darcy: Option<Real>,
    millidarcy: Option<Real>,
    conductivity_md_ft: Option<Real>,
    conductivity_d_cm: Option<Real>,
    width: Option<Real>,
    porosity: Real,
    node_porosity: Real,
    resolution: Real,
    spacing: Real,
    nodes: [usize; 3],
    fluid_nodes: usize,
    closed_nodes: usize,
    boundary: &'static str,
    storage: &'static str,
    error_estimate: Option<Real>,
    error_basis: Option<&'static str>,
    sample: Option<&'static str>,
    window: &'a [[Real; 2]; 3],
    tau: Real,
    steps: usize,
    seconds: Real,
    mlups: Real,
    reynolds: Real,
    mach: Real,
    bytes: usize,
}

impl<'a> Record<'a> {
    fn of(result: &'a FlowResult) -> Record<'a> {
        // Every field named: a field added to the result without a key here
        // does not compile.
        let FlowResult {
            axis,
            status,
            k,
            k_last,
            unit,
            width,
            porosity,
            node_porosity,
            resolution,
            spacing,
            nodes,
            fluid_nodes,
            closed_nodes,
            walls,
            storage,
            sample,
            window,
            tau,
            steps,
            seconds,
            mlups,
            reynolds,
            mach,
            bytes,
            error,
            velocity: _,
        } = result;
        Record {
            axis: axis.name(),
            status: status.name(),
            converged: result.converged(),
            k: *k,
            k_last: *k_last,
            unit: unit.symbol(),
            k_m2: result.k_m2(),
            darcy: result.darcy(),
            millidarcy: result.millidarcy(),
            conductivity_md_ft: result.conductivity_md_ft(),
            conductivity_d_cm: result.conductivity_d_cm(),
            width: *width,
            porosity: *porosity,
            node_porosity: *node_porosity,
            resolution: *resolution,
            spacing: *spacing,
            nodes: *nodes,
            fluid_nodes: *fluid_nodes,
            closed_nodes: *closed_nodes,
            boundary: walls.name(),
            storage: storage.name(),
            error_estimate: error.map(|e| e.relative),
            error_basis: error.map(|e| e.basis.name()),
            sample: sample.map(Sample::name),
            window,
            tau: *tau,
            steps: *steps,
            seconds: *seconds,
            mlups: *mlups,
            reynolds: *reynolds,
            mach: *mach,
            bytes: *bytes,
        }
    }
}

/// The serialised form of an [`Extrapolated`]: the fine run's [`Record`]
/// with the extrapolation beside it and the coarse run's inside.
#[derive(Serialize)]
struct ExtrapolatedRecord<'a> {
    #[serde(flatten)]
    fine: Record<'a>,
    k_extrapolated: Option<Real>,
    darcy_extrapolated: Option<Real>,
    coarse_resolution: Real,
    coarse: Record<'a>,
}
