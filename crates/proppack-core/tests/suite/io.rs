//! Integration tests: io. Round trips of every format (a simulated pack and
//! hand-made extreme values), files by path and files of other tools; the
//! helpers here are shared with `io_hostile` (damaged and hostile input,
//! the fuzz corpus) and `io_liggghts` (a LIGGGHTS run from a data file).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use proppack_core::io::{self, Format, LammpsOptions, ReadOptions, ReadWarning, VtkEncoding, WriteOptions};
use proppack_core::point;
use proppack_core::{Error, Fracture, LengthUnit, Options, Packing, Periodic, Rule, Scene, check, simulate};

/// The small pack of these tests (about 100 spheres), checked.
pub(crate) fn small_pack() -> Packing {
    let pack = simulate(&Scene::new(3.0, 3.0, 4.0, 0.6), &Options::with_seed(1)).unwrap();
    check(&pack).unwrap();
    assert!(pack.len() > 50, "{} spheres", pack.len());
    pack
}

/// A pack of extreme but valid values, with every rule; not a physical pack.
fn extreme_pack() -> Packing {
    let values =
        [1e-300, -0.0, 0.0, 1e300, 5e-324, -5e-324, f64::MIN_POSITIVE, 0.1 + 0.2, 1.0 / 3.0, -1e300, 123_456.789];
    let centers: Vec<_> = (0..values.len())
        .map(|i| point(values[i], values[(i + 3) % values.len()], values[(i + 7) % values.len()]))
        .collect();
    let radii: Vec<f64> =
        (0..values.len()).map(|i| [1e-300, 1e300, 5e-324, 0.3, 2.0 / 3.0, f64::MAX / 2.0, 1e-5, 1e16][i % 8]).collect();
    let mut pack = Packing::from_arrays(Fracture::new(1e300, 1e-300, 2.5), centers, radii).unwrap();
    pack.rules = (0..pack.len()).map(|i| Rule::ALL[i % Rule::ALL.len()]).collect();
    pack
}

/// Bit-for-bit equality of box, centres, radii, rules, unit and periodic axes.
pub(crate) fn assert_same(a: &Packing, b: &Packing, format: Format) {
    let bits = |p: &Packing| -> Vec<[u64; 4]> {
        p.centers
            .iter()
            .zip(&p.radii)
            .map(|(c, r)| [c.x.to_bits(), c.y.to_bits(), c.z.to_bits(), r.to_bits()])
            .collect()
    };
    let sides = |f: &Fracture| f.size().map(f64::to_bits);
    assert_eq!(sides(&a.fracture), sides(&b.fracture), "{format}: box");
    assert_eq!(bits(a), bits(b), "{format}: centres and radii");
    assert_eq!(a.rules, b.rules, "{format}: rules");
    assert_eq!((a.unit, a.periodic), (b.unit, b.periodic), "{format}: unit and periodic axes");
}

/// The pack of a read that must need no assumption.
fn quiet(loaded: io::Loaded) -> Packing {
    assert_eq!(loaded.warnings, [], "a file written by proppack records everything");
    loaded.pack
}

/// Writes `pack` to memory in `format` and reads it back: a CSV with its
/// sidecar, which goes through its JSON text.
pub(crate) fn write_read(
    pack: &Packing,
    format: Format,
    write: &WriteOptions,
    read: &ReadOptions,
) -> Result<io::Loaded, Error> {
    let mut bytes = Vec::new();
    io::write_to(&mut bytes, pack, format, write)?;
    if format == Format::Csv {
        let sidecar = io::CsvSidecar::from_json(&io::CsvSidecar::of(pack).to_json())?;
        io::read_csv_with_sidecar(&bytes[..], Some(&sidecar), read)
    } else {
        io::read_from(&bytes[..], format, read)
    }
}

fn round_trip(pack: &Packing, format: Format, fracture: Option<Fracture>) -> Packing {
    let read = ReadOptions { fracture, ..ReadOptions::default() };
    quiet(write_read(pack, format, &WriteOptions::default(), &read).unwrap_or_else(|e| panic!("{format}: {e}")))
}

