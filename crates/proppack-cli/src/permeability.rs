//! `proppack permeability FILE`: the lattice-Boltzmann permeability of a
//! pack's pore space along one axis, and the fracture conductivity.
//!
//! The flags map one to one onto proppack-flow's `FlowOptions`; the flow
//! crate checks every value and owns every default.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use proppack_core::analysis::{Axis, DEFAULT_BULK_MARGIN_DIAMETERS};
use proppack_core::io::VtkEncoding;
use proppack_flow::{
    self as flow, DEFAULT_RESOLUTION, Extrapolated, FlowOptions, FlowResult, FlowStatus, Sample, Storage, WallTreatment,
};

use crate::errors::{CliError, EXIT_INTERRUPTED, stdout_error};
use crate::input::PackFile;
use crate::progress::{self, Monitor};
use crate::values::{self, to_usize};

/// `proppack permeability`: LBM permeability and conductivity of a pack file.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pack: PackFile,
    /// Flow direction.
    #[arg(long, value_name = "x|y|z", value_parser = values::AXIS, default_value = FlowOptions::default().axis.name())]
    axis: Axis,
    /// Lattice nodes per Sauter mean diameter.
    #[arg(long, value_name = "N", allow_hyphen_values = true, default_value_t = DEFAULT_RESOLUTION)]
    resolution: f64,
    /// Walls: interpolated (exact wall distances, second order) or halfway
    /// (bounce-back on the voxel image).
    #[arg(long, value_name = "NAME", value_parser = values::BOUNDARY, default_value = FlowOptions::default().walls.name())]
    boundary: WallTreatment,
    /// Relaxation time tau (the steady state does not depend on it, the
    /// number of steps does) [default: chosen from the geometry, 0.6 for
    /// packs sampled over many grains up to 1.5 for single periodic cells]
    #[arg(long, allow_hyphen_values = true)]
    tau: Option<f64>,
    /// Convergence tolerance on the relative change of the mean flow over 50 steps.
    #[arg(long, allow_hyphen_values = true, default_value_t = flow::DEFAULT_TOLERANCE)]
    tolerance: f64,
    /// Stop unconverged after this many steps.
    #[arg(long, value_parser = values::count(1, u64::MAX), default_value_t = flow::DEFAULT_MAX_STEPS as u64)]
    max_steps: u64,
    /// Bulk margin in Sauter diameters: sample windows end this far from the
    /// floor and the top of the pack.
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_BULK_MARGIN_DIAMETERS)]
    margin: f64,
    /// How the window along a walled flow axis is made periodic: mirror
    /// (the window and its mirror image) or buffers (free fluid before and
    /// after it, k from the window's own pressure drop).
    #[arg(long, value_name = "NAME", value_parser = values::SAMPLE, default_value = Sample::default().name())]
    sample: Sample,
    /// With --sample buffers: free fluid before and after the window, in
    /// Sauter diameters.
    #[arg(long, value_name = "D", allow_hyphen_values = true, default_value_t = flow::DEFAULT_BUFFER)]
    buffer: f64,
    /// Run a second time at 2/3 of the resolution and extrapolate (second
    /// order): k at both resolutions, the extrapolated k and the estimated
    /// error of the fine run.
    #[arg(long, conflicts_with = "field")]
    richardson: bool,
    /// The precision of the stored populations: f64, or f32 (30 % less
    /// memory, k within 1e-5 of f64's); the arithmetic is f64 either way.
    #[arg(long, value_name = "f32|f64", value_parser = values::STORAGE, default_value = Storage::default().name())]
    storage: Storage,
    /// Refuse lattices above this many nodes.
    #[arg(long, value_parser = values::count(1, u64::MAX), default_value_t = flow::DEFAULT_NODE_LIMIT as u64)]
    node_limit: u64,
    /// Worker threads [default: one per core]; the result does not depend on it.
    #[arg(long, value_parser = values::count(1, 1024))]
    threads: Option<u64>,
    /// Write the velocity field to this VTK ImageData file (ParaView).
    #[arg(long, value_name = "FILE.vti")]
    field: Option<PathBuf>,
    /// How the --field file stores the velocities: zlib (appended fp64 in
    /// compressed blocks), binary (uncompressed), base64 or ascii.
    #[arg(long, value_name = "ENCODING", value_parser = values::vtk_encoding(), default_value_t = VtkEncoding::default())]
    vtk_encoding: VtkEncoding,
    /// Print the result as one JSON object.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
    /// For tests: behave as if Ctrl-C were pressed at this step.
    #[arg(long, hide = true, value_name = "N", value_parser = values::count(1, u64::MAX))]
    stop_after: Option<u64>,
}

