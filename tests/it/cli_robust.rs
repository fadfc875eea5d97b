//! Hostile input at the command line (issue 14): exit codes as README documents them, errors
//! that stay readable and bounded whatever the input, and `bench` and `gen` edge cases.

use crate::common;

use common::*;

const PHRASE: &str = "the meeting room near the north exit";

/// The rows of README's exit-code table: (code, meaning).
fn readme_codes() -> Vec<(i32, String)> {
    let readme = std::fs::read_to_string(std::path::Path::new(ROOT).join("README.md")).unwrap();
    let table = readme
        .split("## Exit codes")
        .nth(1)
        .expect("README has an `## Exit codes` section");
    table
        .lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            let code = cells.get(1)?.trim_matches('`').parse().ok()?;
            Some((code, cells.get(2)?.to_string()))
        })
        .collect()
}

#[test]
fn exit_codes_are_the_ones_readme_documents() {
    let codes = readme_codes();
    let listed: Vec<i32> = codes.iter().map(|(c, _)| *c).collect();
    assert_eq!(listed, [0, 1, 2, 3, 4, 5, 70], "{codes:?}");
    let meaning = |c: i32| codes.iter().find(|(k, _)| *k == c).unwrap().1.clone();
    assert!(meaning(3).contains("no_match") && meaning(4).contains("ambiguous"));

    let (code, out, _) = run(&mut eval(PHRASE, &[]));
    assert_eq!(code, 0, "{out}");
    let (code, _, err) = run(beliefnav().args([
        "eval",
        "rules/default.ron",
        PHRASE,
        "--map",
        "no-such-map.ron",
    ]));
    assert_eq!(code, 1, "{err}");
    let (code, _, err) = run(beliefnav().args(["eval", "rules/default.ron"]));
    assert_eq!(code, 2, "clap's usage error: {err}");
    let phrase = format!("{}the kitchen", "between ".repeat(40));
    let (code, _, err) = run(beliefnav().args(["parse", "rules/default.ron", &phrase]));
    assert_eq!(code, 1, "a phrase that does not parse: {err}");
    // no_match and ambiguous still print their answer (JSON here) before exiting.
    let (code, out, _) = run(&mut eval("the flux capacitor", &["--format", "json"]));
    assert_eq!(code, 3, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON printed");
    assert_eq!(v["status"], "no_match");
    let (code, out, _) = run(&mut eval("the meeting room", &["--format", "json"]));
    assert_eq!(code, 4, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON printed");
    assert_eq!(v["status"], "ambiguous");
    // bench reports statuses and succeeds whatever they are.
    let (code, out, err) = run(beliefnav().args(SPINE_BENCH));
    assert_eq!(code, 0, "{out}{err}");
}

#[test]
fn parse_errors_past_column_65535_are_shown_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("r.ron"),
        format!("{}(\n", " ".repeat(70_000)),
    )
    .unwrap();
    let (code, _, err) = run(beliefnav_in(dir.path()).args(["check", "--rules", "r.ron"]));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("r.ron:1:70002"), "true line and column: {err}");
    assert!(err.len() < 2_000, "{} bytes of error", err.len());
    insta::assert_snapshot!("err_long_line_rules", err);
    let (code, _, err) = run(beliefnav_in(dir.path()).args(["parse", "r.ron", PHRASE]));
    assert_eq!(code, 1, "{err}");
    assert!(!err.contains("panicked"), "{err}");

    // Minified GeoJSON cut short, through eval and check.
    let text = format!(
        "{{\"type\":\"FeatureCollection\",\"features\":[{}{{\"type\":",
        "{\"type\":\"Feature\",\"properties\":{},\"geometry\":null},".repeat(1500)
    );
    std::fs::write(dir.path().join("m.geojson"), text).unwrap();
    let rules = std::path::Path::new(ROOT).join("rules/default.ron");
    let (code, _, err) =
        run(beliefnav_in(dir.path())
            .arg("eval")
            .arg(&rules)
            .args([PHRASE, "--map", "m.geojson"]));
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("not valid GeoJSON") && err.len() < 2_000,
        "{err}"
    );
    let (code, _, err) = run(beliefnav_in(dir.path()).args(["check", "--map", "m.geojson"]));
    assert_eq!(code, 1, "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_huge_phrase_is_refused_in_a_few_lines() {
    let phrase = "room ".repeat(20_000);
    let (code, _, err) = run(&mut eval(&phrase, &[]));
    assert_eq!(code, 1);
    assert!(
        err.contains("100000 characters long"),
        "{}",
        &err[..err.len().min(500)]
    );
    assert!(err.len() < 2_000, "{} bytes of error", err.len());
}

#[test]
fn rule_value_errors_point_at_the_value() {
    let dir = tempfile::tempdir().unwrap();
    let text = default_rules_with("level_change_cost: 10.0", "level_change_cost: -1.0");
    std::fs::write(dir.path().join("rules.ron"), text).unwrap();
    let (code, _, err) = run(beliefnav_in(dir.path()).args(["parse", "rules.ron", PHRASE]));
    assert_eq!(code, 1);
    assert!(err.contains("rules.ron:"), "{err}");
    insta::assert_snapshot!("err_rules_level_cost", mask_line_numbers(&err));
    let (code, out, err) = run(beliefnav_in(dir.path()).args(["check", "--rules", "rules.ron"]));
    assert_eq!(code, 1, "{out}{err}");
    assert!(err.contains("level_change_cost: -1.0"), "{err}");
}

// ── bench ──────────────────────────────────────────────────────────────────────────────────

