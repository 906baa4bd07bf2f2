//! The import graphs of `ema-size` and `ema-sizing` have no circle (issue 20): read from the
//! `crate::<module>` paths of every source file (comments left out), no top-level module — a
//! file of `src/` or a folder — reaches itself through the others. The crates below
//! (`ema-base`, `ema-catalog`, `ema-case`, `ema-sizing`) cannot name a crate above them at
//! all: Cargo enforces that.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// module → the other top-level modules its files name.
fn import_graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path.strip_prefix(src).unwrap();
            let first = rel
                .components()
                .next()
                .unwrap()
                .as_os_str()
                .to_string_lossy();
            let module = first.trim_end_matches(".rs").to_string();
            let text = std::fs::read_to_string(&path).unwrap();
            let deps = graph.entry(module.clone()).or_default();
            for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
                for (at, _) in line.match_indices("crate::") {
                    let name: String = line[at + "crate::".len()..]
                        .chars()
                        .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                        .collect();
                    if !name.is_empty() && name != module {
                        deps.insert(name);
                    }
                }
            }
        }
    }
    graph
}

/// The modules reachable from `from` (not counting `from` unless through a circle).
fn reachable(graph: &BTreeMap<String, BTreeSet<String>>, from: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut stack: Vec<&str> = graph
        .get(from)
        .into_iter()
        .flatten()
        .map(|s| s.as_str())
        .collect();
    while let Some(m) = stack.pop() {
        if seen.insert(m.to_string()) {
            stack.extend(graph.get(m).into_iter().flatten().map(|s| s.as_str()));
        }
    }
    seen
}

/// The edges of `graph` that lie on a circle.
fn circles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<(&String, &String)> {
    graph
        .iter()
        .flat_map(|(m, deps)| deps.iter().map(move |d| (m, d)))
        .filter(|(m, d)| reachable(graph, d).contains(*m))
        .collect()
}

fn src(krate: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(krate)
        .join("src")
}

/// `krate`'s graph, which must have no circle and hold `edges` (so it was read).
fn circle_free(krate: &str, edges: &[(&str, &str)]) -> BTreeMap<String, BTreeSet<String>> {
    let graph = import_graph(&src(krate));
    for (from, to) in edges {
        assert!(
            graph[*from].contains(*to),
            "{krate}: {from} -> {to}: {graph:?}"
        );
    }
    let on_circles = circles(&graph);
    assert!(
        on_circles.is_empty(),
        "{krate}: edges on a circle: {on_circles:?}\n{graph:#?}"
    );
    graph
}

#[test]
fn no_module_of_the_sizing_crates_reaches_itself_through_the_others() {
    let sizing = circle_free(
        "ema-sizing",
        &[("sizing", "analysis"), ("frequency", "analysis")],
    );
    assert!(!reachable(&sizing, "analysis").contains("sizing"));
    let report = circle_free(
        "ema-report",
        &[
            ("exchange", "fmu_package"),
            ("exchange", "report"),
            ("compare", "report"),
        ],
    );
    for lower in ["fmu_package", "report"] {
        let reached = reachable(&report, lower);
        assert!(
            !reached.contains("exchange"),
            "{lower} reaches exchange: {reached:?}"
        );
    }
    circle_free("ema-size", &[("run", "workbench"), ("error", "workbench")]);
}