#[test]
fn every_format_records_the_unit_and_the_periodic_axes() {
    for unit in LengthUnit::ALL {
        for periodic in ["", "x", "yz", "xyz"] {
            let mut pack = small_pack().in_unit(unit);
            pack.periodic = Periodic::from_name(periodic).unwrap();
            for format in Format::ALL {
                if format == Format::LammpsData && unit.decimal_exponent().is_none() {
                    continue; // data files convert between metric units only
                }
                assert_same(&pack, &round_trip(&pack, format, None), format);
            }
        }
    }
}

#[test]
fn a_given_unit_converts_a_file_and_names_the_unit_of_one_without() {
    let pack = small_pack();
    let metres = pack.clone().in_unit(LengthUnit::Metre);
    let as_metres = ReadOptions { unit: Some(LengthUnit::Metre), ..ReadOptions::default() };
    for format in Format::ALL {
        let back = quiet(write_read(&pack, format, &WriteOptions::default(), &as_metres).unwrap());
        // Converted by the one rule, exact decimal shifts, whatever the format.
        assert_same(&metres, &back, format);
    }
    // A file without a unit: taken to be in the given one, else in mm with a warning.
    let text = "x,y,z,r\n1,1,1,1\n";
    let plain = io::read_csv(text.as_bytes(), &ReadOptions::default()).unwrap();
    assert_eq!(plain.warnings, [ReadWarning::NoUnit { assumed: LengthUnit::Millimetre }]);
    assert_eq!(
        plain.warnings[0].to_string(),
        "the file records no length unit; its lengths are taken to be in mm (give the unit to say otherwise)"
    );
    assert_eq!(plain.pack.unit, LengthUnit::Millimetre);
    let given = io::read_csv(text.as_bytes(), &as_metres).unwrap();
    assert_eq!((given.warnings.len(), given.pack.unit, given.pack.radii[0]), (0, LengthUnit::Metre, 1.0));
}

#[test]
fn every_format_round_trips_a_simulated_pack() {
    let pack = small_pack();
    for format in Format::ALL {
        // Every format restores the box it stored.
        let back = round_trip(&pack, format, None);
        assert_eq!(back.fracture, pack.fracture, "{format}");
        assert_same(&pack, &back, format);
        assert_eq!(back.summary.count, pack.len());
    }
}

#[test]
fn every_format_round_trips_extreme_values() {
    let pack = extreme_pack();
    for format in Format::ALL {
        assert_same(&pack, &round_trip(&pack, format, None), format);
    }
}

/// A VTP file of `pack` in `encoding`.
pub(crate) fn vtp_bytes(pack: &Packing, encoding: VtkEncoding) -> Vec<u8> {
    let mut bytes = Vec::new();
    io::write_vtp(&mut bytes, pack, encoding).unwrap();
    bytes
}

#[test]
fn every_vtk_encoding_round_trips_bit_for_bit() {
    let mut periodic = small_pack().in_unit(LengthUnit::Micrometre);
    periodic.periodic = Periodic::from_name("xz").unwrap();
    let empty = Packing::from_arrays(Fracture::new(1.0, 2.0, 3.0), Vec::new(), Vec::new()).unwrap();
    for pack in [small_pack(), extreme_pack(), periodic, empty] {
        for encoding in VtkEncoding::ALL {
            let bytes = vtp_bytes(&pack, encoding);
            let back = quiet(
                io::read_vtp(&bytes[..], &ReadOptions::default())
                    .unwrap_or_else(|e| panic!("{encoding}: {e}\n{}", String::from_utf8_lossy(&bytes))),
            );
            assert_same(&pack, &back, Format::Vtp);
            let appended = bytes.windows(14).any(|w| w == b"<AppendedData ");
            assert_eq!(appended, matches!(encoding, VtkEncoding::Binary | VtkEncoding::Zlib), "{encoding}");
            assert_eq!(
                bytes.windows(21).any(|w| w == b"vtkZLibDataCompressor"),
                encoding == VtkEncoding::Zlib,
                "{encoding}"
            );
        }
    }
    // The default is zlib, and its file is the smallest of a real pack.
    let pack = small_pack();
    let mut default = Vec::new();
    io::write_to(&mut default, &pack, Format::Vtp, &WriteOptions::default()).unwrap();
    assert_eq!(default, vtp_bytes(&pack, VtkEncoding::Zlib));
    let sizes = VtkEncoding::ALL.map(|e| vtp_bytes(&pack, e).len());
    assert!(sizes[3] < sizes[2] && sizes[2] < sizes[1] && sizes[1] < sizes[0], "{sizes:?}");
}

