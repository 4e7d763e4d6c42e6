//! Integration tests: io on damaged and hostile input. Binary VTK files cut
//! or changed, layouts the reader refuses by name, line-numbered errors of
//! every reader, and the fuzz corpus replayed (and mutated), so that no
//! input makes a reader panic.

use std::path::{Path, PathBuf};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use proppack_core::io::{self, Format, ReadOptions, VtkEncoding, WriteOptions};
use proppack_core::{Error, Fracture, Packing, point};

use crate::io::{assert_same, small_pack, vtp_bytes, write_read};

/// Binary files cut anywhere, or with a byte of their data changed, read
/// back as an error (never a panic) or, cut only in the closing tags, as
/// the pack itself.
#[test]
fn damaged_binary_vtp_files_are_errors() {
    let pack = small_pack();
    for encoding in [VtkEncoding::Base64, VtkEncoding::Binary, VtkEncoding::Zlib] {
        let bytes = vtp_bytes(&pack, encoding);
        for cut in (0..bytes.len()).step_by(37) {
            match io::read_vtp(&bytes[..cut], &ReadOptions::default()) {
                Err(Error::Parse { .. }) => {}
                // Cut in the closing tags, or in the cell arrays, which the reader skips.
                Ok(loaded) if encoding != VtkEncoding::Base64 => assert_same(&pack, &loaded.pack, Format::Vtp),
                other => panic!("{encoding} cut at {cut} of {}: {other:?}", bytes.len()),
            }
        }
    }
    // A changed byte in a zlib block (of the radii, after their 4-word header) fails its checksum.
    let mut bytes = vtp_bytes(&pack, VtkEncoding::Zlib);
    let marker = br#"<AppendedData encoding="raw">_"#;
    let at = bytes.windows(marker.len()).position(|w| w == marker).unwrap() + marker.len() + 32 + 4;
    bytes[at] ^= 0x55;
    let err = io::read_vtp(&bytes[..], &ReadOptions::default()).unwrap_err().to_string();
    assert!(err.contains("zlib"), "{err}");
    // A radius stored as a NaN or a negative number is refused by name.
    let one = Packing::from_arrays(Fracture::new(1.0, 1.0, 1.0), vec![point(0.5, 0.5, 0.5)], vec![0.5]).unwrap();
    let bytes = vtp_bytes(&one, VtkEncoding::Binary);
    let radius = bytes.windows(8).position(|w| w == 0.5f64.to_le_bytes()).unwrap(); // the first array
    for (value, want) in [(f64::NAN, "'NaN' is not a finite number"), (-2.0, "'-2' is not a positive size")] {
        let mut bad = bytes.clone();
        bad[radius..radius + 8].copy_from_slice(&value.to_le_bytes());
        let err = io::read_vtp(&bad[..], &ReadOptions::default()).unwrap_err().to_string();
        assert!(err.contains(want) && err.contains("column radius"), "{err}");
    }
}

