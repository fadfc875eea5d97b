//! Shared helpers of the CLI tests: the built `beliefnav` binary with a deterministic
//! environment (no colours, fixed width, no forced graphics), run from the workspace root.
#![allow(dead_code)]

use std::path::Path;

pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// `beliefnav` run from the workspace root, so `rules/default.ron` and `maps/office.ron` resolve.
pub fn beliefnav() -> assert_cmd::Command {
    beliefnav_in(Path::new(ROOT))
}

/// `beliefnav` run from `dir`, with a terminal-independent environment.
pub fn beliefnav_in(dir: &Path) -> assert_cmd::Command {
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("beliefnav");
    c.current_dir(dir)
        .env("NO_COLOR", "1")
        .env("COLUMNS", "100")
        .env("TERM", "dumb")
        // The golden outputs are the lexical matcher's, whether or not the model is installed.
        .env("BELIEFNAV_EMBEDDER", "lexical")
        .env_remove("FORCE_COLOR")
        .env_remove("CLICOLOR_FORCE")
        .env_remove("NO_GRAPHICS")
        .env_remove("IGNORE_IS_TERMINAL")
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE");
    c
}

/// `beliefnav eval rules/default.ron PHRASE --map maps/office.ron EXTRA...`.
pub fn eval(phrase: &str, extra: &[&str]) -> assert_cmd::Command {
    let mut c = beliefnav();
    c.args([
        "eval",
        "rules/default.ron",
        phrase,
        "--map",
        "maps/office.ron",
    ])
    .args(extra);
    c
}

/// Runs and returns (exit code, stdout, stderr).
pub fn run(c: &mut assert_cmd::Command) -> (i32, String, String) {
    let out = c.output().expect("beliefnav runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        String::from_utf8(out.stderr).expect("stderr is UTF-8"),
    )
}

/// Runs a command that must succeed and returns its stdout.
pub fn ok(c: &mut assert_cmd::Command) -> String {
    let (code, out, err) = run(c);
    assert_eq!(code, 0, "exit {code}\nstdout:\n{out}\nstderr:\n{err}");
    out
}

/// Runs a command that must end with exit code `code` and returns its stdout.
pub fn exits_with(c: &mut assert_cmd::Command, code: i32) -> String {
    let (got, out, err) = run(c);
    assert_eq!(got, code, "exit {got}\nstdout:\n{out}\nstderr:\n{err}");
    out
}

/// `eval`'s exit code for a status, as README.md's table has it.
pub fn status_code(status: &str) -> i32 {
    match status {
        "ok" => 0,
        "no_match" => 3,
        "ambiguous" => 4,
        "partial" => 5,
        other => panic!("unknown status `{other}`"),
    }
}

/// Runs `eval --format json` and returns its JSON, checking the exit code says its status.
pub fn eval_json_checked(c: &mut assert_cmd::Command) -> serde_json::Value {
    let (code, out, err) = run(c);
    let v: serde_json::Value = serde_json::from_str(&out)
        .unwrap_or_else(|e| panic!("not JSON ({e}), exit {code}:\n{out}\nstderr:\n{err}"));
    let status = v["status"].as_str().expect("a status");
    assert_eq!(code, status_code(status), "status {status}\nstderr:\n{err}");
    v
}

/// Runs a command that must fail and returns its stderr.
pub fn fails(c: &mut assert_cmd::Command) -> String {
    let (code, out, err) = run(c);
    assert_ne!(code, 0, "succeeded but should not\nstdout:\n{out}");
    assert!(!err.trim().is_empty(), "failed without a message");
    err
}

/// The default rule file with `from` replaced by `to` (exactly once), for edited copies.
pub fn default_rules_with(from: &str, to: &str) -> String {
    let text =
        std::fs::read_to_string(Path::new(ROOT).join("rules/default.ron")).expect("default rules");
    assert_eq!(
        text.matches(from).count(),
        1,
        "`{from}` must occur once in rules/default.ron"
    );
    text.replacen(from, to, 1)
}

/// `beliefnav bench` on the shared spine dev set, with the shipped rules.
pub const SPINE_BENCH: [&str; 6] = [
    "bench",
    "--rules",
    "rules/default.ron",
    "--map",
    "maps/spine.geojson",
    "bench/spine.queries.jsonl",
];

/// `err` with the line numbers of its snippets masked (`N`), for snapshots of errors in edited
/// copies of rules/default.ron, whose line numbers change whenever that file does.
pub fn mask_line_numbers(err: &str) -> String {
    err.lines()
        .map(|l| {
            // "rules.ron:187:9]" -> "rules.ron:N:N]"
            let l = match l.find(".ron:") {
                Some(at) => {
                    let (head, tail) = l.split_at(at + 5);
                    let rest = tail.trim_start_matches(|c: char| c.is_ascii_digit() || c == ':');
                    format!("{head}N:N{rest}")
                }
                None => l.to_string(),
            };
            // " 187 │ text" -> "   N │ text"
            let digits = l
                .trim_start()
                .chars()
                .take_while(char::is_ascii_digit)
                .count();
            let lead = l.len() - l.trim_start().len();
            if digits > 0 && l[lead + digits..].starts_with(" │") {
                format!("{}N{}", " ".repeat(lead + digits - 1), &l[lead + digits..])
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The exit code `eval` gives an answer with this JSON `status` (README, "Exit codes").
pub fn status_exit(status: &serde_json::Value) -> i32 {
    match status.as_str() {
        Some("ok") => 0,
        Some("no_match") => 3,
        Some("ambiguous") => 4,
        Some("partial") => 5,
        other => panic!("not a status: {other:?}"),
    }
}

/// Runs an `eval --format json`: its answer, after checking the exit code matches its status.
pub fn answered(c: &mut assert_cmd::Command) -> serde_json::Value {
    let (code, out, err) = run(c);
    let v: serde_json::Value = serde_json::from_str(&out)
        .unwrap_or_else(|e| panic!("not JSON ({e}), exit {code}:\n{out}\n{err}"));
    assert_eq!(
        code,
        status_exit(&v["status"]),
        "exit code of {}: {err}",
        v["status"]
    );
    v
}