/// Files written by VTK's own `vtkXMLPolyDataWriter` in each of its modes
/// (fuzz/make_vtk_corpus.py) hold three spheres with values exact in Float32.
#[test]
fn files_written_by_vtk_read_exactly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/read_vtp");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_str().unwrap().starts_with("vtk-"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 10, "{files:?}");
    for path in files {
        let loaded = io::read(&path, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        let pack = loaded.pack;
        assert_eq!(pack.centers, [point(0.5, 0.5, 0.5), point(1.5, 0.5, 0.5), point(0.25, 1.75, 0.5)], "{path:?}");
        assert_eq!(pack.radii, [0.5, 0.5, 0.25], "{path:?}");
        assert_eq!(pack.rules, [Rule::from_code(1).unwrap(), Rule::from_code(2).unwrap(), Rule::from_code(3).unwrap()]);
        assert_eq!(pack.fracture, Fracture::new(2.0, 2.0, 1.0), "{path:?}: the inferred box");
        assert_eq!(loaded.warnings, [ReadWarning::NoUnit { assumed: LengthUnit::Millimetre }]);
    }
}

#[test]
fn lammps_units_convert_exactly_both_ways() {
    for pack_unit in LengthUnit::METRIC {
        let pack = small_pack().in_unit(pack_unit);
        for file_unit in LengthUnit::METRIC {
            let lammps = LammpsOptions { file_unit, density: 2.65 };
            let mut bytes = Vec::new();
            io::write_lammps(&mut bytes, &pack, &lammps).unwrap();
            let text = String::from_utf8(bytes).unwrap();
            assert!(
                text.lines().next().unwrap().contains(&format!("lengths in {file_unit} (the pack's {pack_unit} ")),
                "{text}"
            );
            // The title names both units, so a reader with default options gets them right.
            let back = quiet(io::read_lammps(text.as_bytes(), &ReadOptions::default()).unwrap());
            assert_same(&pack, &back, Format::LammpsData);
        }
    }
    let pack = small_pack();
    // The default file is in metres: a 3 mm wide box is 0.003 m.
    let mut bytes = Vec::new();
    io::write_lammps(&mut bytes, &pack, &LammpsOptions::default()).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    assert!(text.contains("\n0 3e-3 xlo xhi\n0 3e-3 ylo yhi\n0 4e-3 zlo zhi\n"), "{text}");
    let first_atom = text.lines().find(|l| l.starts_with("1 1 ")).unwrap();
    let d: f64 = first_atom.split_whitespace().nth(2).unwrap().parse().unwrap();
    assert!((d - 6e-4).abs() < 1e-15, "{first_atom}");
    // A file from another tool without the title's unit: `file_unit` says it.
    let foreign = "LIGGGHTS data\n1 atoms\n0 2 xlo xhi\n0 2 ylo yhi\n0 2 zlo zhi\nAtoms\n\n1 1 2 2.65 1 1 1\n";
    let cm = ReadOptions {
        lammps: LammpsOptions { file_unit: LengthUnit::Centimetre, ..LammpsOptions::default() },
        ..ReadOptions::default()
    };
    let loaded = io::read_lammps(foreign.as_bytes(), &cm).unwrap();
    assert_eq!(loaded.warnings, [ReadWarning::NoUnit { assumed: LengthUnit::Centimetre }]);
    let read = loaded.pack;
    assert_eq!((read.unit, read.fracture), (LengthUnit::Millimetre, Fracture::new(20.0, 20.0, 20.0)));
    assert_eq!((read.centers[0], read.radii[0]), (point(10.0, 10.0, 10.0), 10.0));
}

