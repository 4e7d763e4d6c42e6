//! Fuzzes `proppack_core::io::read_from` with Format::Csv (see ../README.md).
#![no_main]

mod common;

libfuzzer_sys::fuzz_target!(|data: &[u8]| common::run(data, proppack_core::io::Format::Csv));
