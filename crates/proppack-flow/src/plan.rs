//! The size of a lattice before it is built, and the rules that refuse it:
//! its nodes against [`FlowOptions::node_limit`] and against what the
//! solver's 32-bit indices can address, its bytes against the memory
//! available. Every large buffer of the solver is allocated through the
//! fallible helpers here, so that a lattice either runs or is refused with
//! an [`Error`], never aborts the process.

use std::collections::TryReserveError;

use proppack_core::{Error, Real};

use crate::d3q19::Q;
use crate::domain::Setup;
use crate::layout::{BLOCK, TILE, slot};
use crate::options::{FlowOptions, Storage, WallTreatment};
use crate::walls::distance::{self, BYTES_PER_GRID_CELL};
use crate::walls::{Export, Link};

/// Bytes per fluid node: one population array (in-place streaming) in the
/// precision of `storage`, the streaming table, the node index. Each
/// interpolated wall link adds 24 more (about 20 per fluid node at 12 nodes
/// per diameter), a link into a plane wall 52 (its value from the node
/// behind, double-buffered, and the hand-over entry), and the per-tile
/// indices about 1.
pub const fn bytes_per_fluid_node(storage: Storage) -> usize {
    Q * storage.bytes() + 18 * 4 + 4
}

/// Most fluid nodes a lattice may hold, 226,050,048: the streaming table
/// stores the population slots as `u32`, and populations are stored in
/// whole blocks of 1024 nodes of 19 populations each, so the last slot of
/// the last block must stay at most `u32::MAX`: 220,752 blocks. Every
/// wall-link count (at most 18 per fluid node) then fits a `u32` too.
pub const MAX_FLUID_NODES: usize = u32::MAX as usize / (Q * BLOCK) * BLOCK;

/// Most nodes a lattice box may hold, fluid and solid: a node's index in the
/// box (x fastest) is stored as `u32`.
pub const MAX_BOX_NODES: usize = (u32::MAX as usize).saturating_add(1);

const _: () = {
    assert!(slot(MAX_FLUID_NODES - 1, Q - 1) <= u32::MAX as usize);
    assert!(slot(MAX_FLUID_NODES + BLOCK - 1, Q - 1) > u32::MAX as usize);
    assert!((Q - 1) * MAX_FLUID_NODES <= u32::MAX as usize);
};

/// Bytes per node of the box held while meshing: the solid mask (1), the
/// flood fill's wrap counts (4) and the fluid id of every node (4).
const BYTES_PER_BOX_NODE: usize = 1 + 4 + 4;

/// Bytes per fluid node beyond [`bytes_per_fluid_node`]: the flood fill's
/// stack and member list while meshing (8 + 4), and where each tile's items
/// begin in the three lists of wall links and hand-overs (3 x 4 per
/// [`TILE`] nodes, rounded up).
const MESH_BYTES_PER_FLUID_NODE: usize = 12 + (3 * 4_usize).div_ceil(TILE);

/// D3Q19 links that cross a surface from one side, per unit area in node
/// spacings squared, averaged over the surface's orientation: half the sum
/// of `|c| / 2` over the 18 moving velocities (6 of length 1, 12 of length
/// `sqrt 2`).
const LINKS_PER_AREA: Real = 1.5 + 3.0 * std::f64::consts::SQRT_2;

/// The same for a plane normal to an axis: the face velocity into it and
/// the four edge velocities with a component into it.
const LINKS_PER_PLANE_AREA: Real = 5.0;

/// Bytes of a link rebuilt by the central rule: the link and its saved value.
const BYTES_PER_LINK: usize = std::mem::size_of::<Link>() + 8;

/// Bytes of a link into a plane wall: the link, what its node behind hands
/// over, its saved value and the two hand-over buffers.
const BYTES_PER_PLANE_LINK: usize = std::mem::size_of::<Link>() + std::mem::size_of::<Export>() + 3 * 8;

/// Bytes of a velocity (three fp64).
const BYTES_PER_VELOCITY: usize = 3 * 8;

/// What a lattice will hold, counted from its box and the exact porosity of
/// its window before anything of its size is allocated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Plan {
    /// Nodes in the lattice box (`usize::MAX` when their count overflows).
    pub nodes: usize,
    /// Fluid nodes expected: the box's pore fraction from the exact porosity
    /// of the window (the buffers' free fluid included) times its nodes,
    /// before closed pockets are left out.
    pub fluid: usize,
    /// Bytes of every buffer of the set-up and the run, summed (more than is
    /// held at any one time): the box's and the fluid nodes' tables, the wall
    /// links (their number estimated from the spheres' surface, six times
    /// their volume over the Sauter diameter, and the plane walls' area),
    /// and the velocity fields a run keeps.
    pub bytes: Real,
}

