//! Integration tests: packing.
