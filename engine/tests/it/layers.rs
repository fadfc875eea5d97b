//! The shape of the code, checked: the engine's modules import only downward through its
//! layers (ARCHITECTURE.md, "Layers"), and no function in the workspace is over 150 lines.

use crate::common;

use std::path::{Path, PathBuf};

use common::ROOT;

/// The engine's floors, lowest first: a module may name modules of its own floor or below.
/// A new top-level module must be given a floor here.
const LAYERS: &[(&str, &[&str])] = &[
    ("lexicon", &["rules", "limits", "text"]),
    ("data", &["result", "belief", "rng"]),
    (
        "world",
        &["map", "index", "plan", "kinds", "matcher", "world"],
    ),
    ("context", &["ctx"]),
    ("relations", &["relations", "spatial"]),
    ("eval", &["eval", "terms", "door"]),
    ("decide", &["decide", "question"]),
    ("present", &["explain", "render", "pose"]),
    ("engine", &["lib", "query"]),
    ("tools", &["check", "gen", "synth"]),
];

/// Longest function allowed, in lines (signature to closing brace).
const MAX_FN_LINES: usize = 150;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The source without comments (line and block) and without the contents of string
/// literals, so that a path in a doc comment or a message is not an import.
fn code_of(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    let b = src.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            i += 2;
            while i < b.len() && !b[i..].starts_with(b"*/") {
                i += 1;
            }
            i += 2;
        } else if b[i] == b'"' && (i == 0 || b[i - 1] != b'\'') {
            out.push('"');
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                }
                if b[i] == b'\n' {
                    out.push('\n');
                }
                i += 1;
            }
            out.push('"');
            i += 1;
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

/// The names `crate::` reaches in `code`: `crate::a::b` gives `a`, `use crate::{a, b::c}`
/// gives `a` and `b`; with the line each is on.
fn crate_names(code: &str) -> Vec<(String, usize)> {
    let mut names = Vec::new();
    for (at, _) in code.match_indices("crate::") {
        let line = code[..at].matches('\n').count() + 1;
        let rest = &code[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 0;
            let mut item = String::new();
            let mut first = true;
            for ch in group.chars() {
                match ch {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        first = true;
                        continue;
                    }
                    _ => {}
                }
                if first && (ch.is_alphanumeric() || ch == '_') {
                    item.push(ch);
                } else if first && !item.is_empty() {
                    names.push((std::mem::take(&mut item), line));
                    first = false;
                }
            }
            if !item.is_empty() {
                names.push((item, line));
            }
        } else {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            names.push((name, line));
        }
    }
    names
}

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|(_, mods)| mods.contains(&module))
}

#[test]
fn engine_modules_import_only_downward() {
    let src = Path::new(ROOT).join("engine/src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut wrong = Vec::new();
    for file in &files {
        let rel = file.strip_prefix(&src).unwrap();
        let top = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let module = top.trim_end_matches(".rs").to_string();
        let Some(own) = layer_of(&module) else {
            wrong.push(format!(
                "`{module}` (engine/src/{}) has no floor in LAYERS",
                rel.display()
            ));
            continue;
        };
        let code = code_of(&std::fs::read_to_string(file).unwrap());
        for (name, line) in crate_names(&code) {
            // A name that is no module is an item of the crate root (the engine floor).
            let target = if layer_of(&name).is_some() {
                name.clone()
            } else {
                "lib".to_string()
            };
            let theirs = layer_of(&target).unwrap();
            if theirs > own {
                wrong.push(format!(
                    "engine/src/{}:{line}: `{module}` ({}) names `crate::{name}` ({})",
                    rel.display(),
                    LAYERS[own].0,
                    LAYERS[theirs].0
                ));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "imports up the layers (move the item down, or the module up):\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_checker_sees_imports_and_skips_comments() {
    let code = code_of(
        "use crate::{map::Map, rules};\n// crate::Engine\nlet s = \"crate::pose\";\ncrate::eval::x();",
    );
    let names: Vec<String> = crate_names(&code).into_iter().map(|n| n.0).collect();
    assert_eq!(names, ["map", "rules", "eval"]);
}

/// `(lines, name, line)` of every function in `src` longer than [`MAX_FN_LINES`], as rustfmt
/// lays them out (the closing brace at the signature's indentation).
fn long_functions(src: &str) -> Vec<(usize, String, usize)> {
    let lines: Vec<&str> = src.lines().collect();
    let mut long = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        let indent = &l[..l.len() - t.len()];
        let t = t
            .trim_start_matches("pub(crate) ")
            .trim_start_matches("pub(super) ")
            .trim_start_matches("pub ")
            .trim_start_matches("async ")
            .trim_start_matches("const ")
            .trim_start_matches("unsafe ");
        let Some(rest) = t.strip_prefix("fn ") else {
            continue;
        };
        if l.trim_end().ends_with(';') {
            continue;
        }
        let name: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let close = format!("{indent}}}");
        if let Some(end) = lines[i + 1..].iter().position(|x| *x == close) {
            let n = end + 2;
            if n > MAX_FN_LINES {
                long.push((n, name, i + 1));
            }
        }
    }
    long
}

#[test]
fn no_function_is_over_150_lines() {
    let mut files = Vec::new();
    for krate in [
        "src",
        "grammar/src",
        "engine/src",
        "embed/src",
        "python/src",
    ] {
        rust_files(&Path::new(ROOT).join(krate), &mut files);
    }
    let mut long = Vec::new();
    for file in &files {
        let src = std::fs::read_to_string(file).unwrap();
        for (n, name, line) in long_functions(&src) {
            let rel = file.strip_prefix(ROOT).unwrap_or(file);
            long.push(format!("{}:{line}: `{name}` is {n} lines", rel.display()));
        }
    }
    assert!(
        long.is_empty(),
        "split these into functions that each do one job:\n{}",
        long.join("\n")
    );
}

#[test]
fn the_length_check_counts_a_long_function() {
    let body = "    x += 1;\n".repeat(MAX_FN_LINES);
    let src = format!("fn short() {{\n}}\n\npub(crate) fn long(x: &mut i32) {{\n{body}}}\n");
    let found = long_functions(&src);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].1, "long");
    assert_eq!(found[0].0, MAX_FN_LINES + 2);
}
