//! What every target does with one input; `fuzz_corpus_replays_without_panics`
//! in crates/proppack-core/tests/suite/io_hostile.rs does the same for the committed corpus.

use proppack_core::Fracture;
use proppack_core::io::{self, Format, ReadOptions, VtkEncoding, WriteOptions};

/// Reads `data` (with and without a given box) and never panics; whatever
/// reads must write (VTP: in every encoding; CSV: with its sidecar) and read
/// back to the same arrays.
pub fn run(data: &[u8], format: Format) {
    // VTP files are written back in every encoding.
    let encodings: &[VtkEncoding] = if format == Format::Vtp { &VtkEncoding::ALL } else { &[VtkEncoding::Zlib] };
    for fracture in [None, Some(Fracture::new(1.0, 2.0, 3.0))] {
        let options = ReadOptions { fracture, ..ReadOptions::default() };
        let Ok(io::Loaded { pack, .. }) = io::read_from(data, format, &options) else { continue };
        for &vtk_encoding in encodings {
            let mut out = Vec::new();
            let write = WriteOptions { vtk_encoding, ..WriteOptions::default() };
            io::write_to(&mut out, &pack, format, &write).expect("a pack that was read can be written");
            let back = ReadOptions { fracture: Some(pack.fracture), ..options };
            // A CSV keeps its unit, box and periodic axes in its sidecar, here as JSON text.
            let again = if format == Format::Csv {
                let sidecar =
                    io::CsvSidecar::from_json(&io::CsvSidecar::of(&pack).to_json()).expect("a sidecar parses");
                io::read_csv_with_sidecar(&out[..], Some(&sidecar), &back)
            } else {
                io::read_from(&out[..], format, &back)
            };
            let again = again.expect("a written pack reads back").pack;
            assert_eq!(again.centers, pack.centers);
            assert_eq!(again.radii, pack.radii);
            assert_eq!(again.rules, pack.rules);
            assert_eq!(again.fracture, pack.fracture);
            assert_eq!((again.unit, again.periodic), (pack.unit, pack.periodic));
        }
    }
}
