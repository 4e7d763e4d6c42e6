//! How the populations are stored: blocks of nodes for the threads, tiles
//! of nodes for the collision, and fp64 bits in atomics so that threads may
//! share one array without `unsafe`.

use std::collections::TryReserveError;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

use proppack_core::Real;

use crate::d3q19::Q;
use crate::plan::with_capacity;

/// Nodes of a population block: populations are stored in blocks of this many
/// nodes, direction-major inside a block (`[block][q][lane]`), so that a
/// block is one contiguous chunk for a thread and each direction streams
/// through memory.
pub(crate) const BLOCK: usize = 1024;

/// Nodes of a tile: the kernel collides this many nodes at once (one lane
/// each), and the wall links are indexed by tile. Divides [`BLOCK`].
pub(crate) const TILE: usize = 8;

const _: () = assert!(BLOCK % TILE == 0);

/// The populations of a tile of nodes, `h[q][lane]`.
pub(crate) type Tile = [[Real; TILE]; Q];

/// Index of population `q` of fluid node `node` in a population array.
#[inline]
pub(crate) const fn slot(node: usize, q: usize) -> usize {
    (node / BLOCK) * (Q * BLOCK) + q * BLOCK + node % BLOCK
}

/// `len` slots holding 0.0, or the allocation's error.
pub(crate) fn zeros(len: usize) -> Result<Vec<AtomicU64>, TryReserveError> {
    let mut out = with_capacity(len)?;
    out.extend(std::iter::repeat_with(|| AtomicU64::new(0.0f64.to_bits())).take(len));
    Ok(out)
}

/// The value in a slot (a relaxed load: a plain move).
#[inline]
pub(crate) fn load(slot: &AtomicU64) -> Real {
    Real::from_bits(slot.load(Relaxed))
}

/// Stores a value in a slot (a relaxed store: a plain move).
#[inline]
pub(crate) fn store(slot: &AtomicU64, value: Real) {
    slot.store(value.to_bits(), Relaxed);
}
