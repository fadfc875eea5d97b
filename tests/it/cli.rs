//! Golden tests of the `beliefnav` command line: `eval` (text and JSON), `parse`, `bench`, and
//! how errors are rendered (miette, no colour, not a terminal).

use crate::common;

use common::*;
use serde_json::Value;

const PHRASE: &str = "the meeting room near the north exit";

fn json(out: &str) -> Value {
    serde_json::from_str(out).unwrap_or_else(|e| panic!("not JSON ({e}):\n{out}"))
}

fn keys(v: &Value, what: &str, expected: &[&str]) {
    let o = v
        .as_object()
        .unwrap_or_else(|| panic!("{what} is not an object: {v}"));
    for k in expected {
        assert!(o.contains_key(*k), "{what} has no `{k}`: {v}");
    }
}

#[test]
fn eval_text() {
    let out = ok(&mut eval(PHRASE, &[]));
    assert!(out.contains("[124]"), "{out}");
    assert!(out.contains("status: Ok"), "{out}");
    insta::assert_snapshot!("eval_text", out);
}

#[test]
fn eval_json() {
    let out = ok(&mut eval(PHRASE, &["--format", "json"]));
    let v = json(&out);
    keys(
        &v,
        "grounding",
        &[
            "input",
            "goal",
            "top",
            "status",
            "chain",
            "trace",
            "plan",
            "margin",
            "steps",
            "unmatched",
        ],
    );
    keys(&v["goal"], "goal", &["id", "label", "p", "point"]);
    assert_eq!(v["goal"]["id"], "124");
    assert_eq!(v["status"], "ok");
    assert_eq!(v["input"], PHRASE);
    let point = v["goal"]["point"].as_array().expect("point is an array");
    assert_eq!(point.len(), 2);
    assert!(point.iter().all(Value::is_f64));
    let top = v["top"].as_array().expect("top is an array");
    assert!(!top.is_empty() && top.len() <= 5);
    for t in top {
        keys(t, "top entry", &["id", "label", "p"]);
    }
    assert_eq!(top[0]["id"], v["goal"]["id"]);
    let chain = v["chain"].as_array().expect("chain is an array");
    for c in chain {
        keys(c, "chain step", &["text", "span", "type", "rule"]);
        let span = c["span"].as_array().unwrap();
        let (s, e) = (
            span[0].as_u64().unwrap() as usize,
            span[1].as_u64().unwrap() as usize,
        );
        assert_eq!(PHRASE[s..e].trim(), c["text"].as_str().unwrap());
    }
    let types: Vec<&str> = chain
        .iter()
        .map(|c| c["type"].as_str().unwrap())
        .filter(|t| *t != "dummy")
        .collect();
    assert_eq!(
        types,
        ["precise", "proximity", "precise"],
        "landmark first, then the relation, then the head"
    );
    assert!(
        v["trace"].as_array().is_some_and(|t| t.len() == 3),
        "{}",
        v["trace"]
    );
    keys(
        &v["plan"],
        "plan",
        &["areas", "waypoints", "planner", "from", "length"],
    );
    assert_eq!(
        v["plan"]["areas"].as_array().unwrap().last().unwrap(),
        "124"
    );
    assert_eq!(v["plan"]["from"], "lobby");
    insta::assert_snapshot!("eval_json", out);
}

#[test]
fn eval_options() {
    let v = json(&ok(&mut eval(
        PHRASE,
        &[
            "--format",
            "json",
            "--top",
            "2",
            "--planner",
            "dfs",
            "--from",
            "kitchen",
        ],
    )));
    assert_eq!(v["top"].as_array().unwrap().len(), 2);
    assert_eq!(v["plan"]["planner"], "dfs");
    assert_eq!(v["plan"]["from"], "kitchen");
    assert_eq!(v["plan"]["areas"][0], "kitchen");
}

#[test]
fn eval_ambiguous_and_no_match_in_text() {
    // Both still print their answer; the exit code tells them apart (README, "Exit codes").
    let (code, out, _) = run(&mut eval("the meeting room", &[]));
    assert_eq!(code, 4, "{out}");
    assert!(
        out.contains("status: Ambiguous")
            && out.contains("question: ")
            && out.contains("did you mean"),
        "{out}"
    );
    let (code, out, _) = run(&mut eval("the flux capacitor", &[]));
    assert_eq!(code, 3, "{out}");
    assert!(
        out.contains("status: NoMatch") && out.contains("goal: none") && out.contains("`flux`"),
        "{out}"
    );
    assert!(!out.contains("plan ("), "no goal, no plan: {out}");
}

#[test]
fn eval_from_unknown_area_fails_with_a_suggestion() {
    let err = fails(&mut eval(PHRASE, &["--from", "loby"]));
    assert!(err.contains("did you mean `lobby`"), "{err}");
}