#[test]
fn files_by_path_pick_the_format_and_name_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let pack = small_pack();
    for (name, format) in [
        ("a.csv", Format::Csv),
        ("b.vtp", Format::Vtp),
        ("c.data", Format::LammpsData),
        ("d.LMP", Format::LammpsData),
        ("e.xyz", Format::Xyz),
    ] {
        let path = dir.path().join(name);
        assert_eq!(Format::from_path(&path).unwrap(), format);
        io::write(&path, &pack).unwrap();
        let loaded = io::read(&path, &ReadOptions::default()).unwrap();
        assert!(!loaded.box_inferred, "{name}");
        assert_same(&pack, &quiet(loaded), format);
    }
    // A box given to the reader wins over the file's.
    let other = Fracture::new(9.0, 9.0, 9.0);
    assert_eq!(io::read(&dir.path().join("b.vtp"), &ReadOptions::with_box(other)).unwrap().pack.fracture, other);
    // A CSV without a sidecar (another program's) has no box: the reader
    // infers the smallest box at the origin holding every sphere.
    let foreign = dir.path().join("foreign.csv");
    std::fs::copy(dir.path().join("a.csv"), &foreign).unwrap();
    let loaded = io::read(&foreign, &ReadOptions::default()).unwrap();
    assert!(loaded.box_inferred);
    assert_eq!(loaded.warnings, [ReadWarning::NoUnit { assumed: LengthUnit::Millimetre }]);
    let inferred = loaded.pack.fracture;
    for (axis, side) in inferred.size().into_iter().enumerate() {
        let max = pack.centers.iter().zip(&pack.radii).map(|(c, r)| c[axis] + r).fold(0.0, f64::max);
        assert_eq!(side, max);
        assert!(side <= pack.fracture.size()[axis]);
    }

    let unknown = dir.path().join("pack.txt");
    let e = io::write(&unknown, &pack).unwrap_err().to_string();
    assert!(e.contains("extension '.txt' is not a known pack format"), "{e}");
    assert!(!unknown.exists());
    let missing = dir.path().join("missing.csv");
    assert!(matches!(io::read(&missing, &ReadOptions::default()), Err(Error::File { .. })));
    std::fs::write(dir.path().join("bad.xyz"), "1\nProperties=pos:R:3:radius:R:1\n0 0 zzz 1\n").unwrap();
    match io::read(&dir.path().join("bad.xyz"), &ReadOptions::default()) {
        Err(Error::Parse { path, line, message }) => {
            assert!(path.ends_with("bad.xyz"), "{path}");
            assert_eq!((line, message.as_str()), (3, "column z: 'zzz' is not a number"));
        }
        other => panic!("{other:?}"),
    }
}

