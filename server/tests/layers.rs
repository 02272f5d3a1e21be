//! The layering rule of ARCHITECTURE.md as a check. Between crates Cargo enforces it
//! once the manifests say it: every workspace crate depends only on crates of lower
//! layers (nothing upward, nothing sideways), and clap is the binary's alone (the
//! application layer derives its parsers only under the binary's `cli` feature).
//! Inside the binary, the HTTP API, the jobs and reproduce reach the commands' work
//! through the application layer, never through the command line.

use std::path::{Path, PathBuf};

/// The workspace's crates by layer, bottom up: a crate may depend only on crates of a
/// lower layer.
const LAYERS: &[(&str, &str, usize)] = &[
    ("shared", "dammp-shared", 0),
    ("learn", "dammp-learn", 1),
    ("store", "dammp-store", 1),
    ("vision", "dammp-vision", 1),
    ("web", "dammp-web", 1),
    ("core", "dammp-core", 2),
    ("app", "dammp-app", 3),
    ("server", "dammp-server", 4),
    ("tests", "dammp-tests", 5),
];

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The `dammp-*` crates and clap among a manifest's dependencies (all kinds), with
/// whether each is optional.
fn dependencies(dir: &str) -> Vec<(String, bool, &'static str)> {
    let path = workspace().join(dir).join("Cargo.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let manifest: toml::Table = toml::from_str(&text).unwrap();
    let mut found = Vec::new();
    for kind in ["dependencies", "dev-dependencies", "build-dependencies"] {
        let Some(deps) = manifest.get(kind).and_then(|d| d.as_table()) else {
            continue;
        };
        for (name, spec) in deps {
            if name.starts_with("dammp-") || name == "clap" {
                let optional = spec
                    .as_table()
                    .and_then(|t| t.get("optional"))
                    .and_then(|o| o.as_bool())
                    .unwrap_or(false);
                found.push((name.clone(), optional, kind));
            }
        }
    }
    found
}

#[test]
fn every_crate_depends_only_on_lower_layers() {
    let members: toml::Table =
        toml::from_str(&std::fs::read_to_string(workspace().join("Cargo.toml")).unwrap()).unwrap();
    let listed: Vec<&str> = members["workspace"]["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    for dir in &listed {
        assert!(
            LAYERS.iter().any(|(d, _, _)| d == dir),
            "workspace member {dir} has no layer"
        );
    }
    let rank = |name: &str| LAYERS.iter().find(|(_, n, _)| *n == name).map(|l| l.2);
    let mut edges = 0;
    for (dir, name, layer) in LAYERS {
        for (dep, _, kind) in dependencies(dir) {
            if dep == "clap" {
                continue;
            }
            let r = rank(&dep).unwrap_or_else(|| panic!("{name} depends on unknown {dep}"));
            assert!(
                r < *layer,
                "{name} (layer {layer}) depends on {dep} (layer {r}) in [{kind}]"
            );
            edges += 1;
        }
    }
    assert!(edges >= 10, "only {edges} crate dependencies seen");
}

#[test]
fn clap_is_the_binarys_alone() {
    for (dir, name, _) in LAYERS {
        for (dep, optional, kind) in dependencies(dir) {
            if dep != "clap" || kind != "dependencies" {
                continue;
            }
            let allowed = *dir == "server" || (*dir == "app" && optional);
            assert!(allowed, "{name} depends on clap (optional: {optional})");
        }
    }
}

fn rust_files(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        for entry in std::fs::read_dir(path).unwrap() {
            rust_files(&entry.unwrap().path(), out);
        }
    } else if path.extension().is_some_and(|e| e == "rs") {
        out.push(path.to_path_buf());
    }
}

/// The modules of `of` a source text names through `crate::`.
fn imports_of(text: &str, of: &[&str]) -> Vec<String> {
    let mut found = Vec::new();
    let code: String = text
        .lines()
        .filter(|l| {
            let t = l.trim_start();
            !t.starts_with("//")
        })
        .collect::<Vec<_>>()
        .join("\n");
    let mut rest = code.as_str();
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        let names: Vec<&str> = if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            group[..end]
                .split(',')
                .map(|p| p.trim().split("::").next().unwrap_or("").trim())
                .collect()
        } else {
            vec![rest
                .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                .next()
                .unwrap_or("")]
        };
        for n in names {
            if of.contains(&n) {
                found.push(n.to_string());
            }
        }
    }
    found
}

