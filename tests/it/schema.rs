//! `schema/grounding.v1.json` against real output: `eval --format json` for phrases of every
//! status (with a plan, typos, ignored parts, the `--explain` text) and `POST /v1/ground`. Every
//! object of the schema is closed, so a field added to the output without a schema change fails
//! here; and every field the schema lists must turn up in some output, so it cannot go stale.

use crate::common;
use crate::server;

use common::*;
use serde_json::{json, Value};

fn schema() -> Value {
    let text = std::fs::read_to_string(format!("{ROOT}/schema/grounding.v1.json"))
        .expect("schema/grounding.v1.json");
    serde_json::from_str(&text).expect("the schema is JSON")
}

/// Validators for the schema's root (`#`, eval's output) and `#/$defs/ground_response`.
fn validators() -> jsonschema::ValidatorMap {
    let s = schema();
    jsonschema::meta::validate(&s).expect("the schema is a valid draft 2020-12 schema");
    jsonschema::options()
        .with_draft(jsonschema::Draft::Draft202012)
        .build_map(&s)
        .expect("the schema compiles")
}

fn check(v: &jsonschema::ValidatorMap, pointer: &str, doc: &Value, what: &str) {
    let errors: Vec<String> = v
        .get(pointer)
        .unwrap_or_else(|| panic!("no `{pointer}` in the schema"))
        .iter_errors(doc)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect();
    assert!(
        errors.is_empty(),
        "{what} does not follow the schema:\n{}\n{doc:#}",
        errors.join("\n")
    );
}

/// `eval --format json` of `phrase` on the office map (its exit code checked against its status).
fn eval_json(phrase: &str, extra: &[&str]) -> Value {
    eval_json_checked(eval(phrase, &["--format", "json"]).args(extra))
}

/// One phrase per status, plus typos, an ignored part and the explanation.
const CASES: [(&str, &str, &[&str]); 11] = [
    ("the meeting room near the north exit", "ok", &["--explain"]),
    ("the room that backs onto the kitchen", "ok", &[]),
    (
        "the room betwen the kitchen and the lobby",
        "ambiguous",
        &[],
    ),
    ("room 124 toward the lobby", "partial", &[]),
    ("the zorblax", "no_match", &[]),
    // A floor word on a map without levels: a `level` step, reported.
    ("the kitchen on the ground floor", "partial", &[]),
    (
        "the printer accross from the kitchen",
        "ambiguous",
        &["--planner", "dfs"],
    ),
    // A relation of RON `vocabulary.relations`: its step's type is the relation's own name.
    (
        "the eastern room diagonally across from the kitchen",
        "ok",
        &["--explain"],
    ),
    // A point goal: `goal.offset` says how its point was measured.
    ("three metres east of the kitchen", "ok", &["--explain"]),
    ("the west end of the south corridor", "ok", &[]),
    ("halfway between the kitchen and 124", "ok", &[]),
];

