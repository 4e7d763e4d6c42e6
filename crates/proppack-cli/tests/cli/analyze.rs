//! `proppack analyze`: porosity, permeability, conductivity, coordination.

use crate::{proppack, small_pack, temp};

#[test]
fn analyze_prints_porosity_permeability_and_coordination() {
    let dir = temp();
    small_pack(dir.path(), "pack.vtp");
    let run = proppack(dir.path(), &["analyze", "pack.vtp"]).expect(0);
    for word in ["pack.vtp:", "whole box", "bulk", "Kozeny-Carman", " D (", "mD.ft", "D.cm", "coordination", "mean"] {
        assert!(run.stdout.contains(word), "{word}: {}", run.stdout);
    }
}

#[test]
fn analyze_json_is_the_full_report() {
    let dir = temp();
    small_pack(dir.path(), "pack.csv");
    let args = ["analyze", "pack.csv", "--box", "3", "3", "3", "--json", "--profile-bin", "0.1", "--unit", "m"];
    let json = proppack(dir.path(), &args).expect(0).json();
    assert_eq!(json["fracture"]["width"], 3.0);
    assert_eq!(json["length_unit"], "metre");
    let whole = json["porosity"]["whole_box"].as_f64().unwrap();
    assert!(whole > 0.3 && whole < 0.7, "{whole}");
    assert_eq!(json["profiles"]["x"]["porosity"].as_array().unwrap().len(), 30);
    assert!(json["count"].as_u64().unwrap() > 50);
}

#[test]
fn analyze_plots_the_profiles() {
    let dir = temp();
    small_pack(dir.path(), "pack.csv");
    let run = proppack(dir.path(), &["analyze", "pack.csv", "--plot", "profile.png"]).expect(0);
    assert!(run.stdout.contains("wrote profile.png"), "{}", run.stdout);
    let bytes = std::fs::read(dir.path().join("profile.png")).unwrap();
    assert!(bytes.starts_with(b"\x89PNG"));
    let run = proppack(dir.path(), &["analyze", "pack.csv", "--plot", "profile.svg"]).expect(2);
    assert!(run.stderr.contains("must be a .png file"), "{}", run.stderr);
}
