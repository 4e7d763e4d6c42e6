//! The core is built in floors (DESIGN.md, "The house: crates and floors"):
//! every `crate::` path in a module's code names its own floor or one below,
//! and no modules import each other in a circle; lib.rs has at most two
//! public modules (`analysis` and `io`). The floor list is read from DESIGN.md, where it is
//! written once.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

fn core_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The floors, from the numbered list between `<!-- floors -->` and
/// `<!-- /floors -->` in DESIGN.md: module name -> floor.
fn floors() -> BTreeMap<String, usize> {
    let design = fs::read_to_string(core_dir().join("../../DESIGN.md")).expect("DESIGN.md");
    let start = design.find("<!-- floors -->").expect("DESIGN.md has a <!-- floors --> list");
    let end = design.find("<!-- /floors -->").expect("DESIGN.md closes the list with <!-- /floors -->");
    let mut floors = BTreeMap::new();
    let mut floor = None;
    for line in design[start..end].lines() {
        if let Some((number, rest)) = line.split_once(". ")
            && let Ok(n) = number.trim().parse::<usize>()
        {
            floor = Some(n);
            // The modules are the backticked names before the colon.
            let names = rest.split(':').next().unwrap_or_default();
            for name in names.split('`').skip(1).step_by(2) {
                assert!(floors.insert(name.to_owned(), n).is_none(), "{name} is on two floors");
            }
        }
    }
    assert!(floor.is_some() && floors.len() > 10, "no floors read from DESIGN.md: {floors:?}");
    floors
}

/// The top-level modules declared in lib.rs, and the module each of the
/// root's re-exported names comes from (`pub use pack::{Packing, ...}`).
fn lib_modules_and_reexports() -> (BTreeSet<String>, BTreeMap<String, String>) {
    let lib = fs::read_to_string(core_dir().join("src/lib.rs")).unwrap();
    let mut modules = BTreeSet::new();
    let mut reexports = BTreeMap::new();
    // Statement by statement: a `pub use` may span lines.
    let code: String = code_lines(&lib).collect::<Vec<_>>().join(" ");
    for statement in code.split(';').map(|s| s.split_whitespace().collect::<Vec<_>>().join(" ")) {
        // After any attribute (`#[cfg(...)] pub mod convert`).
        let statement = statement.rsplit("] ").next().unwrap_or(&statement).trim();
        if let Some(rest) = statement.strip_prefix("pub mod ").or_else(|| statement.strip_prefix("mod ")) {
            modules.insert(rest.trim().to_owned());
        } else if let Some(rest) = statement.strip_prefix("pub use ") {
            let (module, names) = rest.split_once("::").expect("pub use module::...");
            let names = names.trim().trim_start_matches('{').trim_end_matches('}');
            for name in names.split(',').map(str::trim).filter(|n| !n.is_empty()) {
                reexports.insert(name.to_owned(), module.to_owned());
            }
        }
    }
    (modules, reexports)
}

/// The lines of Rust source that are code: comment lines (doc comments with
/// their intra-doc links included) and trailing `//` comments dropped.
fn code_lines(text: &str) -> impl Iterator<Item = &str> {
    text.lines().filter(|line| !line.trim_start().starts_with("//")).map(|line| match line.find(" // ") {
        Some(at) => &line[..at],
        None => line,
    })
}