/// Counts the nodes and bytes of the lattice of `setup` for `options`, from
/// `porosity`, the exact porosity of the setup's window.
pub(crate) fn plan(setup: &Setup, options: &FlowOptions, porosity: Real) -> Plan {
    let domain = &setup.domain;
    let nodes = domain.n.iter().try_fold(1usize, |acc, &n| acc.checked_mul(n)).unwrap_or(usize::MAX);
    let count = nodes as Real;
    // Buffers along the flow are free fluid; mirrored windows hold the
    // window's porosity.
    let window_share = setup
        .window_layers
        .as_ref()
        .map_or(1.0, |layers| layers.len() as Real / domain.n[options.axis.index()] as Real);
    let pore_share = (1.0 - (1.0 - porosity.clamp(0.0, 1.0)) * window_share).clamp(0.0, 1.0);
    let fluid_count = (pore_share * count).ceil();
    let fluid = fluid_count as usize;
    let mut bytes = count * BYTES_PER_BOX_NODE as Real
        + distance::grid_cells(domain) as Real * BYTES_PER_GRID_CELL as Real
        + fluid_count * (bytes_per_fluid_node(options.storage) + MESH_BYTES_PER_FLUID_NODE) as Real;
    if options.walls == WallTreatment::Interpolated {
        let resolution = setup.diameter / domain.dx;
        if resolution > 0.0 {
            let surface = 6.0 * (count - fluid_count).max(0.0) / resolution;
            bytes += LINKS_PER_AREA * surface * BYTES_PER_LINK as Real;
        }
        let planes: Real = (0..3).filter(|&a| !domain.periodic[a]).map(|a| 2.0 * count / domain.n[a] as Real).sum();
        bytes += LINKS_PER_PLANE_AREA * planes * BYTES_PER_PLANE_LINK as Real;
    }
    if options.keep_velocity {
        // The field over the box, and the velocities of the two steps it is
        // the mean of and that mean, per fluid node.
        bytes += (count + 3.0 * fluid_count) * BYTES_PER_VELOCITY as Real;
    }
    if setup.window_layers.is_some() {
        bytes += fluid_count * BYTES_PER_VELOCITY as Real;
    }
    Plan { nodes, fluid, bytes }
}

impl Plan {
    /// Refuses the lattice, before anything of its size is allocated, when
    /// it has more nodes than `node_limit`, needs more bytes than
    /// `available` (`None`: not known, not checked) or has more nodes than
    /// the solver's indices address ([`check_indices`]), in that order.
    ///
    /// # Errors
    /// [`Error::TooManyNodes`], [`Error::FlowOutOfMemory`],
    /// [`Error::LatticeIndexLimit`].
    pub(crate) fn check(&self, node_limit: usize, available: Option<u64>) -> Result<(), Error> {
        if self.nodes > node_limit {
            return Err(Error::TooManyNodes { nodes: self.nodes, bytes_estimate: self.bytes, limit: node_limit });
        }
        if let Some(available) = available
            && self.bytes > available as Real
        {
            return Err(self.out_of_memory(Some(available)));
        }
        check_indices(self.nodes, self.fluid)
    }

    /// [`Error::FlowOutOfMemory`] for this lattice, with `available` bytes.
    pub(crate) fn out_of_memory(&self, available: Option<u64>) -> Error {
        Error::FlowOutOfMemory { nodes: self.nodes, fluid_nodes: self.fluid, bytes: self.bytes, available }
    }

    /// The error of a lattice whose building was refused: the allocation
    /// failure as [`Plan::out_of_memory`] with the memory available now.
    pub(crate) fn refused(&self, refusal: Refusal) -> Error {
        match refusal {
            Refusal::Memory => self.out_of_memory(available_memory()),
            Refusal::Limit(error) => error,
        }
    }
}

/// Refuses a box of `nodes` nodes, `fluid` of them fluid, that the solver's
/// 32-bit indices cannot address ([`MAX_BOX_NODES`], [`MAX_FLUID_NODES`]).
///
/// # Errors
/// [`Error::LatticeIndexLimit`].
pub(crate) fn check_indices(nodes: usize, fluid: usize) -> Result<(), Error> {
    if nodes > MAX_BOX_NODES {
        return Err(Error::LatticeIndexLimit { what: "nodes in its box", count: nodes, limit: MAX_BOX_NODES });
    }
    if fluid > MAX_FLUID_NODES {
        return Err(Error::LatticeIndexLimit { what: "fluid nodes", count: fluid, limit: MAX_FLUID_NODES });
    }
    Ok(())
}

/// Why a lattice was not built.
#[derive(Debug)]
pub(crate) enum Refusal {
    /// A buffer could not be allocated.
    Memory,
    /// A rule of the solver refused it.
    Limit(Error),
}