fn bench_with(queries: &[u8]) -> (i32, String, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("q.jsonl"), queries).unwrap();
    let root = std::path::Path::new(ROOT);
    run(beliefnav_in(dir.path())
        .args(["bench", "--rules"])
        .arg(root.join("rules/default.ron"))
        .arg("--map")
        .arg(root.join("maps/office.ron"))
        .args(["q.jsonl", "--format", "json"]))
}

#[test]
fn bench_names_the_line_of_an_unknown_target_or_from() {
    let q = b"{\"qid\": 1, \"text\": \"room 124\", \"target\": \"124\"}\n{\"qid\": 2, \"text\": \"the kitchen\", \"target\": \"kitchn\"}\n";
    let (code, _, err) = bench_with(q);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("q.jsonl:2: `target` names `kitchn`")
            && err.contains("did you mean `kitchen`"),
        "{err}"
    );
    insta::assert_snapshot!("err_bench_unknown_target", err);
    let q = b"{\"qid\": 1, \"text\": \"room 124\", \"from\": \"loby\"}\n";
    let (code, _, err) = bench_with(q);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("q.jsonl:1: `from` names `loby`"), "{err}");
}

#[test]
fn bench_counts_a_phrase_that_does_not_parse_once() {
    let q = b"{\"qid\": 1, \"text\": \", ,\", \"target\": \"124\"}\n{\"qid\": 2, \"text\": \"room 124\", \"target\": \"124\"}\n";
    let (code, out, err) = bench_with(q);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines[0]["status"], "parse_error");
    assert!(lines[0]["error"].as_str().is_some_and(|e| !e.is_empty()));
    let s = &lines[2]["summary"];
    assert_eq!(
        (s["parse_errors"].as_u64(), s["no_match"].as_u64()),
        (Some(1), Some(0)),
        "{s}"
    );
    assert_eq!(s["queries"], 2, "{s}");
}

#[test]
fn bench_reads_a_bom_and_names_bad_bytes_and_folders() {
    let (code, out, err) = bench_with(b"\xEF\xBB\xBF{\"qid\": 1, \"text\": \"room 124\"}\n");
    assert_eq!(code, 0, "a BOM is dropped: {err}");
    assert!(out.contains("\"qid\":1"), "{out}");
    let (code, _, err) =
        bench_with(b"{\"qid\": 1, \"text\": \"room 124\"}\n{\"qid\": 2, \"text\": \"caf\xE9\"}\n");
    assert_eq!(code, 1);
    assert!(err.contains("q.jsonl:2: not UTF-8"), "{err}");
    let (code, _, err) = bench_with(b"{\"qid\": 1, \"text\": }\n");
    assert_eq!(code, 1);
    assert!(err.contains("q.jsonl:1: column"), "{err}");
    assert!(
        err.contains(r#"{"qid": ..., "text": "...""#),
        "help without doubled braces: {err}"
    );
    let (code, _, err) = run(beliefnav().args([
        "bench",
        "--rules",
        "rules/default.ron",
        "--map",
        "maps/office.ron",
        "maps",
    ]));
    assert_eq!(code, 1);
    assert!(err.contains("`maps` is a folder"), "{err}");
    let long = format!("{{\"qid\": 1, \"text\": \"{}\"}}\n", "a".repeat(70_000));
    let (code, _, err) = bench_with(long.as_bytes());
    assert_eq!(code, 1);
    assert!(
        err.contains("q.jsonl:1: the line is 70022 bytes long") && err.contains("--max-line-bytes"),
        "{err}"
    );
}

#[test]
fn files_over_max_file_bytes_are_refused() {
    let (code, _, err) = run(&mut eval(PHRASE, &["--max-file-bytes", "1000"]));
    assert_eq!(code, 1);
    assert!(err.contains("at most 1000 bytes"), "{err}");
}

// ── gen ────────────────────────────────────────────────────────────────────────────────────

#[test]
fn gen_refuses_absurd_sizes_with_a_usage_error() {
    for args in [
        ["--areas", "1000000000"],
        ["--floors", "100000000"],
        ["--areas", "18446744073709551615"],
        ["--areas", "0"],
    ] {
        let (code, out, err) = run(beliefnav().args(["gen", "campus"]).args(args));
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(err.contains("is not in"), "{args:?}: {err}");
    }
}

/// `--areas 1 --floors 200` made 1,002 areas, and `-o x.geojson` wrote RON into it: both are
/// usage errors now, like `bench synth --k` past its bound.
#[test]
fn gen_and_synth_refuse_what_they_cannot_do_as_asked() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.geojson");
    let out = out.to_str().unwrap();
    let cases: [(&[&str], &str); 3] = [
        (
            &["gen", "campus", "--areas", "1", "--floors", "200"],
            "too few for `--floors 200`",
        ),
        (
            &["gen", "campus", "--areas", "100", "-o", out],
            "not `.geojson`",
        ),
        (
            &[
                "bench",
                "synth",
                "--map",
                "maps/office.ron",
                "--k",
                "1000000",
            ],
            "is not in 1..=100",
        ),
    ];
    for (args, want) in cases {
        let (code, stdout, err) = run(beliefnav().args(args));
        assert_eq!(code, 2, "{args:?}: {stdout}{err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    assert!(!std::path::Path::new(out).exists(), "nothing written");
    let ok = dir.path().join("x.ron");
    let (code, _, err) = run(beliefnav().args([
        "gen",
        "campus",
        "--areas",
        "14",
        "--floors",
        "2",
        "-o",
        ok.to_str().unwrap(),
    ]));
    assert_eq!(code, 0, "{err}");
    let raw = beliefnav_engine::map::load_raw(&ok).unwrap();
    assert_eq!(raw.areas.len(), 14);
}