/// The first segment of each path after `crate::` in `code`: `crate::io::X`
/// gives `io`, `crate::{Error, pack::Wall}` gives `Error` and `pack`.
fn crate_paths(code: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("crate::") {
        rest = &rest[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // The group up to its matching brace; its items at depth 0.
            let mut depth = 0usize;
            let mut item_start = true;
            for (i, ch) in group.char_indices() {
                match ch {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        rest = &group[i..];
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => item_start = true,
                    c if item_start && (c.is_alphanumeric() || c == '_') => {
                        found.push(identifier(&group[i..]));
                        item_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            found.push(identifier(rest));
        }
    }
    found
}

fn identifier(text: &str) -> String {
    text.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect()
}

/// Every `.rs` file under `dir`, with the top-level module it belongs to.
fn sources(dir: &Path) -> Vec<(String, PathBuf)> {
    let mut files = Vec::new();
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            let mut stack = vec![path];
            while let Some(dir) = stack.pop() {
                for entry in fs::read_dir(dir).unwrap() {
                    let path = entry.unwrap().path();
                    if path.is_dir() {
                        stack.push(path);
                    } else if path.extension().is_some_and(|e| e == "rs") {
                        files.push((name.clone(), path));
                    }
                }
            }
        } else if path.extension().is_some_and(|e| e == "rs") && name != "lib" {
            files.push((name, path));
        }
    }
    files.sort();
    files
}

/// Depth-first search from `module`; panics on a module met again on its own path.
fn visit(
    module: &str,
    edges: &BTreeMap<String, BTreeSet<String>>,
    path: &mut Vec<String>,
    done: &mut BTreeSet<String>,
) {
    if done.contains(module) {
        return;
    }
    if let Some(at) = path.iter().position(|m| m == module) {
        panic!("modules import each other in a circle: {} -> {module}", path[at..].join(" -> "));
    }
    path.push(module.to_owned());
    for next in edges.get(module).into_iter().flatten() {
        visit(next, edges, path, done);
    }
    path.pop();
    done.insert(module.to_owned());
}

#[test]
fn no_floor_imports_from_a_floor_above_and_no_module_circle() {
    let floors = floors();
    let (modules, reexports) = lib_modules_and_reexports();
    // One public path per item: at most two public namespaces, the rest
    // private modules whose items lib.rs re-exports.
    let lib = fs::read_to_string(core_dir().join("src/lib.rs")).unwrap();
    let public: Vec<&str> = code_lines(&lib).filter(|l| l.trim_start().starts_with("pub mod ")).collect();
    assert!(public.len() <= 2, "more than two public modules in lib.rs: {public:?}");
    // Every module of lib.rs is on exactly one floor, and the list names no other.
    assert_eq!(modules, floors.keys().cloned().collect::<BTreeSet<_>>(), "lib.rs's modules against DESIGN.md's floors");

    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut wrong = Vec::new();
    for (module, path) in sources(&core_dir().join("src")) {
        let text = fs::read_to_string(&path).unwrap();
        let code: String = code_lines(&text).collect::<Vec<_>>().join("\n");
        for first in crate_paths(&code) {
            let target = if modules.contains(&first) {
                first
            } else if let Some(module) = reexports.get(&first) {
                module.clone()
            } else {
                panic!("{}: crate::{first} is neither a module nor a re-export of lib.rs", path.display());
            };
            if target == module {
                continue;
            }
            if floors[&target] > floors[&module] {
                wrong.push(format!(
                    "{} (floor {}) uses crate::{target} (floor {})",
                    path.strip_prefix(core_dir()).unwrap().display(),
                    floors[&module],
                    floors[&target]
                ));
            }
            edges.entry(module.clone()).or_default().insert(target);
        }
    }
    assert!(wrong.is_empty(), "imports from a floor above:\n{}", wrong.join("\n"));

    // No circle: a depth-first search finds no module on its own path.
    let mut done = BTreeSet::new();
    for module in &modules {
        visit(module, &edges, &mut Vec::new(), &mut done);
    }
}

#[test]
fn the_path_reader_sees_groups_and_skips_comments() {
    assert_eq!(crate_paths("use crate::io::Num;"), ["io"]);
    assert_eq!(crate_paths("use crate::{Error, pack::{Packing, Rule}, math};"), ["Error", "pack", "math"]);
    assert_eq!(crate_paths("let x = crate::math::Num(1.0); crate::check(&p)"), ["math", "check"]);
    let text = "/// [`crate::io`]\n//! crate::flow\nuse crate::units::LengthUnit; // crate::io\n";
    let code: Vec<&str> = code_lines(text).collect();
    assert_eq!(crate_paths(&code.join("\n")), ["units"]);
}
