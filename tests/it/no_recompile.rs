//! The key property of beliefnav: phrases and parameters live in the RON rule file, so the
//! *same built binary* understands a new phrase, a new direction word or a new threshold as soon
//! as the file says so. Each test runs the binary on an edited temporary copy of
//! rules/default.ron and on the original, and compares.

use crate::common;

use common::*;
use serde_json::Value;

/// Writes `text` as `rules.ron` in a fresh temp folder and runs `eval` with it on the office.
fn eval_with(text: &str, phrase: &str) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let rules = dir.path().join("rules.ron");
    std::fs::write(&rules, text).unwrap();
    run_eval(rules.to_str().unwrap(), phrase)
}

fn eval_default(phrase: &str) -> Value {
    run_eval("rules/default.ron", phrase)
}

fn run_eval(rules: &str, phrase: &str) -> Value {
    answered(beliefnav().args([
        "eval",
        rules,
        phrase,
        "--map",
        "maps/office.ron",
        "--format",
        "json",
    ]))
}

fn steps<'a>(g: &'a Value, kind: &str) -> Vec<&'a Value> {
    g["chain"]
        .as_array()
        .expect("chain")
        .iter()
        .filter(|c| c["type"] == kind)
        .collect()
}

fn goal(g: &Value) -> &str {
    g["goal"]["id"].as_str().unwrap_or("<none>")
}

fn brief(g: &Value) -> String {
    let chain: Vec<String> = g["chain"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["type"] != "dummy")
        .map(|c| {
            format!(
                "{}:{:?}",
                c["type"].as_str().unwrap(),
                c["text"].as_str().unwrap()
            )
        })
        .collect();
    format!(
        "status {}, goal {}, unmatched {}, chain [{}]",
        g["status"],
        goal(g),
        g["unmatched"],
        chain.join(", ")
    )
}

const VICINITY: &str = "the meeting room in the vicinity of the north exit";

fn with_vicinity() -> String {
    default_rules_with(
        "proximity: {",
        "proximity: {\n            \"in the vicinity of\": 1.0,",
    )
}

#[test]
fn new_proximity_phrase_from_the_rule_file() {
    let g = eval_with(&with_vicinity(), VICINITY);
    assert_eq!(goal(&g), "124", "{}", brief(&g));
    let prox = steps(&g, "proximity");
    assert_eq!(prox.len(), 1, "{}", brief(&g));
    assert!(
        prox[0]["rule"]
            .as_str()
            .unwrap()
            .contains("in the vicinity of"),
        "rule {}",
        prox[0]["rule"]
    );
    assert_eq!(prox[0]["text"], "in the vicinity of");
    assert_eq!(g["status"], "ok", "{}", brief(&g));
}

#[test]
fn without_the_phrase_the_same_words_are_not_a_proximity_relation() {
    let g = eval_default(VICINITY);
    assert!(steps(&g, "proximity").is_empty(), "{}", brief(&g));
    let rules: Vec<&str> = g["chain"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["rule"].as_str().unwrap())
        .collect();
    assert!(rules.iter().all(|r| !r.contains("vicinity")), "{rules:?}");
    // "vicinity" is left for the matcher, which finds no such area.
    assert!(
        g["unmatched"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w == "vicinity"),
        "{}",
        brief(&g)
    );
}

#[test]
fn new_phrase_also_parses_without_a_map() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rules.ron"), with_vicinity()).unwrap();
    let out = ok(beliefnav_in(dir.path()).args(["parse", "rules.ron", VICINITY]));
    assert!(out.contains("proximity \"in the vicinity of\""), "{out}");
    let out = ok(beliefnav().args(["parse", "rules/default.ron", VICINITY]));
    assert!(!out.contains("proximity"), "{out}");
}

#[test]
fn new_direction_word() {
    let text = default_rules_with("\"north\": 90.0,", "\"north\": 90.0, \"boreal\": 90.0,");
    let g = eval_with(&text, "the boreal exit");
    assert_eq!(goal(&g), "exit-n", "{}", brief(&g));
    assert!(g["margin"].as_f64().unwrap() > 0.1, "{}", brief(&g));
    let precise = steps(&g, "precise");
    assert!(
        precise.iter().any(|c| c["rule"]
            .as_str()
            .unwrap()
            .contains("directions[\"boreal\"]")),
        "{}",
        brief(&g)
    );
    assert!(
        g["unmatched"].as_array().unwrap().is_empty(),
        "{}",
        brief(&g)
    );
    // With the original rules "boreal" is just an unknown word: every exit alike, no preference.
    let g = eval_default("the boreal exit");
    assert_ne!(g["status"], "ok", "{}", brief(&g));
    assert_eq!(g["margin"].as_f64(), Some(0.0), "{}", brief(&g));
    assert!(
        g["unmatched"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w == "boreal"),
        "{}",
        brief(&g)
    );
}

#[test]
fn changed_direction_angle() {
    // "northern" (a word no area is named with) pointing south: the same words now pick the
    // south exit. ("north" itself would not do: it is also a word of "north exit".)
    assert_eq!(goal(&eval_default("the northern exit")), "exit-n");
    let text = default_rules_with("\"northern\": 90.0,", "\"northern\": 270.0,");
    let g = eval_with(&text, "the northern exit");
    assert_eq!(goal(&g), "exit-s", "{}", brief(&g));
}

