//! The architecture keeps its shape (issue 13): the crates depend on each other only
//! downward, with the layers named in DESIGN.md; no module imports a sibling that imports
//! it back (directly or round a longer loop); no source file is over 600 lines but the
//! per-ISA kernels. Read from `cargo metadata` and from the sources themselves.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Each workspace crate's normal (non-dev, non-build) dependencies among the workspace's
/// own crates.
fn workspace_dependencies() -> BTreeMap<String, BTreeSet<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(workspace_root())
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: Value = serde_json::from_slice(&out.stdout).expect("metadata is JSON");
    let packages = meta["packages"].as_array().expect("packages");
    let ours: BTreeSet<String> = packages
        .iter()
        .filter_map(|p| p["name"].as_str().map(String::from))
        .collect();
    packages
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .expect("dependencies")
                .iter()
                .filter(|d| d["kind"].is_null())
                .filter_map(|d| d["name"].as_str())
                .filter(|n| ours.contains(*n))
                .map(String::from)
                .collect();
            (p["name"].as_str().unwrap_or_default().to_string(), deps)
        })
        .collect()
}

#[test]
fn crates_depend_only_downward_and_agents_know_no_map_env_or_replay() {
    let deps = workspace_dependencies();
    let of = |name: &str| deps.get(name).cloned().unwrap_or_default();
    for forbidden in [
        "rlpath-map",
        "rlpath-env",
        "rlpath-replay",
        "rlpath-planners",
    ] {
        assert!(
            !of("rlpath-agents").contains(forbidden),
            "rlpath-agents depends on {forbidden}: {:?}",
            of("rlpath-agents")
        );
    }
    for forbidden in ["rlpath-planners", "rlpath-experiment", "rlpath-report"] {
        assert!(
            !of("rlpath-train").contains(forbidden),
            "rlpath-train depends on {forbidden}: {:?}",
            of("rlpath-train")
        );
    }
    assert!(!of("rlpath-experiment").contains("rlpath-report"));
    assert!(of("rlpath-core").is_empty(), "{:?}", of("rlpath-core"));
    // Downward only: the layers in order; a crate may use any crate of a lower layer.
    let layers = [
        vec!["rlpath-core", "rlpath-map"],
        vec!["rlpath-planners", "rlpath-env"],
        // rlpath-worlds: map families (core, map, planners); train and above may use it.
        vec!["rlpath-replay", "rlpath-agents", "rlpath-worlds"],
        vec!["rlpath-train"],
        vec!["rlpath-experiment"],
        vec!["rlpath-report"],
        vec!["rlpath", "rlpath-bench", "rlpath-python"],
    ];
    let layer = |name: &str| {
        layers
            .iter()
            .position(|l| l.contains(&name))
            .unwrap_or_else(|| panic!("{name} is in no layer of this test: add it"))
    };
    for (name, ds) in &deps {
        for d in ds {
            assert!(
                layer(d) < layer(name) || (name == "rlpath-map" && d == "rlpath-core"),
                "{name} depends on {d}, which is not below it"
            );
        }
    }
    assert_eq!(deps.len(), layers.iter().map(Vec::len).sum::<usize>());
}

/// A crate's modules: module path (`["files", "rundir"]`) to its file.
fn modules(src: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("src dir") {
            let p = entry.expect("entry").path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            if p.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            let rel = p.strip_prefix(src).expect("under src");
            let mut path: Vec<String> = rel
                .iter()
                .map(|c| c.to_string_lossy().trim_end_matches(".rs").to_string())
                .collect();
            if matches!(
                path.last().map(String::as_str),
                Some("mod" | "lib" | "main")
            ) {
                path.pop();
            }
            out.insert(path, p);
        }
    }
    out
}

/// `src` without comments and string contents (roughly: enough to read paths).
fn code_only(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    let b = src.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                i += 1;
            }
            i += 2;
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if b[i] == b'\'' && b.get(i + 2) == Some(&b'\'') {
            // A char literal such as '{': skipped, lifetimes are left alone.
            i += 3;
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

/// The full paths named by a `use` tree (`a::{b, c::d}` -> `a::b`, `a::c::d`).
fn expand_use(tree: &str) -> Vec<Vec<String>> {
    fn split_top(s: &str) -> Vec<&str> {
        let (mut depth, mut start, mut parts) = (0, 0, Vec::new());
        for (i, c) in s.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    parts.push(&s[start..i]);
                    start = i + 1;
                }
                _ => {}
            }
        }
        parts.push(&s[start..]);
        parts
    }
    let tree: String = tree.chars().filter(|c| !c.is_whitespace()).collect();
    let mut out = Vec::new();
    for part in split_top(&tree) {
        if part.is_empty() {
            continue;
        }
        if let Some(open) = part.find('{') {
            let prefix: Vec<String> = part[..open]
                .trim_end_matches("::")
                .split("::")
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect();
            let inner = &part[open + 1..part.len() - 1];
            for sub in expand_use(inner) {
                let mut p = prefix.clone();
                if sub != ["self"] {
                    p.extend(sub);
                }
                out.push(p);
            }
        } else {
            let path = part.split("as").next().unwrap_or(part);
            out.push(
                path.split("::")
                    .filter(|s| !s.is_empty() && *s != "*")
                    .map(String::from)
                    .collect(),
            );
        }
    }
    out
}