impl Args {
    fn options(&self) -> FlowOptions {
        FlowOptions {
            axis: self.axis,
            resolution: self.resolution,
            walls: self.boundary,
            tau: self.tau,
            tolerance: self.tolerance,
            max_steps: to_usize(self.max_steps),
            margin: self.margin,
            sample: self.sample,
            buffer: self.buffer,
            node_limit: to_usize(self.node_limit),
            storage: self.storage,
            threads: self.threads.map(to_usize),
            keep_velocity: self.field.is_some(),
            ..FlowOptions::default()
        }
    }
}

/// Runs `proppack permeability`.
///
/// # Errors
/// An unreadable pack, bad options, a lattice beyond the memory available
/// or the solver's indices (refused before it is allocated), an unstable
/// run, or an unwritable field file.
pub fn run(args: &Args) -> Result<ExitCode, CliError> {
    let (pack, _) = args.pack.read()?;
    if let Some(path) = &args.field {
        crate::input::check_folder(path)?;
    }
    let options = args.options();
    if args.richardson {
        return richardson(&pack, &options, args);
    }
    progress::install_interrupt_handler();
    let monitor = Monitor::flow(!args.quiet, args.stop_after.map(to_usize));
    let result = flow::permeability_with(&pack, &options, |p| monitor.observe_flow(p));
    monitor.finish();
    let result = result?;
    if result.status == FlowStatus::Interrupted {
        eprintln!("interrupted after {} steps in {:.2} s: no permeability", result.steps, result.seconds);
        return Ok(ExitCode::from(EXIT_INTERRUPTED));
    }
    if let (Some(path), Some(field)) = (&args.field, &result.velocity) {
        proppack_core::io::write_vti(path, &field.grid(), &field.velocity, args.vtk_encoding)?;
    }
    let mut out = std::io::stdout().lock();
    if args.json {
        writeln!(out, "{}", result.to_json()).map_err(|e| stdout_error(&e))?;
    } else {
        print_text(&mut out, &result).map_err(|e| stdout_error(&e))?;
    }
    if result.converged() {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!(
            "error: not converged after {} steps (the last estimate is not a permeability); raise --max-steps or --tolerance",
            result.steps
        );
        Ok(ExitCode::from(crate::errors::EXIT_ERROR))
    }
}

/// `--richardson`: two runs, each with its progress bar (Ctrl-C stops
/// them), then both results and the extrapolation.
fn richardson(pack: &proppack_core::Packing, options: &FlowOptions, args: &Args) -> Result<ExitCode, CliError> {
    if !args.quiet {
        eprintln!(
            "two runs: {} and {} nodes per diameter",
            values::show(options.resolution),
            values::show(options.resolution / 1.5)
        );
    }
    progress::install_interrupt_handler();
    // One bar a run, the second made when its run starts; once a run is
    // stopped (Ctrl-C), the next stops at its first look.
    let mut monitor: Option<(usize, Monitor)> = None;
    let mut stopped = false;
    let e = flow::permeability_extrapolated_with(pack, options, |run, p| {
        if stopped {
            return std::ops::ControlFlow::Break(());
        }
        if monitor.as_ref().is_none_or(|(shown, _)| *shown != run) {
            if let Some((_, done)) = monitor.take() {
                done.finish();
            }
            monitor = Some((run, Monitor::flow(!args.quiet, args.stop_after.map(to_usize))));
        }
        let flow = monitor.as_ref().map_or(std::ops::ControlFlow::Continue(()), |(_, m)| m.observe_flow(p));
        stopped = flow.is_break();
        flow
    });
    if let Some((_, done)) = monitor {
        done.finish();
    }
    let e = e?;
    if e.fine.status == FlowStatus::Interrupted || e.coarse.status == FlowStatus::Interrupted {
        eprintln!("interrupted after {} + {} steps: no permeability", e.fine.steps, e.coarse.steps);
        return Ok(ExitCode::from(EXIT_INTERRUPTED));
    }
    let mut out = std::io::stdout().lock();
    if args.json {
        writeln!(out, "{}", e.to_json()).map_err(|err| stdout_error(&err))?;
    } else {
        print_richardson(&mut out, &e).map_err(|err| stdout_error(&err))?;
    }
    if e.k.is_some() {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!(
            "error: not converged ({} after {} steps, {} after {}): no extrapolation; raise --max-steps or --tolerance",
            e.fine.status.name(),
            e.fine.steps,
            e.coarse.status.name(),
            e.coarse.steps
        );
        Ok(ExitCode::from(crate::errors::EXIT_ERROR))
    }
}