#[test]
fn changed_spread_of_a_proximity_phrase_changes_the_belief() {
    let phrase = "the meeting room near the north exit";
    let base = eval_default(phrase);
    let text = default_rules_with("\"near\": 1.0,", "\"near\": 4.0,");
    let wide = eval_with(&text, phrase);
    let p = |g: &Value| g["goal"]["p"].as_f64().unwrap();
    assert_eq!(goal(&wide), "124", "{}", brief(&wide));
    assert!(
        p(&wide) < p(&base),
        "a wider Gaussian should be less sure: {} vs {}",
        p(&wide),
        p(&base)
    );
}

#[test]
fn ambiguity_ratio_changes_the_status() {
    let phrase = "the meeting room near the north exit";
    let strict = default_rules_with("ambiguity_ratio: 0.5", "ambiguity_ratio: 0.0001");
    let lax = default_rules_with("ambiguity_ratio: 0.5", "ambiguity_ratio: 1.0");
    let g = eval_with(&strict, phrase);
    assert_eq!(g["status"], "ambiguous", "{}", brief(&g));
    assert!(
        g["question"]
            .as_str()
            .is_some_and(|q| q.contains("yosemite")),
        "{}",
        g["question"]
    );
    let g = eval_with(&lax, phrase);
    assert_eq!(g["status"], "ok", "{}", brief(&g));
    assert!(g.get("question").is_none(), "{}", g["question"]);
    assert_eq!(goal(&g), "124");
}

#[test]
fn ok_min_probability_changes_the_status() {
    // The best area holds a little over half of the belief: `ok` by the default floor's side
    // of it only when the floor is lower.
    let phrase = "the meeting room at the north-west corner of the building";
    let floor = |v: &str| {
        default_rules_with(
            "ok_min_probability: 0.6",
            &format!("ok_min_probability: {v}"),
        )
    };
    let g = eval_with(&floor("0.0"), phrase);
    assert_eq!(g["status"], "ok", "{}", brief(&g));
    let p = g["top"][0]["p"].as_f64().expect("p");
    assert!(p < 0.9, "{}", brief(&g));
    let g = eval_with(&floor("0.9"), phrase);
    assert_eq!(g["status"], "partial", "{}", brief(&g));
    assert_eq!(goal(&g), "112");
    assert!(
        g["question"]
            .as_str()
            .is_some_and(|q| q.contains("of the belief")),
        "{}",
        g["question"]
    );
}

#[test]
fn new_synonym_group_member() {
    let text = default_rules_with("\"boardroom\",", "\"boardroom\", \"war room\",");
    let g = eval_with(&text, "the war room near the north exit");
    assert_eq!(goal(&g), "124", "{}", brief(&g));
    let g = eval_default("the war room near the north exit");
    assert!(
        g["unmatched"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w == "war"),
        "{}",
        brief(&g)
    );
}

/// An edited OSM tag table (`--osm-tags`) names kinds the built-in one does not, same binary.
#[test]
fn an_edited_osm_tag_table_is_read_without_recompiling() {
    let table = std::fs::read_to_string("rules/osm.ron").unwrap();
    let edited = table.replace(
        "\"optician\": (category: \"shop\", subcategory: \"optician\",",
        "\"optician\": (category: \"shop\", subcategory: \"spectacles maker\",",
    );
    assert_ne!(edited, table, "the optician entry is in rules/osm.ron");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("osm.ron");
    std::fs::write(&path, edited).unwrap();
    let eval = |extra: &[&str]| -> Value {
        let mut args = vec![
            "eval",
            "rules/default.ron",
            "the spectacles maker",
            "--map",
            "maps/berlin-hbf.osm",
            "--format",
            "json",
        ];
        args.extend(extra);
        eval_json_checked(beliefnav().args(&args))
    };
    assert_eq!(
        goal(&eval(&["--osm-tags", path.to_str().unwrap()])),
        "KRASS Optik"
    );
    assert_ne!(
        eval(&[])["status"],
        "ok",
        "the built-in table has no spectacles maker"
    );
    let bad = dir.path().join("bad.ron");
    std::fs::write(&bad, "(order: [], tags: {}, colour: 1)").unwrap();
    let (code, _, err) = run(beliefnav().args([
        "check",
        "--map",
        "maps/berlin-hbf.osm",
        "--osm-tags",
        bad.to_str().unwrap(),
    ]));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("OSM tag table"), "{err}");
}

#[test]
fn a_new_phrase_of_a_relation_from_the_rule_file() {
    // `vocabulary.relations` maps a phrase to a relation of engine/src/relations/: "on the
    // doorstep of" becomes "right outside", with no grammar rule and no rebuild.
    const DOORSTEP: &str = "the hallway on the doorstep of the kitchen";
    let text = default_rules_with(
        "relations: {",
        "relations: { \"on the doorstep of\": Outside,",
    );
    let g = eval_with(&text, DOORSTEP);
    let same = eval_default("the hallway right outside the kitchen");
    assert_eq!(goal(&same), "c-n-3", "{}", brief(&same));
    assert_eq!(goal(&g), goal(&same), "{}", brief(&g));
    assert_eq!(g["status"], "ok", "{}", brief(&g));
    let step = g["chain"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["rule"] == "relations[\"on the doorstep of\"]")
        .unwrap_or_else(|| panic!("no step of the new phrase: {}", brief(&g)));
    assert_eq!(step["text"], "on the doorstep of");
    // Without the entry the words are no relation.
    let g = eval_default(DOORSTEP);
    assert!(
        g["chain"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| !c["rule"].as_str().unwrap().starts_with("relations[")),
        "{}",
        brief(&g)
    );
}
