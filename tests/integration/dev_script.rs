//! `./dev` looks for libclang where bindgen (clang-sys with runtime linking) looks, so a
//! machine that has only `libclang-cpp.so.*` gets libclang-dev installed instead of a bindgen
//! panic. The probe runs against fake trees (`DEV_ROOT` prefixes the system directories).

use std::path::{Path, PathBuf};
use std::process::Command;

/// A fresh fake root holding the given files (paths relative to the root).
fn fake_tree(name: &str, files: &[&str]) -> PathBuf {
    let root = std::env::temp_dir().join(format!("ema-dev-probe-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    for f in files {
        let path = root.join(f);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, b"").unwrap();
    }
    std::fs::create_dir_all(&root).unwrap();
    root
}

/// `./dev find-libclang` with `DEV_ROOT = root`: what it printed, or None when it found none.
fn probe(root: &Path, libclang_path: Option<&Path>) -> Option<String> {
    let dev = Path::new(env!("CARGO_MANIFEST_DIR")).join("dev");
    let mut cmd = Command::new("bash");
    cmd.arg(dev).arg("find-libclang").env("DEV_ROOT", root);
    for var in [
        "LIBCLANG_PATH",
        "LD_LIBRARY_PATH",
        "LIBRARY_PATH",
        "LLVM_CONFIG_PATH",
    ] {
        cmd.env_remove(var);
    }
    if let Some(p) = libclang_path {
        cmd.env("LIBCLANG_PATH", p);
    }
    let out = cmd.output().expect("bash runs");
    out.status
        .success()
        .then(|| String::from_utf8(out.stdout).unwrap().trim().to_owned())
}

#[test]
fn libclang_cpp_alone_is_not_libclang() {
    let root = fake_tree("cpp-only", &["usr/lib/x86_64-linux-gnu/libclang-cpp.so.14"]);
    assert_eq!(probe(&root, None), None);
}

#[test]
fn the_names_bindgen_loads_are_found() {
    for (name, file) in [
        ("plain", "usr/lib/x86_64-linux-gnu/libclang.so"),
        ("versioned", "usr/lib/x86_64-linux-gnu/libclang-14.so"),
        ("suffixed", "usr/lib/llvm-14/lib/libclang.so.1"),
        ("both", "usr/lib/llvm-14/lib/libclang-14.so.1"),
        ("local", "usr/local/lib/libclang.so.17"),
    ] {
        let root = fake_tree(name, &["usr/lib/x86_64-linux-gnu/libclang-cpp.so.14", file]);
        let found = probe(&root, None).unwrap_or_else(|| panic!("{file} not found"));
        assert_eq!(Path::new(&found), root.join(file), "{name}");
    }
}

#[test]
fn libclang_path_is_the_only_place_searched_when_set() {
    let root = fake_tree(
        "env",
        &["usr/lib/libclang.so", "opt/llvm/libclang-cpp.so.14"],
    );
    assert_eq!(probe(&root, Some(&root.join("opt/llvm"))), None);
    let root = fake_tree("env-ok", &["opt/llvm/libclang.so.18"]);
    let found = probe(&root, Some(&root.join("opt/llvm"))).expect("found in LIBCLANG_PATH");
    assert_eq!(Path::new(&found), root.join("opt/llvm/libclang.so.18"));
}
