//! The layering rule of ARCHITECTURE.md as a check: the domain modules (and the
//! storage below them) never name the layers above them (the command line, the HTTP
//! API, the jobs, the application layer with the throw service, the reproduction), the
//! application layer never names its adapters, and the HTTP API, the jobs and reproduce
//! reach the commands' work through the application layer, never through the command
//! line.

use std::path::{Path, PathBuf};

/// Modules (files or folders under `server/src`) that form the domain floors.
const DOMAIN: &[&str] = &[
    "config.rs",
    "kinematics",
    "planning",
    "simulation",
    "safety.rs",
    "motion.rs",
    "learning",
    "landing_model.rs",
    "generator.rs",
    "protocol.rs",
    "reality_calibration.rs",
    "store",
];

/// Modules above the domain.
const UPPER: &[&str] = &["app", "cli", "api", "jobs", "reproduce"];

/// The adapters above the application layer (`app`).
const ADAPTERS: &[&str] = &["cli", "api", "jobs", "reproduce"];

fn rust_files(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        for entry in std::fs::read_dir(path).unwrap() {
            rust_files(&entry.unwrap().path(), out);
        }
    } else if path.extension().is_some_and(|e| e == "rs") {
        out.push(path.to_path_buf());
    }
}

/// The upper modules a source text names through `crate::`, including inside a
/// grouped `use crate::{...}`.
fn upper_imports(text: &str) -> Vec<String> {
    imports_of(text, UPPER)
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
    assert_eq!(upper_imports("use crate::cli::CliError;"), ["cli"]);
    assert_eq!(
        upper_imports("use crate::{planning::X, api::Y,\n jobs};"),
        ["api", "jobs"]
    );
    assert_eq!(
        upper_imports("let e = crate::app::check_target(x);"),
        ["app"]
    );
    assert!(upper_imports("// see crate::cli::throw\nuse crate::planning::P;").is_empty());
    assert!(upper_imports("use crate::client::X; use crate::apis;").is_empty());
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
fn domain_modules_never_import_an_upper_layer() {
    let (checked, found) = violations(DOMAIN, UPPER);
    assert!(checked > 40, "only {checked} files checked");
    assert!(
        found.is_empty(),
        "domain modules import upper layers:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_application_layer_never_imports_its_adapters() {
    let (checked, found) = violations(&["app"], ADAPTERS);
    assert!(checked >= 2, "only {checked} files checked");
    assert!(
        found.is_empty(),
        "the application layer imports an adapter:\n{}",
        found.join("\n")
    );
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