impl From<TryReserveError> for Refusal {
    fn from(_: TryReserveError) -> Refusal {
        Refusal::Memory
    }
}

impl From<Error> for Refusal {
    fn from(error: Error) -> Refusal {
        Refusal::Limit(error)
    }
}

/// The memory available to new allocations, in bytes: `MemAvailable` of
/// `/proc/meminfo` on Linux; `None` elsewhere or when it cannot be read.
pub(crate) fn available_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find_map(|line| line.strip_prefix("MemAvailable:"))?;
    let kib: u64 = line.trim().strip_suffix("kB")?.trim().parse().ok()?;
    kib.checked_mul(1024)
}

/// `len` copies of `value`, or the allocation's error.
pub(crate) fn filled<T: Clone>(len: usize, value: T) -> Result<Vec<T>, TryReserveError> {
    let mut out = with_capacity(len)?;
    out.resize(len, value);
    Ok(out)
}

/// An empty vector with room for exactly `len` items, or the allocation's error.
pub(crate) fn with_capacity<T>(len: usize) -> Result<Vec<T>, TryReserveError> {
    let mut out = Vec::new();
    out.try_reserve_exact(len)?;
    Ok(out)
}

/// Appends `item`, growing the vector as `push` does, or returns the
/// allocation's error.
#[inline]
pub(crate) fn push<T>(to: &mut Vec<T>, item: T) -> Result<(), TryReserveError> {
    if to.len() == to.capacity() {
        to.try_reserve(1)?;
    }
    to.push(item);
    Ok(())
}

#[cfg(test)]
mod tests {
    use proppack_core::analysis::union_porosity_in;
    use proppack_core::{Fracture, Options, Packing, Periodic, Scene, simulate};

    use super::*;
    use crate::domain;
    use crate::{FlowResult, permeability};

    /// A fracture pack of about 60 spheres of diameter 1 (walled along x and y).
    fn small_pack() -> Packing {
        simulate(&Scene::new(3.0, 3.0, 6.0, 1.0), &Options::with_seed(1)).unwrap()
    }

    /// The plan of `pack`'s lattice for `options`, as a run makes it.
    fn plan_of(pack: &Packing, options: &FlowOptions) -> Plan {
        let setup = domain::setup(pack, options).unwrap();
        let porosity = union_porosity_in(pack, &setup.region).unwrap();
        plan(&setup, options, porosity)
    }

    #[test]
    fn the_index_limit_is_the_last_whole_block_of_u32_slots() {
        assert_eq!(MAX_FLUID_NODES, 220_752 * 1024);
        assert_eq!(MAX_FLUID_NODES, 226_050_048);
        assert_eq!(MAX_BOX_NODES, 1 << 32);
        assert_eq!(check_indices(MAX_BOX_NODES, MAX_FLUID_NODES), Ok(()));
        let over = check_indices(MAX_BOX_NODES, MAX_FLUID_NODES + 1).unwrap_err();
        assert_eq!(over, Error::LatticeIndexLimit { what: "fluid nodes", count: 226_050_049, limit: 226_050_048 });
        assert_eq!(
            over.to_string(),
            "the flow lattice would have 226050049 fluid nodes, more than the 226050048 that the solver's 32-bit \
             indices can address; lower the resolution or take a smaller window"
        );
        let box_over = check_indices(MAX_BOX_NODES + 1, 0).unwrap_err().to_string();
        assert!(box_over.contains("4294967297 nodes in its box, more than the 4294967296"), "{box_over}");
    }

    #[test]
    fn a_tiny_pack_at_a_huge_resolution_is_refused_before_allocating() {
        let pack = small_pack();
        let options = FlowOptions { resolution: 3000.0, node_limit: usize::MAX, ..FlowOptions::default() };
        let plan = plan_of(&pack, &options);
        // About 3000^3 nodes per cubic diameter (the bulk window of 3 x 3 x
        // 2 diameters, mirrored), nearly half of them fluid.
        assert!(plan.nodes > 5 * 10_usize.pow(11) && plan.fluid > plan.nodes / 3, "{plan:?}");
        assert!(plan.bytes > bytes_per_fluid_node(Storage::default()) as Real * plan.fluid as Real, "{plan:?}");
        // Beyond the memory available: named with the bytes, the nodes and
        // the memory.
        let memory = plan.check(usize::MAX, Some(64 << 30)).unwrap_err();
        assert_eq!(memory, plan.out_of_memory(Some(64 << 30)));
        let text = memory.to_string();
        let fluid = format!("{:.3e} fluid nodes", plan.fluid);
        let box_nodes = format!("({:.3e} nodes in its box)", plan.nodes);
        for words in [&format!("needs about {:.3e} bytes", plan.bytes), &fluid, &box_nodes] {
            assert!(text.contains(words.as_str()), "{words:?} missing from {text}");
        }
        assert!(text.contains("; 6.872e10 bytes are available; lower the resolution"), "{text}");
        // With the memory unknown or plenty, the indices refuse it.
        for available in [None, Some(u64::MAX)] {
            let indices = plan.check(usize::MAX, available).unwrap_err();
            assert_eq!(
                indices,
                Error::LatticeIndexLimit { what: "nodes in its box", count: plan.nodes, limit: MAX_BOX_NODES }
            );
        }
        // The node limit first, with the planned bytes.
        let limit = plan.check(1000, Some(u64::MAX)).unwrap_err();
        assert_eq!(limit, Error::TooManyNodes { nodes: plan.nodes, bytes_estimate: plan.bytes, limit: 1000 });
    }