#[test]
fn parse_text() {
    let out = ok(beliefnav().args(["parse", "rules/default.ron", "could you please head over to the office between shasta and the phone booth next to hood, please"]));
    assert!(
        out.starts_with("opener: \"could you please head over to\""),
        "{out}"
    );
    assert!(
        out.contains("between") && out.contains("proximity \"next to\""),
        "{out}"
    );
    insta::assert_snapshot!("parse_text", out);
}

#[test]
fn parse_json() {
    let out = ok(beliefnav().args(["parse", "rules/default.ron", PHRASE, "--format", "json"]));
    let v = json(&out);
    keys(&v, "command", &["input", "opener", "destination"]);
    keys(
        &v["destination"],
        "destination",
        &["span", "head", "constraints", "appositions"],
    );
    assert_eq!(
        v["destination"]["constraints"][0]["rule"],
        "proximity[\"near\"]"
    );
    insta::assert_snapshot!("parse_json", out);
}

#[test]
fn bench_json_prints_one_line_per_query_and_a_summary() {
    let queries = "bench/spine.queries.jsonl";
    let text = std::fs::read_to_string(std::path::Path::new(ROOT).join(queries))
        .expect("shared bench queries");
    let qids: Vec<Value> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| json(l)["qid"].clone())
        .collect();
    assert!(!qids.is_empty());
    let out = ok(beliefnav().args([
        "bench",
        "--rules",
        "rules/default.ron",
        "--map",
        "maps/spine.geojson",
        queries,
        "--format",
        "json",
    ]));
    let lines: Vec<Value> = out.lines().map(json).collect();
    assert_eq!(
        lines.len(),
        qids.len() + 1,
        "one line per query plus the summary"
    );
    for (line, qid) in lines.iter().zip(&qids) {
        keys(line, "query line", &["qid", "status", "top", "steps"]);
        assert_eq!(&line["qid"], qid, "lines follow the query order");
        assert!(
            matches!(
                line["status"].as_str(),
                Some("ok" | "ambiguous" | "no_match" | "partial")
            ),
            "{line}"
        );
        let top = line["top"].as_array().expect("top");
        assert!(top.len() <= 5);
        for t in top {
            keys(t, "top entry", &["id", "p"]);
        }
    }
    let s = &lines.last().unwrap()["summary"];
    keys(
        s,
        "summary",
        &[
            "queries",
            "top1",
            "top5",
            "ambiguous",
            "no_match",
            "partial",
            "parse_errors",
            "by_steps",
            "matcher",
            "coverage",
            "ok_accuracy",
            "confident_wrong",
        ],
    );
    // Coverage, accuracy on answered and confident-wrong agree with the per-query lines.
    let answered = lines[..qids.len()]
        .iter()
        .filter(|l| l["status"] == "ok")
        .count() as f64;
    let n = qids.len() as f64;
    let coverage = s["coverage"].as_f64().unwrap();
    assert!((coverage - 100.0 * answered / n).abs() < 1e-9, "{s}");
    let (acc, wrong) = (
        s["ok_accuracy"].as_f64().unwrap(),
        s["confident_wrong"].as_f64().unwrap(),
    );
    assert!(
        (wrong - coverage * (100.0 - acc) / 100.0).abs() < 1e-6,
        "{s}"
    );
    for g in s["by_steps"].as_object().unwrap().values() {
        keys(
            g,
            "by_steps group",
            &["coverage", "ok_accuracy", "confident_wrong"],
        );
    }
    assert_eq!(
        s["queries"].as_u64(),
        Some(qids.len() as u64),
        "every query has a target"
    );
    let (t1, t5) = (s["top1"].as_f64().unwrap(), s["top5"].as_f64().unwrap());
    assert!(
        (0.0..=100.0).contains(&t1) && t1 <= t5 && t5 <= 100.0,
        "{s}"
    );
    let by: u64 = s["by_steps"]
        .as_object()
        .unwrap()
        .values()
        .map(|g| g["queries"].as_u64().unwrap())
        .sum();
    assert_eq!(by, qids.len() as u64, "by_steps partitions the queries");
}

#[test]
fn bench_text_prints_a_table() {
    let out = ok(beliefnav().args(common::SPINE_BENCH));
    let first = out.lines().next().unwrap_or("");
    assert!(
        first.contains("# Steps")
            && first.contains("Top1 %")
            && first.contains("Top5 %")
            && first.contains("Coverage %")
            && first.contains("ConfWrong %"),
        "{out}"
    );
    assert!(out.lines().nth(1).unwrap_or("").starts_with("Any"), "{out}");
    assert!(out.contains("matcher: lexical"), "{out}");
}

