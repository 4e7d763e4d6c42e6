//! How the populations are stored: blocks of nodes for the threads, tiles
//! of nodes for the collision, and the bits of fp32 or fp64 values in
//! atomics ([`Slot`]) so that threads may share one array without `unsafe`.

use std::collections::TryReserveError;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering::Relaxed};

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

/// A stored value: an fp64 (`AtomicU64`) or an fp32 (`AtomicU32`), read
/// and written as fp64. Relaxed loads and stores are plain moves; the
/// arithmetic is always in fp64, only storage rounds (to nearest) with fp32.
pub(crate) trait Slot: Send + Sync {
    /// A slot holding 0.0.
    fn zero() -> Self;
    /// The value (a relaxed load).
    fn get(&self) -> Real;
    /// Stores `value` (a relaxed store).
    fn set(&self, value: Real);
    /// The value, through exclusive access.
    fn get_mut(&mut self) -> Real;
    /// Stores `value`, through exclusive access.
    fn set_mut(&mut self, value: Real);
}

impl Slot for AtomicU64 {
    #[inline]
    fn zero() -> Self {
        AtomicU64::new(0.0f64.to_bits())
    }
    #[inline]
    fn get(&self) -> Real {
        Real::from_bits(self.load(Relaxed))
    }
    #[inline]
    fn set(&self, value: Real) {
        self.store(value.to_bits(), Relaxed);
    }
    #[inline]
    fn get_mut(&mut self) -> Real {
        Real::from_bits(*AtomicU64::get_mut(self))
    }
    #[inline]
    fn set_mut(&mut self, value: Real) {
        *AtomicU64::get_mut(self) = value.to_bits();
    }
}

impl Slot for AtomicU32 {
    #[inline]
    fn zero() -> Self {
        AtomicU32::new(0.0f32.to_bits())
    }
    #[inline]
    fn get(&self) -> Real {
        Real::from(f32::from_bits(self.load(Relaxed)))
    }
    #[inline]
    fn set(&self, value: Real) {
        self.store((value as f32).to_bits(), Relaxed);
    }
    #[inline]
    fn get_mut(&mut self) -> Real {
        Real::from(f32::from_bits(*AtomicU32::get_mut(self)))
    }
    #[inline]
    fn set_mut(&mut self, value: Real) {
        *AtomicU32::get_mut(self) = (value as f32).to_bits();
    }
}

/// `len` slots holding 0.0, or the allocation's error.
pub(crate) fn zeros<S: Slot>(len: usize) -> Result<Vec<S>, TryReserveError> {
    let mut out = with_capacity(len)?;
    out.extend(std::iter::repeat_with(S::zero).take(len));
    Ok(out)
}

/// The value in a slot (a relaxed load: a plain move).
#[inline]
pub(crate) fn load<S: Slot>(slot: &S) -> Real {
    slot.get()
}

/// Stores a value in a slot (a relaxed store: a plain move).
#[inline]
pub(crate) fn store<S: Slot>(slot: &S, value: Real) {
    slot.set(value);
}
