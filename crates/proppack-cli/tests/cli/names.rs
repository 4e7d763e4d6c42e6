//! Every choice the CLI offers comes from one of the core's name tables:
//! no clap value enum or literal list of names in the CLI's source, and each
//! choice flag refuses a name outside the table with the core's list.

use proppack_core::Basis;
use proppack_core::analysis::Axis;
use proppack_core::io::VtkEncoding;
use proppack_core::{ColorBy, View};
use proppack_core::{ConcentrationUnit, MaterialPreset, TopRule};
use proppack_flow::{Sample, Storage, WallTreatment};

use crate::{proppack, temp};

#[test]
fn the_cli_source_holds_no_name_table_of_its_own() {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    for entry in std::fs::read_dir(&src).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.trim_start();
            if code.starts_with("//") {
                continue;
            }
            let what = format!("{}:{}: {line}", path.display(), n + 1);
            // A clap value enum spells its choices as Rust variants; a literal
            // list spells them as strings: both copy a core table.
            assert!(!code.contains("ValueEnum") && !code.contains("value_enum"), "{what}");
            assert!(!code.contains("PossibleValuesParser::new([") && !code.contains("value_parser = [\""), "{what}");
        }
    }
}

/// The names of `all`, by `name`.
fn names<T: Copy>(all: &[T], name: fn(T) -> &'static str) -> Vec<&'static str> {
    all.iter().map(|&t| name(t)).collect()
}

#[test]
fn every_choice_flag_refuses_a_name_with_the_cores_list() {
    let dir = temp();
    // (arguments before the flag, the flag, the core's names): the file
    // need not exist, since clap checks values before the command runs.
    let cases: Vec<(&[&str], &str, Vec<&str>)> = vec![
        (&["permeability", "none.csv"], "--axis", Axis::NAMES.to_vec()),
        (&["permeability", "none.csv"], "--boundary", WallTreatment::NAMES.to_vec()),
        (&["permeability", "none.csv"], "--sample", Sample::NAMES.to_vec()),
        (&["permeability", "none.csv"], "--storage", Storage::NAMES.to_vec()),
        (&["permeability", "none.csv"], "--vtk-encoding", VtkEncoding::NAMES.to_vec()),
        (&["render", "none.csv"], "--view", names(&View::ALL, View::name)),
        (&["render", "none.csv"], "--color", names(&ColorBy::ALL, ColorBy::name)),
        (&["simulate"], "--top", TopRule::NAMES.to_vec()),
        (&["simulate"], "--concentration-unit", ConcentrationUnit::NAMES.to_vec()),
        (&["simulate"], "--material", MaterialPreset::NAMES.to_vec()),
        (&["simulate"], "--size-basis", Basis::NAMES.to_vec()),
    ];
    for (before, flag, expected) in cases {
        let mut args = before.to_vec();
        args.extend([flag, "no-such-name"]);
        let run = proppack(dir.path(), &args);
        assert_eq!(run.code, Some(2), "{args:?}: {}", run.stderr);
        let listed = expected.join(", ");
        assert!(run.stderr.contains(&listed), "{args:?}: {} does not list {listed}", run.stderr);
    }
}