#[test]
fn unsupported_vtk_layouts_are_named() {
    let piece = r#"<PolyData><Piece NumberOfPoints="0"></Piece></PolyData></VTKFile>"#;
    for (root, want) in [
        (r#"compressor="vtkLZ4DataCompressor""#, "compressor 'vtkLZ4DataCompressor' is not supported"),
        (r#"header_type="UInt16""#, "header_type 'UInt16' is not UInt32 or UInt64"),
        (r#"byte_order="Middle""#, "byte_order 'Middle' is not LittleEndian or BigEndian"),
    ] {
        let text = format!(r#"<VTKFile type="PolyData" {root}>{piece}"#);
        let err = io::read_vtp(text.as_bytes(), &ReadOptions::default()).unwrap_err().to_string();
        assert!(err.starts_with(&format!("<input>:1: {want}")), "{err}");
    }
    let appended = r#"<VTKFile type="PolyData"><PolyData><Piece NumberOfPoints="1"><PointData>
<DataArray type="Float64" Name="radius" format="appended" offset="0"/></PointData></Piece></PolyData></VTKFile>"#;
    let err = io::read_vtp(appended.as_bytes(), &ReadOptions::default()).unwrap_err().to_string();
    assert_eq!(err, "<input>:2: DataArray 'radius' is appended but the file has no <AppendedData>");
    let typed = appended.replace("Float64", "String").replace(r#"appended" offset="0""#, r#"binary""#);
    let err = io::read_vtp(typed.as_bytes(), &ReadOptions::default()).unwrap_err().to_string();
    assert_eq!(err, "<input>:2: DataArray 'radius' has type 'String', not a VTK number type");
}

#[test]
fn hostile_input_gives_line_numbered_errors() {
    let cases: [(Format, &str, usize, &str); 12] = [
        (Format::Csv, "", 1, "empty file"),
        (Format::Csv, "x,y,z,r\n0,0,0,1\n0,0,0", 3, "column r is missing"),
        (Format::Csv, "x,y,r\n", 1, "no column 'z'"),
        (Format::Csv, "x,y,z,r\n1,1,1,-0.5\n", 2, "'-0.5' is not a positive size"),
        (Format::Xyz, "", 1, "empty file"),
        (Format::Xyz, "3\nProperties=pos:R:3:radius:R:1\n1 1 1 1\n", 3, "the file ends after 1 of 3 atoms"),
        (Format::Xyz, "1\nProperties=pos:R:3:radius:R:1\n1 nan 1 1\n", 3, "'nan' is not a finite number"),
        (Format::LammpsData, "", 1, "empty file"),
        (
            Format::LammpsData,
            "t\n1000000000000000000 atoms\nAtoms\n\n1 1 1 1 0 0 0\n",
            5,
            "ends after 1 of 1000000000000000000 atoms",
        ),
        (Format::LammpsData, "t\n1 atoms\nAtoms\n\n1 1 1 1 0 zero 0\n", 5, "column y: 'zero' is not a number"),
        (Format::Vtp, "", 1, "empty file"),
        (
            Format::Vtp,
            "<VTKFile type=\"PolyData\">\n<PolyData>\n<Piece NumberOfPoints=\"1\">\n",
            3,
            "ends inside <Piece>",
        ),
    ];
    for (format, text, want_line, want) in cases {
        match io::read_from(text.as_bytes(), format, &ReadOptions::default()) {
            Err(Error::Parse { path, line, message }) => {
                assert_eq!(path, "<input>");
                assert_eq!(line, want_line, "{format} {text:?}: {message}");
                assert!(message.contains(want), "{format} {text:?}: {message}");
            }
            other => panic!("{format} {text:?}: {other:?}"),
        }
    }
}

/// `fuzz/corpus/<target>/`, with the format each target reads.
fn corpus_dirs() -> Vec<(PathBuf, Format)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus");
    [
        ("read_csv", Format::Csv),
        ("read_vtp", Format::Vtp),
        ("read_lammps", Format::LammpsData),
        ("read_xyz", Format::Xyz),
    ]
    .into_iter()
    .map(|(target, format)| (root.join(target), format))
    .collect()
}

/// Every committed fuzz corpus file (valid, truncated, garbage, and any crash
/// the fuzzer found) goes through its reader without a panic; what reads
/// also writes and reads back unchanged (the fuzz targets' own property).
#[test]
fn fuzz_corpus_replays_without_panics() {
    let mut total = 0;
    let mut failures = Vec::new();
    for (dir, format) in corpus_dirs() {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|entry| entry.unwrap().path())
            .collect();
        files.sort();
        assert!(files.len() >= 5, "{}: only {} corpus files", dir.display(), files.len());
        for path in files {
            let bytes = std::fs::read(&path).unwrap();
            total += 1;
            let outcome = std::panic::catch_unwind(|| replay(&bytes, format));
            match outcome {
                Ok(Ok(())) => {}
                Ok(Err(message)) => failures.push(format!("{}: {message}", path.display())),
                Err(_) => failures.push(format!("{}: panicked", path.display())),
            }
        }
    }
    assert!(failures.is_empty(), "{} of {total} corpus files failed:\n{}", failures.len(), failures.join("\n"));
}

/// Binary VTP files (proppack's and VTK's, from the corpus) with random bytes
/// changed: the fuzz targets' property on fixed-seed mutations, so that the
/// binary decoders are exercised in every `cargo test` (the fuzzer itself
/// needs nightly tooling).
#[test]
fn mutated_binary_vtp_files_never_panic() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/read_vtp");
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut tried = 0;
    for name in
        ["valid-zlib.vtp", "valid-binary.vtp", "valid-base64.vtp", "vtk-default.vtp", "vtk-appended-raw-zlib.vtp"]
    {
        let original = std::fs::read(dir.join(name)).unwrap();
        // Anywhere past the XML declaration: tags, attributes, text and binary data.
        let start = 40;
        for _ in 0..100 {
            let mut bytes = original.clone();
            for _ in 0..rng.random_range(1..4) {
                let at = rng.random_range(start..bytes.len());
                bytes[at] = rng.random();
            }
            let outcome = std::panic::catch_unwind(|| replay(&bytes, Format::Vtp));
            assert!(matches!(outcome, Ok(Ok(()))), "{name}: {outcome:?}");
            tried += 1;
        }
    }
    assert_eq!(tried, 500);
}

/// What every fuzz target does with one input (kept in step with fuzz/fuzz_targets/).
fn replay(bytes: &[u8], format: Format) -> Result<(), String> {
    let encodings: &[VtkEncoding] = if format == Format::Vtp { &VtkEncoding::ALL } else { &[VtkEncoding::Zlib] };
    for fracture in [None, Some(Fracture::new(1.0, 2.0, 3.0))] {
        let options = ReadOptions { fracture, ..ReadOptions::default() };
        let Ok(io::Loaded { pack, .. }) = io::read_from(bytes, format, &options) else { continue };
        for &vtk_encoding in encodings {
            let write = WriteOptions { vtk_encoding, ..WriteOptions::default() };
            let again = write_read(&pack, format, &write, &ReadOptions { fracture: Some(pack.fracture), ..options })
                .map_err(|e| format!("write and read back ({vtk_encoding}): {e}"))?
                .pack;
            if again.centers != pack.centers
                || again.unit != pack.unit
                || again.periodic != pack.periodic
                || again.radii != pack.radii
                || again.rules != pack.rules
                || again.fracture != pack.fracture
            {
                return Err(format!("read back ({vtk_encoding}) differs"));
            }
        }
    }
    Ok(())
}
