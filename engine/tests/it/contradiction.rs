//! A side that no area the head names is on ("the lab west of the lobby", every lab being east
//! of it) is reported as contradicted, never answered `ok`. On `maps/spine.geojson`: the labs
//! 111 and 112 and the kitchen 208 are east and north of the lobby LB.

use beliefnav_engine::result::{Grounding, Status, StepKind};
use beliefnav_engine::{map::Map, rules::Rules, Engine};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn engine_with(rules_text: &str) -> Engine {
    spine(Rules::from_str(rules_text, "rules.ron").unwrap())
}

/// The spine map with the shipped rules, compiled once for the test binary.
fn engine() -> Engine {
    spine(crate::common::rules())
}

fn spine(rules: impl Into<std::sync::Arc<Rules>>) -> Engine {
    let rules = rules.into();
    let map = Map::load(
        format!("{ROOT}/maps/spine.geojson").as_ref(),
        &rules.file.map,
    )
    .unwrap();
    Engine::new(map, rules)
}

fn default_rules() -> String {
    std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap()
}

fn contradicted(g: &Grounding) -> Vec<&str> {
    g.ignored
        .iter()
        .filter(|i| i.reason.starts_with("contradicted"))
        .map(|i| i.text.as_str())
        .collect()
}

#[test]
fn a_side_no_named_area_is_on_is_reported_and_not_ok() {
    let e = engine();
    let g = e.ground("the kitchen south of the lobby").unwrap();
    assert_eq!(contradicted(&g), ["south of the lobby"], "{:?}", g.ignored);
    assert_eq!(g.status, Status::Partial);
    let q = g.question.as_deref().unwrap();
    assert!(q.contains("no `kitchen` is `south of the lobby`"), "{q}");
    assert!(!q.contains("did not understand"), "{q}");

    let g = e.ground("the lab west of the lobby").unwrap();
    assert_eq!(contradicted(&g), ["west of the lobby"]);
    assert_ne!(g.status, Status::Ok);
}

#[test]
fn a_side_some_named_area_is_on_is_not_contradicted() {
    let e = engine();
    for phrase in [
        "the lab east of the lobby",
        "the kitchen north of the lobby",
        "the phone booth west of the lobby",
    ] {
        let g = e.ground(phrase).unwrap();
        assert!(contradicted(&g).is_empty(), "{phrase}: {:?}", g.ignored);
    }
}

#[test]
fn the_threshold_comes_from_the_rule_file() {
    let text = default_rules().replacen("contradiction: 0.000001", "contradiction: 0.0", 1);
    let e = engine_with(&text);
    let g = e.ground("the kitchen south of the lobby").unwrap();
    assert!(contradicted(&g).is_empty());
    assert_eq!(g.status, Status::Ok);
}

#[test]
fn a_sentence_read_only_in_part_is_answered_partial_with_the_rest_ignored() {
    // On the spine map the kitchen is 208; what follows the comma cannot be read.
    let e = engine();
    let input = "the kitchen next to the lobby, not that one but the next";
    let g = e
        .ground(input)
        .expect("a person's sentence is no parse error");
    assert_eq!(g.status, Status::Partial, "{:?}", g.ignored);
    // "not that one" reads as taking the kitchen out, which would leave nothing; the rest
    // cannot be read at all.
    let rest = g
        .ignored
        .iter()
        .find(|i| i.text == "but the next")
        .unwrap_or_else(|| panic!("the rest is ignored: {:?}", g.ignored));
    assert_eq!(&input[rest.span[0]..rest.span[1]], "but the next");
    assert!(rest.reason.contains("could not be read"), "{}", rest.reason);
    assert!(
        g.ignored.iter().any(|i| i.text == "not that one"),
        "{:?}",
        g.ignored
    );
    let read = e.ground("the kitchen next to the lobby").unwrap();
    assert_eq!(
        g.goal.as_ref().map(|x| x.id.clone()),
        read.goal.as_ref().map(|x| x.id.clone()),
        "the readable beginning is grounded as it would be alone"
    );
}

#[test]
fn an_apposition_that_names_another_place_is_contradicted_not_the_answer() {
    let e = engine();
    // "the kitchen, room 101": the apposition "room 101" names another place than the one
    // before it; the answer stays the kitchen, and is not `ok`.
    for said in ["the kitchen, room 101", "the kitchen and room 101"] {
        let g = e.ground(said).unwrap();
        assert_ne!(goal_id(&g), "101", "{said}: {:?}", g.top);
        assert_ne!(g.status, Status::Ok, "{said}");
        assert!(
            g.ignored
                .iter()
                .any(|i| i.text == "room 101" && i.reason.starts_with("contradicted: ")),
            "{said}: {:?}",
            g.ignored
        );
    }
    // After a relation, a name joined by "and" is its second landmark: no phone booth is next
    // to both whitney and room 101 (they are on opposite sides of the hallway), so it asks.
    let g = e
        .ground("the phone booth next to whitney and room 101")
        .unwrap();
    assert_ne!(goal_id(&g), "101", "{:?}", g.top);
    assert_eq!(g.status, Status::Ambiguous, "{:?}", g.question);
    let proximity = g
        .chain
        .iter()
        .filter(|c| c.kind == StepKind::Proximity)
        .count();
    assert_eq!(proximity, 2, "{:?}", g.chain);
    // One that names the same place ("whitney, the meeting room") still describes it.
    let g = e.ground("whitney, the meeting room").unwrap();
    assert_eq!(goal_id(&g), "209", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok);
}

fn goal_id(g: &Grounding) -> String {
    g.goal.as_ref().map(|g| g.id.clone()).unwrap_or_default()
}