#[test]
fn the_detector_sees_plain_and_grouped_imports_and_skips_comments() {
    let cli = |t: &str| imports_of(t, &["cli", "api"]);
    assert_eq!(cli("use crate::cli::CliError;"), ["cli"]);
    assert_eq!(cli("use crate::{jobs::X, api::Y,\n cli};"), ["api", "cli"]);
    assert!(cli("// see crate::cli::throw\nuse dammp_app::Progress;").is_empty());
    assert!(cli("use crate::client::X; use crate::apis;").is_empty());
}

/// Every file under `modules` that names one of `forbidden`.
fn violations(modules: &[&str], forbidden: &[&str]) -> (usize, Vec<String>) {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut found = Vec::new();
    let mut checked = 0;
    for module in modules {
        let path = src.join(module);
        assert!(path.exists(), "module {module} is missing");
        let mut files = Vec::new();
        rust_files(&path, &mut files);
        for f in files {
            checked += 1;
            let text = std::fs::read_to_string(&f).unwrap();
            for m in imports_of(&text, forbidden) {
                found.push(format!(
                    "{} imports crate::{m}",
                    f.strip_prefix(&src).unwrap().display()
                ));
            }
        }
    }
    (checked, found)
}

#[test]
fn the_http_api_the_jobs_and_reproduce_never_import_the_command_line() {
    let (checked, found) = violations(&["api", "jobs", "reproduce"], &["cli"]);
    assert!(checked >= 15, "only {checked} files checked");
    assert!(
        found.is_empty(),
        "an adapter imports the command line:\n{}",
        found.join("\n")
    );
}

/// The places in `text` (code, not comments) that name the SQLite store itself: its
/// type, its constructor or the SQLite crate.
fn sqlite_names(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        for name in ["dammp_store::Store", "Store::open", "rusqlite"] {
            let hits = code.match_indices(name).any(|(i, _)| {
                // `dammp_store::Store` must not match `dammp_store::StoreError`.
                !code[i + name.len()..].starts_with(|c: char| c.is_alphanumeric() || c == '_')
            });
            if hits {
                found.push(format!("line {}: {name}", n + 1));
            }
        }
        let grouped = code.contains("use dammp_store::{")
            && code
                .split(['{', '}', ',', ' '])
                .any(|item| item.trim() == "Store");
        if grouped {
            found.push(format!("line {}: Store in an import list", n + 1));
        }
    }
    found
}

#[test]
fn the_store_detector_sees_the_type_and_not_its_neighbours() {
    assert_eq!(sqlite_names("use dammp_store::Store;").len(), 1);
    assert_eq!(sqlite_names("let s = Store::open(d)?;").len(), 1);
    assert_eq!(sqlite_names("use dammp_store::{Storage, Store};").len(), 1);
    assert!(sqlite_names("use dammp_store::{StoreError, Storage};").is_empty());
    assert!(sqlite_names("use dammp_store::StoreError;").is_empty());
    assert!(sqlite_names("// Store::open was here").is_empty());
}

#[test]
fn the_app_and_the_binary_reach_records_through_the_storage_interface() {
    let mut found = Vec::new();
    let mut checked = 0;
    for dir in ["app/src", "server/src"] {
        let mut files = Vec::new();
        rust_files(&workspace().join(dir), &mut files);
        for f in files {
            checked += 1;
            let text = std::fs::read_to_string(&f).unwrap();
            for hit in sqlite_names(&text) {
                found.push(format!("{}: {hit}", f.display()));
            }
        }
    }
    assert!(checked >= 60, "only {checked} files checked");
    assert!(
        found.is_empty(),
        "the SQLite store named outside dammp-store (use dammp_store::open and \
         &dyn Storage):\n{}",
        found.join("\n")
    );
}
