//! Helpers the integration tests that run the `ema-size` binary share.
#![allow(dead_code)] // each test crate uses its own subset

use ema_size::catalog::{Catalogs, fit};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// Runs `ema-size` with `args`.
pub fn ema_size(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ema-size"))
        .args(args)
        .output()
        .expect("ema-size runs")
}

/// A scratch folder for this test process.
pub fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ema-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// stdout and stderr.
pub fn output(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned() + &stderr(o)
}

/// The baseline FMU, written by `ema-size export` into `dir`.
pub fn exported_fmu(dir: &Path) -> PathBuf {
    let fmu = dir.join("EMA.fmu");
    let o = ema_size(&["export", "-o", fmu.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    fmu
}

/// The embedded catalogues and their fits, built once per test binary.
pub fn catalogs() -> &'static (Catalogs, fit::Fits) {
    static C: OnceLock<(Catalogs, fit::Fits)> = OnceLock::new();
    C.get_or_init(|| {
        let c = Catalogs::embedded().expect("embedded catalogues");
        let f = fit::fit(&c).expect("fits");
        (c, f)
    })
}

/// A generated document checked in at `path` (relative to the repository) must equal
/// `generated`; with `EMA_BLESS=1` in the environment it is rewritten instead.
pub fn generated_document_is_current(path: &str, generated: &str) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path);
    if std::env::var_os("EMA_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(&file, generated).unwrap();
        return;
    }
    let checked_in = std::fs::read_to_string(&file).unwrap_or_default();
    assert!(
        checked_in == generated,
        "{path} is not what its generator writes now: rewrite it with \
         `EMA_BLESS=1 cargo test --release -p ema-size --test integration` and commit it"
    );
}
