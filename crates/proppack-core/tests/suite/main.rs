//! Integration tests of proppack-core, one binary (see ../../../../shared conventions).
//! Every test that builds a packing calls `proppack_core::check` on it.

mod analysis;
mod io;
mod packing;