#[test]
fn bench_bad_query_line_names_the_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("q.jsonl"),
        "{\"qid\": 1, \"text\": \"room 124\"}\nnot json\n",
    )
    .unwrap();
    let q = dir.path().join("q.jsonl");
    let err = fails(
        beliefnav()
            .args([
                "bench",
                "--rules",
                "rules/default.ron",
                "--map",
                "maps/office.ron",
            ])
            .arg(&q),
    );
    assert!(err.contains(":2:"), "{err}");
}

// ── error rendering ────────────────────────────────────────────────────────────────────────

/// Runs `beliefnav` in a temporary folder holding `rules.ron` (so paths in messages are stable).
fn with_rules(text: &str, args: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rules.ron"), text).unwrap();
    let map = std::path::Path::new(ROOT).join("maps/office.ron");
    fails(beliefnav_in(dir.path()).args(args).arg("--map").arg(map))
}

// RON stops at the first error, so these files need not be complete: the messages do not
// depend on the line numbers of rules/default.ron.
#[test]
fn rules_with_a_misspelt_field() {
    let text = "(\n    result: (\n        top_k: 5,\n        ambiguity_ration: 0.6,\n    ),\n)\n";
    let err = with_rules(text, &["eval", "rules.ron", PHRASE]);
    assert!(
        err.contains("rules.ron") && err.contains("ambiguity_ration") && err.contains("(at 4:"),
        "{err}"
    );
    assert!(err.contains("did you mean `ambiguity_ratio`"), "{err}");
    insta::assert_snapshot!("err_rules_field", err);
}

#[test]
fn rules_with_a_syntax_error() {
    let text = "(\n    vocabulary: (\n        politeness: [\"please\",, \"pls\"],\n";
    let err = with_rules(text, &["eval", "rules.ron", PHRASE]);
    assert!(err.contains("(at 3:"), "no line 3 in:\n{err}");
    insta::assert_snapshot!("err_rules_syntax", err);
    // The same error from `parse`, which needs no map.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rules.ron"), text).unwrap();
    let err2 = fails(beliefnav_in(dir.path()).args(["parse", "rules.ron", PHRASE]));
    assert_eq!(err, err2);
}

#[test]
fn rules_with_a_bad_value() {
    let text = default_rules_with("ambiguity_ratio: 0.5", "ambiguity_ratio: 1.5");
    let err = with_rules(&text, &["eval", "rules.ron", PHRASE]);
    assert!(
        err.contains("result.ambiguity_ratio") && err.contains("1.5"),
        "{err}"
    );
    insta::assert_snapshot!("err_rules_value", mask_line_numbers(&err));
}

#[test]
fn missing_rules_file() {
    let err = with_rules("", &["eval", "no-such-rules.ron", PHRASE]);
    assert!(err.contains("no-such-rules.ron"), "{err}");
}

#[test]
fn a_phrase_cut_short_is_answered_and_asks_for_the_place() {
    // A person's sentence is no parse error (issue 23): "next to" with no place after it is
    // kept, reported, and the answer asks.
    let (code, out, err) = run(&mut eval("the kitchen next to ", &["--format", "json"]));
    assert_eq!(code, 5, "partial: {out}{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON printed");
    assert_eq!(v["goal"]["label"], "kitchen", "{v:#}");
    let ignored = v["ignored"].as_array().expect("ignored");
    assert!(
        ignored.iter().any(|i| i["text"] == "next to"
            && i["reason"].as_str().unwrap_or("").contains("with no place")),
        "{v:#}"
    );
}

#[test]
fn bad_phrase_too_tangled() {
    let phrase = format!("{}the kitchen", "between ".repeat(40));
    let err = fails(beliefnav().args(["parse", "rules/default.ron", &phrase]));
    assert!(err.contains("40 relation words"), "{err}");
    insta::assert_snapshot!("err_phrase_relations", err);
}

#[test]
fn bad_phrase_empty() {
    let err = fails(&mut eval("", &[]));
    assert!(err.contains("empty"), "{err}");
    insta::assert_snapshot!("err_phrase_empty", err);
}

#[test]
fn bad_map_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("map.ron"),
        "(name: \"x\", areas: [(id: \"a\" category: \"room\", polygon: [])])",
    )
    .unwrap();
    let rules = std::path::Path::new(ROOT).join("rules/default.ron");
    let err = fails(
        beliefnav_in(dir.path())
            .arg("eval")
            .arg(rules)
            .args([PHRASE, "--map", "map.ron"]),
    );
    assert!(err.contains("map.ron") && err.contains("(at 1:"), "{err}");
    insta::assert_snapshot!("err_map_syntax", err);
}