fn print_richardson(out: &mut impl Write, e: &Extrapolated) -> std::io::Result<()> {
    print_text(out, &e.fine)?;
    let (unit, axis) = (e.fine.unit.symbol(), e.fine.axis.name());
    let c = &e.coarse;
    match c.k {
        Some(k) => writeln!(
            out,
            "coarse run: k_{axis} {k:.6e} {unit}^2 at {:.3} nodes per diameter ({} steps, {:.2} s)",
            c.resolution, c.steps, c.seconds
        )?,
        None => {
            writeln!(out, "coarse run: k_{axis} none ({}) at {:.3} nodes per diameter", c.status.name(), c.resolution)?;
        }
    }
    match (e.k, e.darcy(), e.relative_error) {
        (Some(k), Some(darcy), Some(error)) => {
            writeln!(out, "extrapolated k_{axis}: {k:.6e} {unit}^2 = {darcy:.6} D")?;
            writeln!(out, "error estimate of the fine run: {:.2} %", 100.0 * error)
        }
        _ => writeln!(out, "extrapolated k_{axis}: none"),
    }
}

fn print_text(out: &mut impl Write, r: &FlowResult) -> std::io::Result<()> {
    let unit = r.unit.symbol();
    match (r.k, r.darcy()) {
        (Some(k), Some(darcy)) => writeln!(out, "permeability k_{}: {k:.6e} {unit}^2 = {darcy:.6} D", r.axis.name())?,
        _ => writeln!(out, "permeability k_{}: none ({})", r.axis.name(), r.status.name())?,
    }
    if let (Some(md_ft), Some(d_cm)) = (r.conductivity_md_ft(), r.conductivity_d_cm()) {
        writeln!(out, "conductivity k w: {md_ft:.1} mD.ft = {d_cm:.4} D.cm")?;
    }
    if let Some(e) = r.error {
        writeln!(
            out,
            "estimated error of k: {:.1} % (from the {})",
            100.0 * e.relative,
            e.basis.name().replace('_', " ")
        )?;
    }
    writeln!(out, "window porosity: {:.4} (lattice {:.4})", r.porosity, r.node_porosity)?;
    writeln!(
        out,
        "lattice: {} x {} x {} nodes ({} fluid{}), {:.3} nodes per diameter, {} walls, tau {}{}",
        r.nodes[0],
        r.nodes[1],
        r.nodes[2],
        r.fluid_nodes,
        if r.closed_nodes > 0 {
            format!(", {} more in closed pockets, left out", r.closed_nodes)
        } else {
            String::new()
        },
        r.resolution,
        r.walls.name(),
        r.tau,
        r.sample.map_or(String::new(), |s| format!(", window periodic by {}", s.name()))
    )?;
    writeln!(
        out,
        "run: {} steps ({}), {:.2} s, {:.1} MLUPS, Re {:.1e}, Ma {:.1e}",
        r.steps,
        r.status.name(),
        r.seconds,
        r.mlups,
        r.reynolds,
        r.mach
    )
}