#[test]
fn eval_json_follows_the_schema_for_every_status() {
    let v = validators();
    let mut seen = std::collections::BTreeSet::new();
    for (phrase, status, extra) in CASES {
        let g = eval_json(phrase, extra);
        assert_eq!(g["status"], status, "{phrase}: {g:#}");
        assert_eq!(g["schema_version"], 1);
        check(&v, "#", &g, phrase);
        seen.extend(g.as_object().expect("an object").keys().cloned());
    }
    // A map without a start area: the answer says why it has no plan.
    let g = eval_json_checked(beliefnav().args([
        "eval",
        "rules/default.ron",
        "the lobby",
        "--map",
        "maps/spine.geojson",
        "--format",
        "json",
    ]));
    assert!(
        g["no_plan"]
            .as_str()
            .is_some_and(|w| w.contains("no start area")),
        "{g:#}"
    );
    check(&v, "#", &g, "no plan");
    seen.extend(g.as_object().expect("an object").keys().cloned());
    // A reading of the sentence model too weak for `ok` (run `scripts/fetch-model.sh` once):
    // the ok cosine floor set above any cosine, so the answer lists it in `unsure`.
    let dir = tempfile::tempdir().unwrap();
    let rules = dir.path().join("unsure.ron");
    let text = std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap();
    let calibrated = replace_once(&text, "ok_similarity: 0.598", "ok_similarity: 1.0");
    std::fs::write(&rules, calibrated).unwrap();
    let g = eval_json_checked(
        beliefnav()
            .env("XDG_CACHE_HOME", dir.path())
            .args(["eval"])
            .arg(&rules)
            .args([
                "the machine room with the network switches",
                "--map",
                "maps/spine.geojson",
                "--embedder",
                "minilm",
                "--format",
                "json",
                "--model-dir",
            ])
            .arg(crate::cli_minilm::model_dir()),
    );
    assert_eq!(g["unsure"][0]["read_as"], "server room", "{g:#}");
    check(&v, "#", &g, "unsure");
    seen.extend(g.as_object().expect("an object").keys().cloned());
    assert!(seen.contains("plan") && seen.contains("typos") && seen.contains("explanation"));
    // Every top-level field the schema documents shows up in real output.
    let s = schema();
    let documented = s["$defs"]["fields"]["properties"]
        .as_object()
        .expect("fields")
        .keys()
        .chain(s["properties"].as_object().expect("root properties").keys());
    for k in documented {
        assert!(seen.contains(k), "`{k}` is in the schema but in no output");
    }
}

/// `text` with its one `from` replaced by `to`.
fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert_eq!(
        text.matches(from).count(),
        1,
        "rules/default.ron has one `{from}`"
    );
    text.replacen(from, to, 1)
}

#[test]
fn point_goals_along_a_way_and_in_the_middle_of_a_place_follow_the_schema() {
    let v = validators();
    let args = ["--from", "c-n-1", "--explain"];
    let g = eval_json(
        "three metres past the kitchen along the north corridor",
        &args,
    );
    assert_eq!(g["goal"]["offset"]["frame"], "path", "{g:#}");
    check(&v, "#", &g, "past a place along a way");
    let g = eval_json("halfway up the west hallway", &[]);
    assert_eq!(g["goal"]["middle"], true, "{g:#}");
    check(&v, "#", &g, "the middle of a place");
}

#[test]
fn the_schema_rejects_fields_it_does_not_list() {
    let v = validators();
    let g = eval_json("the meeting room near the north exit", &[]);
    check(&v, "#", &g, "the unchanged output");
    let mut top = g.clone();
    top["confidence"] = json!(0.9);
    let mut nested = g.clone();
    nested["trace"][0]["extra"] = json!("x");
    let mut goal = g.clone();
    goal["goal"]["level"] = json!("1");
    let mut version = g.clone();
    version["schema_version"] = json!(2);
    let mut ok_without_goal = g.clone();
    ok_without_goal["goal"] = Value::Null;
    for (what, doc) in [
        ("a new top-level field", top),
        ("a new trace field", nested),
        ("a new goal field", goal),
        ("another schema version", version),
        ("an ok without a goal", ok_without_goal),
    ] {
        assert!(
            !v.get("#").expect("root").is_valid(&doc),
            "the schema accepts {what}"
        );
    }
}

#[test]
fn serve_ground_follows_the_schema() {
    let v = validators();
    let s = server::Server::start(&["--rules", "rules/default.ron", "--map", "maps/office.ron"]);
    for body in [
        json!({"text": "the meeting room near the north exit"}),
        json!({"text": "the kitchen", "at": {"x": 45.0, "y": 45.0, "heading_deg": 30.0}}),
        json!({"text": "room 124 toward the lobby"}),
        json!({"text": "the zorblax"}),
    ] {
        let (status, g) = s.post("/v1/ground", &body);
        assert_eq!(status, 200, "{g}");
        assert_eq!(g["schema_version"], 1);
        check(&v, "#/$defs/ground_response", &g, &body.to_string());
        // The CLI's schema does not take the server's extra fields.
        assert!(!v.get("#").expect("root").is_valid(&g), "{body}");
    }
}