/// Paths a module's code names: every `use` tree, and every `crate::`, `super::` or
/// `self::` path elsewhere. `(path, is_pub_use)`.
fn named_paths(code: &str) -> Vec<(Vec<String>, bool)> {
    let mut out = Vec::new();
    let mut rest = code;
    let mut outside_use = String::new();
    while let Some(at) = rest.find("use ") {
        let before = &rest[..at];
        let starts_item = before
            .chars()
            .rev()
            .find(|c| !c.is_whitespace())
            .is_none_or(|c| matches!(c, ';' | '}' | '{' | ')' | ']'));
        let is_pub = before.trim_end().ends_with("pub") || before.trim_end().ends_with(')');
        let Some(end) = rest[at..].find(';') else {
            break;
        };
        if starts_item || is_pub {
            outside_use.push_str(before);
            for p in expand_use(&rest[at + 4..at + end]) {
                out.push((p, is_pub));
            }
        } else {
            outside_use.push_str(&rest[..at + 4]);
            rest = &rest[at + 4..];
            continue;
        }
        rest = &rest[at + end + 1..];
    }
    outside_use.push_str(rest);
    let bytes = outside_use.as_bytes();
    for prefix in ["crate::", "super::", "self::"] {
        let mut from = 0;
        while let Some(i) = outside_use[from..].find(prefix) {
            let start = from + i;
            from = start + prefix.len();
            if start > 0 && (bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'_') {
                continue;
            }
            let end = outside_use[start..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .map_or(outside_use.len(), |e| start + e);
            out.push((
                outside_use[start..end]
                    .split("::")
                    .filter(|s| !s.is_empty())
                    .map(String::from)
                    .collect(),
                false,
            ));
        }
    }
    out
}

struct Crate {
    modules: BTreeMap<Vec<String>, PathBuf>,
    /// Per module: the paths it names, and its re-exports (`pub use`) by exported name.
    paths: BTreeMap<Vec<String>, Vec<Vec<String>>>,
    reexports: BTreeMap<Vec<String>, BTreeMap<String, Vec<String>>>,
}

impl Crate {
    fn read(src: &Path) -> Self {
        let modules = modules(src);
        let mut paths = BTreeMap::new();
        let mut reexports = BTreeMap::new();
        for (m, file) in &modules {
            let code = code_only(&std::fs::read_to_string(file).expect("source"));
            let named = named_paths(&code);
            let mut re = BTreeMap::new();
            for (p, is_pub) in &named {
                if let (true, Some(last)) = (*is_pub, p.last()) {
                    re.insert(last.clone(), p.clone());
                }
            }
            paths.insert(m.clone(), named.into_iter().map(|(p, _)| p).collect());
            reexports.insert(m.clone(), re);
        }
        Self {
            modules,
            paths,
            reexports,
        }
    }

    /// The module `path`, named in module `from`, refers to (`None`: another crate).
    fn resolve(&self, from: &[String], path: &[String], depth: usize) -> Option<Vec<String>> {
        let mut cur: Vec<String> = from.to_vec();
        let mut segs = path;
        match segs.first().map(String::as_str) {
            Some("crate") => {
                cur.clear();
                segs = &segs[1..];
            }
            Some("self") => segs = &segs[1..],
            Some("super") => {
                while segs.first().map(String::as_str) == Some("super") {
                    cur.pop();
                    segs = &segs[1..];
                }
            }
            Some(first) => {
                let mut child = cur.clone();
                child.push(first.to_string());
                if !self.modules.contains_key(&child) {
                    return None;
                }
            }
            None => return None,
        }
        for s in segs {
            let mut child = cur.clone();
            child.push(s.clone());
            if self.modules.contains_key(&child) {
                cur = child;
                continue;
            }
            if depth < 8 {
                if let Some(target) = self.reexports.get(&cur).and_then(|r| r.get(s)) {
                    if target.as_slice() != path {
                        return self.resolve(&cur, target, depth + 1);
                    }
                }
            }
            break;
        }
        Some(cur)
    }

    /// Sibling edges: for each parent module, which child uses which other child.
    fn sibling_edges(&self) -> BTreeMap<Vec<String>, BTreeSet<(String, String)>> {
        let mut edges: BTreeMap<Vec<String>, BTreeSet<(String, String)>> = BTreeMap::new();
        for (m, named) in &self.paths {
            for p in named {
                let Some(t) = self.resolve(m, p, 0) else {
                    continue;
                };
                let common = m.iter().zip(&t).take_while(|(a, b)| a == b).count();
                if common < m.len() && common < t.len() {
                    edges
                        .entry(m[..common].to_vec())
                        .or_default()
                        .insert((m[common].clone(), t[common].clone()));
                }
            }
        }
        edges
    }
}

/// A cycle among `edges`, if there is one, as the modules round it.
fn find_cycle(edges: &BTreeSet<(String, String)>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        edges: &BTreeSet<(String, String)>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for (_, to) in edges.iter().filter(|(from, _)| from == n) {
            match state.get(to).copied().unwrap_or(0) {
                1 => {
                    let at = stack.iter().position(|s| s == to).unwrap_or(0);
                    let mut cycle = stack[at..].to_vec();
                    cycle.push(to.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(to, edges, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    let nodes: BTreeSet<&String> = edges.iter().flat_map(|(a, b)| [a, b]).collect();
    for n in nodes {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(n, edges, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

fn crate_dirs() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(workspace_root().join("crates"))
        .expect("crates/")
        .map(|e| e.expect("entry").path().join("src"))
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    // The Python package's native module is a workspace crate too.
    dirs.push(workspace_root().join("python").join("src"));
    dirs
}

#[test]
fn no_module_imports_a_sibling_that_imports_it_back() {
    let mut cycles = Vec::new();
    for src in crate_dirs() {
        let krate = Crate::read(&src);
        assert!(
            krate.modules.len() > 1,
            "{}: no modules found",
            src.display()
        );
        for (parent, edges) in krate.sibling_edges() {
            if let Some(c) = find_cycle(&edges) {
                cycles.push(format!(
                    "{}: in `{}`: {}",
                    src.display(),
                    if parent.is_empty() {
                        "crate".to_string()
                    } else {
                        parent.join("::")
                    },
                    c.join(" -> ")
                ));
            }
        }
    }
    assert!(cycles.is_empty(), "module cycles:\n{}", cycles.join("\n"));
}

#[test]
fn the_cycle_finder_finds_cycles() {
    // The checker itself must be able to fail.
    let krate = Crate {
        modules: [vec![], vec!["a".into()], vec!["b".into()], vec!["c".into()]]
            .into_iter()
            .map(|m| (m, PathBuf::new()))
            .collect(),
        paths: BTreeMap::from([
            (
                vec!["a".into()],
                vec![vec!["crate".into(), "b".into(), "X".into()]],
            ),
            (vec!["b".into()], vec![vec!["super".into(), "c".into()]]),
            (vec!["c".into()], vec![vec!["crate".into(), "Y".into()]]),
        ]),
        reexports: BTreeMap::from([(
            vec![],
            BTreeMap::from([("Y".to_string(), vec!["a".to_string(), "Y".to_string()])]),
        )]),
    };
    let edges = krate.sibling_edges();
    let cycle = find_cycle(&edges[&Vec::<String>::new()]).expect("a -> b -> c -> a");
    assert_eq!(cycle.len(), 4, "{cycle:?}");
    assert_eq!(
        expand_use("crate::{a::{self, B}, c as d}"),
        vec![
            vec!["crate".to_string(), "a".into()],
            vec!["crate".to_string(), "a".into(), "B".into()],
            vec!["crate".to_string(), "c".into()],
        ]
    );
}

#[test]
fn no_source_file_is_over_600_lines_but_the_per_isa_kernels() {
    let mut long = Vec::new();
    for src in crate_dirs() {
        for file in modules(&src).into_values() {
            let lines = std::fs::read_to_string(&file)
                .expect("source")
                .lines()
                .count();
            let kernels = file.ends_with("agents/src/nn/kernels.rs");
            if lines > 600 && !kernels {
                long.push(format!("{}: {lines} lines", file.display()));
            }
        }
    }
    assert!(
        long.is_empty(),
        "files over 600 lines:\n{}",
        long.join("\n")
    );
}