    #[test]
    fn fluid_nodes_above_the_index_limit_are_refused_in_a_box_that_fits() {
        // A slit (no spheres: every node fluid) of 256 x 1024 x 1024 nodes
        // fits the box's indices, not the slots of its 268 million fluid nodes.
        let mut slit = Packing::from_arrays(Fracture::new(1.0, 4.0, 4.0), vec![], vec![]).unwrap();
        slit.periodic = Periodic([false, true, true]);
        let options = FlowOptions { resolution: 256.0, node_limit: usize::MAX, ..FlowOptions::default() };
        let plan = plan_of(&slit, &options);
        assert_eq!((plan.nodes, plan.fluid), (1 << 28, 1 << 28));
        let error = plan.check(usize::MAX, None).unwrap_err();
        assert_eq!(error, Error::LatticeIndexLimit { what: "fluid nodes", count: 1 << 28, limit: MAX_FLUID_NODES });
    }

    #[test]
    fn the_plan_bounds_what_a_run_holds() {
        // The bytes a run reports holding (its mesh and populations) stay
        // below the plan, which also counts the box's masks and every link
        // that crosses a wall (some bounce back, unstored), but within a
        // factor of 2; the planned fluid nodes are the node porosity to a
        // few per cent.
        let pack = small_pack();
        for walls in WallTreatment::ALL {
            for keep_velocity in [false, true] {
                let options =
                    FlowOptions { resolution: 8.0, walls, keep_velocity, max_steps: 1, ..FlowOptions::default() };
                let plan = plan_of(&pack, &options);
                let result: FlowResult = permeability(&pack, &options).unwrap();
                assert_eq!(plan.nodes, result.nodes.iter().product::<usize>());
                let fluid = result.fluid_nodes + result.closed_nodes;
                let planned = plan.fluid as Real / fluid as Real;
                assert!((planned - 1.0).abs() < 0.05, "{walls:?}: {} fluid planned, {fluid} meshed", plan.fluid);
                let mut held = result.bytes as Real;
                if let Some(field) = &result.velocity {
                    held += (field.velocity.len() * BYTES_PER_VELOCITY) as Real;
                }
                let ratio = plan.bytes / held;
                assert!((1.0..2.0).contains(&ratio), "{walls:?}, velocity {keep_velocity}: {plan:?}, {held} held");
            }
        }
    }

    #[test]
    fn a_failed_allocation_is_an_error_not_an_abort() {
        // More than any address space: try_reserve refuses it without
        // asking the system.
        assert!(filled(usize::MAX / 4, 0u64).is_err());
        assert!(with_capacity::<u64>(usize::MAX / 4).is_err());
        let plan = Plan { nodes: 10, fluid: 5, bytes: 2000.0 };
        let refused = Plan { nodes: 10, fluid: 5, bytes: 2000.0 }
            .refused(Refusal::from(filled(usize::MAX / 4, 0u64).unwrap_err()));
        assert!(matches!(refused, Error::FlowOutOfMemory { nodes: 10, fluid_nodes: 5, .. }), "{refused:?}");
        assert_eq!(
            plan.out_of_memory(None).to_string(),
            "the flow lattice needs about 2.000e3 bytes for about 5.000e0 fluid nodes (1.000e1 nodes in its box); \
             the allocation failed; lower the resolution or take a smaller window"
        );
        let mut grown = Vec::new();
        for i in 0..100 {
            push(&mut grown, i).unwrap();
        }
        assert_eq!(grown, (0..100).collect::<Vec<_>>());
    }

    #[test]
    #[cfg(target_os = "linux")]
    fn linux_says_how_much_memory_is_available() {
        let bytes = available_memory().expect("MemAvailable in /proc/meminfo");
        assert!(bytes > 1 << 20 && bytes % 1024 == 0, "{bytes}");
    }
}
