//! `eval --interactive` and `beliefnav repl`: the question is asked and the reply continues.

use crate::common;

use common::{beliefnav, ok, run};
use serde_json::Value;

fn eval_interactive(phrase: &str, reply: &str) -> (Value, String) {
    let out = beliefnav()
        .args([
            "eval",
            "rules/default.ron",
            phrase,
            "--map",
            "maps/spine.geojson",
        ])
        .args(["--format", "json", "--interactive"])
        .write_stdin(reply)
        .output()
        .expect("runs");
    let asked = String::from_utf8(out.stderr).unwrap();
    let g = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    (g, asked)
}

#[test]
fn an_ambiguous_answer_asks_with_what_tells_the_options_apart() {
    let (code, out, _) = run(beliefnav().args([
        "eval",
        "rules/default.ron",
        "the lab",
        "--map",
        "maps/spine.geojson",
        "--format",
        "json",
    ]));
    assert_eq!(code, 4, "ambiguous exits 4: {out}");
    let g: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(g["status"], "ambiguous");
    assert_eq!(g["options"], serde_json::json!(["111", "112"]));
    let q = g["question"].as_str().unwrap();
    // 111 touches the lobby, 112 the phone booth 113: each is named by what only it touches.
    assert!(
        q.contains("(111), by lobby") && q.contains("(112), by the phone booth 113"),
        "{q}"
    );
}

#[test]
fn an_option_number_picks_that_area() {
    let (g, asked) = eval_interactive("the lab", "2\n");
    assert!(asked.contains("  2. lab electronics lab (112)"), "{asked}");
    assert_eq!(g["status"], "ok");
    assert_eq!(g["goal"]["id"], "112");
}

#[test]
fn more_words_update_the_same_belief() {
    let (g, asked) = eval_interactive(
        "the conference room on the north side",
        "the one by the kitchen\n",
    );
    assert!(asked.contains("did you mean"), "{asked}");
    assert_eq!(
        g["goal"]["id"], "209",
        "whitney is the conference room by the kitchen"
    );
    assert_eq!(g["status"], "ok");
}

#[test]
fn an_empty_reply_keeps_the_question_open() {
    let (g, _) = eval_interactive("the lab", "\n");
    assert_eq!(g["status"], "ambiguous");
}

#[test]
fn repl_grounds_one_phrase_per_line() {
    let out = ok(beliefnav()
        .args(["repl", "--map", "maps/spine.geojson"])
        .write_stdin("the kitchen\nthe lab\n1\n\n"));
    assert!(
        out.contains("goal: kitchen break room (208) [208]"),
        "{out}"
    );
    assert!(out.contains("goal: lab chemistry lab (111) [111]"), "{out}");
}

#[test]
fn repl_keeps_the_last_answer_in_play_for_the_other_one() {
    let out = ok(beliefnav()
        .args(["repl", "--map", "maps/spine.geojson"])
        .write_stdin("the chemistry lab\nthe other lab\n\n"));
    let first = out.find("goal: lab chemistry lab (111) [111]").expect(&out);
    let second = out
        .find("goal: lab electronics lab (112) [112] p=")
        .expect(&out);
    assert!(first < second, "{out}");
}

#[test]
fn at_takes_the_robot_pose() {
    let (code, out, _) = run(beliefnav()
        .args([
            "eval",
            "rules/default.ron",
            "the conference room on your left",
        ])
        .args([
            "--map",
            "maps/spine.geojson",
            "--format",
            "json",
            "--at",
            "8,1.5,-180",
        ]));
    let g: Value = serde_json::from_str(&out).unwrap();
    assert!(
        g["goal"]["id"].as_str().unwrap().starts_with('1'),
        "facing west: {out} ({code})"
    );
    let (code, _, err) = run(beliefnav()
        .args([
            "eval",
            "rules/default.ron",
            "the kitchen",
            "--map",
            "maps/spine.geojson",
        ])
        .args(["--at", "8,1.5"]));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("X,Y,HEADING"), "{err}");
}

/// `eval --format json` on the spine map with `--at X,Y,HEADING` and `extra`.
fn at_json(heading: &str, extra: &[&str], stdin: &str) -> Value {
    let at = format!("8,1.5,{heading}");
    let out = beliefnav()
        .args([
            "eval",
            "rules/default.ron",
            "the conference room on your left",
        ])
        .args(["--map", "maps/spine.geojson", "--format", "json"])
        .args(["--at", &at])
        .args(extra)
        .write_stdin(stdin)
        .output()
        .expect("runs");
    let text = String::from_utf8(out.stdout).unwrap();
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

#[test]
fn at_counts_under_explain_svg_and_interactive() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("steps.svg");
    let svg = svg.to_str().unwrap();
    let modes: [&[&str]; 3] = [&["--explain"], &["--svg", svg], &["--interactive"]];
    let plain: Vec<Value> = ["0", "-180"].iter().map(|h| at_json(h, &[], "")).collect();
    assert_ne!(
        plain[0]["goal"]["id"], plain[1]["goal"]["id"],
        "facing east and west put different rooms on the left"
    );
    for mode in modes {
        for (h, want) in ["0", "-180"].iter().zip(&plain) {
            let got = at_json(h, mode, "\n");
            assert_eq!(got["goal"], want["goal"], "{mode:?} heading {h}");
            assert_eq!(got["plan"], want["plan"], "{mode:?} heading {h}");
        }
    }
}

#[test]
fn at_without_from_plans_from_the_pose_area() {
    use beliefnav_engine::map::geometry::P2;
    let root = std::path::Path::new(common::ROOT);
    let rules = beliefnav_engine::rules::Rules::load(&root.join("rules/default.ron")).unwrap();
    let map = beliefnav_engine::map::Map::load(&root.join("maps/spine.geojson"), &rules.file.map)
        .unwrap();
    let here = beliefnav_engine::pose::area_at(&map, P2::new(8.0, 1.5)).unwrap();
    let g = at_json("0", &[], "");
    let areas = g["plan"]["areas"]
        .as_array()
        .expect("a plan from the pose's area");
    assert_eq!(areas[0], map.areas[here].id.as_str(), "{g}");
    assert_eq!(areas.last().unwrap(), &g["goal"]["id"], "{g}");
}

#[test]
fn eval_json_carries_the_goal_as_a_nav2_pose() {
    let (code, out, err) = run(beliefnav()
        .args([
            "eval",
            "rules/default.ron",
            "room 124",
            "--map",
            "maps/office.ron",
        ])
        .args(["--format", "json"]));
    assert_eq!(code, 0, "{err}");
    let g: Value = serde_json::from_str(&out).unwrap();
    let p = &g["pose"]["pose"];
    assert_eq!(p["frame_id"], "map");
    assert_eq!(p["position"]["x"], g["goal"]["point"][0]);
    assert_eq!(p["position"]["y"], g["goal"]["point"][1]);
    let q = &p["orientation"];
    let norm: f64 = ["x", "y", "z", "w"]
        .iter()
        .map(|k| q[k].as_f64().unwrap().powi(2))
        .sum();
    assert!((norm - 1.0).abs() < 1e-6, "a unit quaternion: {q}");
    // No goal, no pose.
    let (_, out, _) = run(beliefnav()
        .args([
            "eval",
            "rules/default.ron",
            "the flux capacitor",
            "--map",
            "maps/office.ron",
        ])
        .args(["--format", "json"]));
    let g: Value = serde_json::from_str(&out).unwrap();
    assert!(g.get("pose").is_none(), "{g}");
}
