//! Design-space studies through the binary: sharded sweeps and their merge.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::common::ema_size;

fn ok(args: &[&str]) -> String {
    let o = ema_size(args);
    assert!(
        o.status.success(),
        "ema-size {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ema-studies-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The baseline FMU, exported once per test binary.
fn fmu() -> &'static Path {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let p = temp("fmu").join("EMA.fmu");
        ok(&["export", "-o", p.to_str().unwrap()]);
        p
    })
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Every file of `a` has a byte-identical twin in `b` and the two hold the same names.
fn same_files(a: &Path, b: &Path) {
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(a), names(b), "{} vs {}", a.display(), b.display());
    for n in names(a) {
        let (x, y) = (
            std::fs::read(a.join(&n)).unwrap(),
            std::fs::read(b.join(&n)).unwrap(),
        );
        assert!(
            x == y,
            "{n} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

const GRID: [&str; 4] = [
    "--temperature=-55degC:70degC:4",
    "--voltage",
    "250:280:3",
    "--load-fraction=-1:1:3",
];

fn sweep(extra: &[&str], out: &Path) -> String {
    let mut args = vec!["sweep", s(fmu())];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--out", s(out)]);
    ok(&args)
}

#[test]
fn merged_shards_equal_the_unsharded_sweep_byte_for_byte() {
    for (name, spec) in [
        ("grid", GRID.to_vec()),
        (
            "sample",
            vec![
                "--temperature=-55degC:70degC:2",
                "--voltage",
                "250:280:2",
                "--samples",
                "23",
                "--seed",
                "7",
            ],
        ),
    ] {
        let full = temp(&format!("{name}-full"));
        sweep(&spec, &full);
        let rows = std::fs::read_to_string(full.join("sweep.csv"))
            .unwrap()
            .lines()
            .count()
            - 1;
        assert!(rows == 36 || rows == 23, "{rows}");
        for n in [1usize, 2, 5, 7] {
            let parts = temp(&format!("{name}-parts-{n}"));
            // shards in reverse order, each on one thread: neither order nor threads matter
            for k in (1..=n).rev() {
                let mut args = spec.clone();
                let shard = format!("{k}/{n}");
                args.extend_from_slice(&["--shard", &shard, "--jobs", "1"]);
                let said = sweep(&args, &parts);
                assert!(said.contains(&format!("shard {k}/{n}")), "{said}");
            }
            let merged = temp(&format!("{name}-merged-{n}"));
            let said = ok(&["merge", s(&parts), "--out", s(&merged)]);
            assert!(
                said.contains(&format!("merged {n} shards ({rows} runs)")),
                "{said}"
            );
            same_files(&full, &merged);
        }
    }
}

#[test]
fn merge_refuses_missing_foreign_and_conflicting_shards() {
    let parts = temp("refuse");
    for k in [1, 3] {
        sweep(
            &[GRID.as_slice(), &["--shard", &format!("{k}/3")]].concat(),
            &parts,
        );
    }
    let out = temp("refuse-out");
    let o = ema_size(&["merge", s(&parts), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("missing shard(s) 2/3"), "{e}");

    // shard 2 of another grid: a different fingerprint
    let other = temp("refuse-other");
    sweep(
        &[
            "--temperature=-55degC:70degC:4",
            "--voltage",
            "250:270:3",
            "--load-fraction=-1:1:3",
            "--shard",
            "2/3",
        ],
        &other,
    );
    let o = ema_size(&["merge", s(&parts), s(&other), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("not shards of one study: fingerprint"), "{e}");

    // the right shard 2 twice (a retried task in two folders): kept once
    let twin = temp("refuse-twin");
    sweep(&[GRID.as_slice(), &["--shard", "2/3"]].concat(), &parts);
    sweep(
        &[GRID.as_slice(), &["--shard", "2/3", "--jobs", "1"]].concat(),
        &twin,
    );
    let said = ok(&["merge", s(&parts), s(&twin), "--out", s(&out)]);
    assert!(said.contains("merged 3 shards (36 runs)"), "{said}");

    // a tampered twin is a conflict, not a silent pick
    let path = twin.join("sweep-shard-2-of-3.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let at = text.find("\"values\":[\"").unwrap() + 11;
    let tampered = format!("{}9{}", &text[..at], &text[at..]);
    std::fs::write(&path, tampered).unwrap();
    let o = ema_size(&["merge", s(&parts), s(&twin), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("both hold shard 2/3 but differ"));

    // not a shard at all
    let junk = parts.join("junk-shard-1-of-1.json");
    std::fs::write(&junk, "{}").unwrap();
    let o = ema_size(&["merge", s(&junk), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not an ema-size shard file"));
}

#[test]
fn a_shard_leaves_no_temporary_file_and_check_needs_the_whole_study() {
    let parts = temp("atomic");
    sweep(&[GRID.as_slice(), &["--shard", "1/2"]].concat(), &parts);
    let names: Vec<String> = std::fs::read_dir(&parts)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["sweep-shard-1-of-2.json"]);
    let o = ema_size(
        &[
            &["sweep", s(fmu())],
            GRID.as_slice(),
            &["--shard", "1/2", "--check", "--out", s(&parts)],
        ]
        .concat(),
    );
    assert_eq!(o.status.code(), Some(2), "--check with --shard is refused");
    let o = ema_size(
        &[
            &["sweep", s(fmu())],
            GRID.as_slice(),
            &["--shard", "3/2", "--out", s(&parts)],
        ]
        .concat(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--shard 3/2"));
}

#[test]
fn shards_of_one_fmu_copied_to_each_worker_merge() {
    // shards run by hand on machines that each hold their own copy of the FMU (no
    // --target-label): the copies are one target (the fingerprint does not hold where the
    // FMU or its case was read from), so the shards merge
    let parts = temp("copies");
    for k in [1, 2] {
        let copy = temp(&format!("copies-worker-{k}")).join("EMA.fmu");
        std::fs::copy(fmu(), &copy).unwrap();
        let mut args = vec!["sweep", s(&copy)];
        args.extend_from_slice(&GRID);
        let shard = format!("{k}/2");
        args.extend_from_slice(&["--shard", &shard, "--out", s(&parts)]);
        ok(&args);
    }
    let out = temp("copies-out");
    ok(&["merge", s(&parts), "--out", s(&out)]);
    assert!(out.join("sweep.csv").exists());
}
