//! `cargo xtask web`: builds the browser frontend into `assets/web/`.
//!
//! 1. Compiles `dammp-web` for wasm32-unknown-unknown, size-optimised (opt-level z,
//!    LTO, one codegen unit, panic=abort, stripped) into `target/wasm`. With a rustup
//!    toolchain that has the wasm32 target it uses plain cargo; otherwise Debian's
//!    rustc-web (`/usr/bin/rustc`) with the standard library built from source.
//! 2. Generates the JavaScript glue with `wasm-bindgen-cli-support` (web target, the
//!    default module path kept so `init()` finds the .wasm next to the glue).
//! 3. Copies `web/static/` (index.html, style.css) and writes `SOURCE_HASH`, computed
//!    by `scripts/check-web-bundle.sh --print`, which CI uses to check the bundle.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

const TARGET: &str = "wasm32-unknown-unknown";
const CRATE: &str = "dammp-web";
/// Size-first release settings for the wasm module, as cargo profile overrides.
const PROFILE_ENV: [(&str, &str); 6] = [
    ("CARGO_PROFILE_RELEASE_OPT_LEVEL", "z"),
    ("CARGO_PROFILE_RELEASE_LTO", "true"),
    ("CARGO_PROFILE_RELEASE_CODEGEN_UNITS", "1"),
    ("CARGO_PROFILE_RELEASE_PANIC", "abort"),
    ("CARGO_PROFILE_RELEASE_STRIP", "true"),
    ("CARGO_PROFILE_RELEASE_DEBUG", "0"),
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the repository")
        .to_path_buf()
}

fn rustup_has_wasm() -> bool {
    Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .any(|l| l.trim() == TARGET)
        })
        .unwrap_or(false)
}

fn build_wasm(root: &Path) -> Result<PathBuf> {
    let target_dir = root.join("target/wasm");
    let mut cmd;
    if rustup_has_wasm() {
        cmd = Command::new("cargo");
        cmd.args(["build", "--release", "--target", TARGET, "-p", CRATE]);
    } else if Path::new("/usr/bin/rustc").exists() {
        // Debian's rustc-web + rust-web-src: build std for wasm from source.
        cmd = Command::new("/usr/bin/cargo");
        cmd.args([
            "build",
            "--release",
            "--target",
            TARGET,
            "-Z",
            "build-std=std,panic_abort",
            "-p",
            CRATE,
        ])
        .env("RUSTC_BOOTSTRAP", "1")
        .env("RUSTC", "/usr/bin/rustc")
        .env("CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER", "wasm-ld")
        .env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("CARGO");
    } else {
        bail!("no wasm32 toolchain: `rustup target add {TARGET}`, or install Debian's rustc-web rust-web-src lld");
    }
    cmd.arg("--target-dir").arg(&target_dir).current_dir(root);
    cmd.env("RUSTFLAGS", "").env_remove("RUSTC_WRAPPER");
    for (k, v) in PROFILE_ENV {
        cmd.env(k, v);
    }
    let status = cmd.status().context("running cargo for the wasm build")?;
    if !status.success() {
        bail!("wasm build failed");
    }
    Ok(target_dir
        .join(TARGET)
        .join("release")
        .join("dammp_web.wasm"))
}

fn bindgen(wasm: &Path, out: &Path) -> Result<()> {
    let mut b = wasm_bindgen_cli_support::Bindgen::new();
    b.input_path(wasm)
        .web(true)?
        .omit_default_module_path(false)
        .typescript(false)
        .debug(false);
    b.generate(out).context("wasm-bindgen")?;
    Ok(())
}

fn gzip_len(path: &Path) -> Result<u64> {
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("gzip -9 -c '{}' | wc -c", path.display()))
        .output()?;
    Ok(String::from_utf8_lossy(&out.stdout)
        .trim()
        .parse()
        .unwrap_or(0))
}

fn web() -> Result<()> {
    let root = root();
    let wasm = build_wasm(&root)?;
    let out = root.join("assets/web");
    std::fs::create_dir_all(&out)?;
    bindgen(&wasm, &out)?;
    for f in std::fs::read_dir(root.join("web/static"))? {
        let f = f?;
        std::fs::copy(f.path(), out.join(f.file_name()))?;
    }
    let hash = Command::new(root.join("scripts/check-web-bundle.sh"))
        .arg("--print")
        .output()?;
    if !hash.status.success() {
        bail!("source hash script failed");
    }
    std::fs::write(out.join("SOURCE_HASH"), &hash.stdout)?;
    for name in ["dammp_web_bg.wasm", "dammp_web.js"] {
        let p = out.join(name);
        let raw = std::fs::metadata(&p)?.len();
        println!("{name}: {raw} bytes raw, {} bytes gzip -9", gzip_len(&p)?);
    }
    println!("bundle written to {}", out.display());
    Ok(())
}

fn main() -> Result<()> {
    match std::env::args().nth(1).as_deref() {
        Some("web") => web(),
        _ => bail!("usage: cargo xtask web"),
    }
}
