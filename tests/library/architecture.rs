//! The layering ARCHITECTURE.md describes holds in the code: its list of modules, bottom up,
//! names every module of `src/`, and no module's code refers to one listed after it (a
//! module may use the ones before it, never the ones above). Doc comments and unit tests
//! (from a file's `#[cfg(test)]` on) are not code in this sense.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The modules of ARCHITECTURE.md's "Modules, bottom up" list, in order.
fn listed_order() -> Vec<String> {
    let text = std::fs::read_to_string(root().join("ARCHITECTURE.md"))
        .unwrap_or_else(|e| panic!("ARCHITECTURE.md: {e}"));
    let section = text
        .split("\n## ")
        .find(|s| s.starts_with("Modules, bottom up"))
        .unwrap_or_else(|| panic!("ARCHITECTURE.md has no \"## Modules, bottom up\" section"));
    section
        .lines()
        .filter_map(|line| {
            let (number, rest) = line.split_once(". `")?;
            number.trim().parse::<usize>().ok()?;
            Some(rest.split('`').next()?.to_string())
        })
        .collect()
}

/// The Rust files of the library (not the `jam` binary), with their module paths.
fn library_files() -> Vec<(PathBuf, Vec<String>)> {
    fn walk(dir: &Path, module: &[String], out: &mut Vec<(PathBuf, Vec<String>)>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| {
                e.unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
                    .path()
            })
            .collect();
        entries.sort();
        for path in entries {
            let name = path
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or_default();
            if path.is_dir() {
                if module.is_empty() && name == "bin" {
                    continue;
                }
                let mut inner = module.to_vec();
                inner.push(name.to_string());
                walk(&path, &inner, out);
            } else if let Some(stem) = name.strip_suffix(".rs") {
                let mut m = module.to_vec();
                if stem != "mod" && !(module.is_empty() && stem == "lib") {
                    m.push(stem.to_string());
                }
                out.push((path, m));
            }
        }
    }
    let mut out = Vec::new();
    walk(&root().join("src"), &[], &mut out);
    out
}

/// The layer a module path belongs to: its first segment, or its first two under the two
/// folders of readers and writers (`sources::womd`, `sinks::render`).
fn layer(path: &[String]) -> Option<String> {
    let first = path.first()?;
    match (first.as_str(), path.get(1)) {
        ("sources" | "sinks", Some(second)) => Some(format!("{first}::{second}")),
        ("sources" | "sinks", None) => None,
        _ => Some(first.clone()),
    }
}

/// The paths (`crate::…` and `super::…`, resolved against `module`) the code of `text`
/// names, each with its line number.
fn referenced_paths(text: &str, module: &[String]) -> Vec<(usize, Vec<String>)> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.starts_with("#[cfg(test)]") {
            break;
        }
        let code = line.split("//").next().unwrap_or_default();
        for start in ["crate::", "super::"] {
            let mut rest = code;
            while let Some(at) = rest.find(start) {
                let preceded = rest[..at]
                    .chars()
                    .next_back()
                    .is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':');
                let tail = &rest[at..];
                if preceded {
                    rest = &tail[start.len()..];
                    continue;
                }
                let segments: Vec<&str> = tail
                    .split("::")
                    .map(|s| {
                        let end = s
                            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                            .unwrap_or(s.len());
                        &s[..end]
                    })
                    .take_while(|s| !s.is_empty())
                    .collect();
                // Past the whole path, so that `super::super::x` is one path, not two.
                let consumed = segments.iter().map(|s| s.len() + 2).sum::<usize>() - 2;
                rest = &tail[consumed.max(start.len())..];
                let mut path: Vec<String> = if start == "crate::" {
                    Vec::new()
                } else {
                    // `super` is the parent of the file's module (a `mod.rs` is its folder's).
                    let mut m = module.to_vec();
                    m.pop();
                    m
                };
                for s in &segments[1..] {
                    if *s == "super" {
                        path.pop();
                    } else {
                        path.push(s.to_string());
                    }
                }
                out.push((n + 1, path));
            }
        }
    }
    out
}

#[test]
fn no_module_uses_one_above_it() {
    let order = listed_order();
    assert!(order.len() > 10, "the list is too short: {order:?}");
    let rank: BTreeMap<&str, usize> = order
        .iter()
        .enumerate()
        .map(|(i, m)| (m.as_str(), i))
        .collect();
    let mut unlisted = Vec::new();
    let mut upward = Vec::new();
    for (file, module) in library_files() {
        let Some(own) = layer(&module) else {
            continue;
        };
        let Some(&own_rank) = rank.get(own.as_str()) else {
            unlisted.push(format!("{} ({own})", file.display()));
            continue;
        };
        let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{e}"));
        for (line, path) in referenced_paths(&text, &module) {
            let Some(target) = layer(&path) else {
                continue;
            };
            match rank.get(target.as_str()) {
                Some(&r) if r > own_rank => upward.push(format!(
                    "{}:{line}: {own} uses {target}, which is listed above it",
                    file.display()
                )),
                // A path into the crate root's own items (`crate::Error`) or a listed module.
                _ => {}
            }
        }
    }
    assert!(
        unlisted.is_empty(),
        "modules missing from ARCHITECTURE.md's list: {unlisted:#?}"
    );
    assert!(upward.is_empty(), "{}", upward.join("\n"));
}

/// The checker itself: an upward path, resolved through `super`, is seen; a doc comment and
/// a unit test are not code.
#[test]
fn the_checker_resolves_paths_and_skips_comments_and_tests() {
    let module = ["sources".to_string(), "sumo".to_string(), "net".to_string()];
    let text = "use super::xml;\nuse crate::session::Frame; // crate::eval\n/// [`crate::sinks::womd`]\nfn f() { super::super::womd::read(); }\n#[cfg(test)]\nuse crate::sinks::render;\n";
    let found = referenced_paths(text, &module);
    let layers: Vec<(usize, Option<String>)> = found.iter().map(|(n, p)| (*n, layer(p))).collect();
    assert_eq!(
        layers,
        vec![
            (1, Some("sources::sumo".to_string())),
            (2, Some("session".to_string())),
            (4, Some("sources::womd".to_string())),
        ]
    );
    // In a folder's mod.rs, `super` is the folder's parent.
    let found = referenced_paths("use super::lanelet2::GeoOrigin;", &module[..2]);
    assert_eq!(layer(&found[0].1), Some("sources::lanelet2".to_string()));
}
