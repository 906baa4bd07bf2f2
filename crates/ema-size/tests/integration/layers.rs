//! The import graph of `ema-size` has no circle (issue 20): read from the `crate::<module>`
//! paths of every source file (comments left out), no top-level module — a file of `src/` or
//! a folder — reaches itself through the others. The crates below (`ema-base`,
//! `ema-catalog`, `ema-case`) cannot name this one at all: Cargo enforces that.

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

#[test]
fn no_module_of_ema_size_reaches_itself_through_the_others() {
    let graph = import_graph(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    // the graph is read: the sizing uses the analysis, the workbench the sizing
    assert!(graph["sizing"].contains("analysis"), "{graph:?}");
    assert!(graph["workbench"].contains("sizing"), "{graph:?}");
    let circles: Vec<(&String, &String)> = graph
        .iter()
        .flat_map(|(m, deps)| deps.iter().map(move |d| (m, d)))
        .filter(|(m, d)| reachable(&graph, d).contains(*m))
        .collect();
    assert!(
        circles.is_empty(),
        "edges on a circle: {circles:?}\n{graph:#?}"
    );
    // and the sizing does not reach the layers above it
    let sizing = reachable(&graph, "sizing");
    for upper in ["workbench", "report", "exchange", "run", "error"] {
        assert!(
            !sizing.contains(upper),
            "sizing reaches {upper}: {sizing:?}"
        );
    }
}