/// A CSV file by path: the header first, the unit, box and axes in
/// `<file>.json`; an older file with the comment line still reads; a bad
/// or stale sidecar is an error naming it and the field.
#[test]
fn csv_files_start_with_the_header_and_keep_the_rest_in_a_sidecar() {
    let dir = tempfile::tempdir().unwrap();
    let mut pack = small_pack().in_unit(LengthUnit::Micrometre);
    pack.periodic = Periodic::from_name("xz").unwrap();
    let path = dir.path().join("pack.csv");
    io::write(&path, &pack).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("x,y,z,r,rule\n"), "{}", &text[..40]);
    assert_eq!(text.lines().count(), pack.len() + 1);
    assert!(!text.contains('#'));
    let sidecar_path = dir.path().join("pack.csv.json");
    assert_eq!(io::CsvSidecar::path_for(&path), sidecar_path);
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&sidecar_path).unwrap()).unwrap();
    let [w, h, l] = pack.fracture.size();
    assert_eq!(
        json,
        serde_json::json!({
            "format": "proppack-csv", "version": 1, "unit": "um", "box": [w, h, l],
            "periodic": [true, false, true], "spheres": pack.len(),
            "rules": Rule::ALL.map(Rule::name),
        })
    );
    let loaded = io::read(&path, &ReadOptions::default()).unwrap();
    assert!(!loaded.box_inferred);
    assert_same(&pack, &quiet(loaded), Format::Csv);

    // An older file: the comment line before the header, no sidecar.
    let old = dir.path().join("old.csv");
    let sides = pack.fracture.size().map(|x| proppack_core::Num(x).to_string()).join(",");
    std::fs::write(&old, format!("# proppack: unit=um periodic=xz box={sides}\n{text}")).unwrap();
    assert_same(&pack, &quiet(io::read(&old, &ReadOptions::default()).unwrap()), Format::Csv);
    // With a sidecar that agrees, too; one that does not names the field.
    std::fs::copy(&sidecar_path, dir.path().join("old.csv.json")).unwrap();
    assert_same(&pack, &quiet(io::read(&old, &ReadOptions::default()).unwrap()), Format::Csv);
    std::fs::write(&old, format!("# proppack: unit=mm periodic=xz box={sides}\n{text}")).unwrap();
    let e = io::read(&old, &ReadOptions::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("{}.json: field unit: um disagrees with the CSV's comment line, which says unit=mm", old.display())
    );

    // A malformed sidecar, or one of another pack: typed errors on the sidecar's path.
    let sidecar_error = |json: &str| {
        std::fs::write(&sidecar_path, json).unwrap();
        match io::read(&path, &ReadOptions::default()) {
            Err(Error::Sidecar { path, field, message }) => {
                assert_eq!(Path::new(&path), sidecar_path);
                (field, message)
            }
            other => panic!("{json}: {other:?}"),
        }
    };
    let good = io::CsvSidecar::of(&pack).to_json();
    assert_eq!(
        sidecar_error("{\"format\": "),
        (None, "not valid JSON (EOF while parsing a value at line 1 column 11)".to_owned())
    );
    assert_eq!(sidecar_error(&good.replace("\"um\"", "\"parsec\"")).0, Some("unit"));
    assert_eq!(sidecar_error(&good.replace("\"version\": 1", "\"version\": 7")).0, Some("version"));
    let (field, message) = sidecar_error(&good.replace(&format!("\"spheres\": {}", pack.len()), "\"spheres\": 3"));
    assert_eq!(field, Some("spheres"));
    assert!(message.starts_with(&format!("3 spheres, but the CSV holds {}", pack.len())), "{message}");
    // A sidecar that cannot be read (a folder) is a file error naming it.
    std::fs::remove_file(&sidecar_path).unwrap();
    std::fs::create_dir(&sidecar_path).unwrap();
    match io::read(&path, &ReadOptions::default()) {
        Err(Error::File { path, .. }) => assert_eq!(Path::new(&path), sidecar_path),
        other => panic!("{other:?}"),
    }
    // ... and so is one that cannot be written.
    match io::write(&path, &pack) {
        Err(Error::File { path, .. }) => assert_eq!(Path::new(&path), sidecar_path),
        other => panic!("{other:?}"),
    }
}

#[test]
fn writers_refuse_packs_they_could_not_read_back() {
    let mut pack = small_pack();
    pack.radii[3] = f64::NAN;
    for format in Format::ALL {
        let e = io::write_to(&mut Vec::new(), &pack, format, &WriteOptions::default()).unwrap_err();
        assert!(matches!(e, Error::InvalidSphere { index: 3, .. }), "{format}: {e}");
    }
    let mut short = small_pack();
    short.rules.pop();
    assert!(matches!(io::write_csv(&mut Vec::new(), &short), Err(Error::LengthMismatch { name: "rules", .. })));
    // A data file stores diameters: 2r must be finite.
    let mut huge = small_pack();
    huge.radii[0] = f64::MAX;
    let e = io::write_lammps(&mut Vec::new(), &huge, &LammpsOptions::default()).unwrap_err();
    assert!(matches!(e, Error::InvalidSphere { index: 0, .. }), "{e}");
    let bad_density = LammpsOptions { density: 0.0, ..LammpsOptions::default() };
    let e = io::write_lammps(&mut Vec::new(), &small_pack(), &bad_density).unwrap_err();
    assert!(matches!(e, Error::InvalidParameter { name: "density", .. }), "{e:?}");
    assert_eq!(e.to_string(), "density 0 is invalid: must be greater than 0");
}

#[test]
fn files_of_other_tools_read_and_check() {
    // A plain CSV from elsewhere: no rule column, so rules are `Imported`
    // and `check` finds the supports from the contacts.
    let pack = small_pack();
    let mut text = String::from("radius,z,x,y,id\n");
    for (i, (c, r)) in pack.centers.iter().zip(&pack.radii).enumerate() {
        writeln!(text, "{r},{},{},{},{i}", c.z, c.x, c.y).unwrap();
    }
    let read = io::read_csv(text.as_bytes(), &ReadOptions::with_box(pack.fracture)).unwrap().pack;
    assert!(read.rules.iter().all(|&r| r == Rule::Imported));
    assert_eq!(read.centers, pack.centers);
    check(&read).unwrap();
}
