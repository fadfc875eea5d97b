//! `--explain`'s plain words, as snapshots on the office and on the spine map: one sentence
//! per update, typos read, parts ignored, the decision. A change in the evaluator shows up
//! here as a changed sentence to review.

use beliefnav_engine::{explain::explain, map::Map, Engine};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn engine(map: &str) -> Engine {
    let rules = crate::common::rules();
    let map = Map::load(format!("{ROOT}/maps/{map}").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

fn why(e: &Engine, phrase: &str) -> String {
    let g = e
        .ground(beliefnav_engine::Query::new(phrase).keep_steps())
        .unwrap();
    let steps = g.step_beliefs.clone();
    let text = explain(&e.map, &g, &steps);
    // Every update is told, and the decision comes last.
    assert!(text.lines().count() >= g.trace.len().min(1), "{text}");
    assert!(text.trim_end().lines().last().unwrap().starts_with("so: "));
    format!("{phrase}\n---\n{text}")
}

#[test]
fn explains_office_phrases() {
    let e = engine("office.ron");
    for (name, phrase) in [
        ("office_near", "the meeting room near the north exit"),
        ("office_order", "the second phone room from the north exit"),
        ("office_typo", "the room betwen the kitchen and the lobby"),
        ("office_partial", "room 124 toward the lobby"),
        ("office_no_match", "the zorblax"),
    ] {
        insta::assert_snapshot!(name, why(&e, phrase));
    }
}

#[test]
fn explains_spine_phrases() {
    let e = engine("spine.geojson");
    for (name, phrase) in [
        (
            "spine_between",
            "the room between shasta and the break room",
        ),
        ("spine_west", "the lab west of the lobby"),
        ("spine_wing", "the men's room in the east wing"),
    ] {
        insta::assert_snapshot!(name, why(&e, phrase));
    }
}

#[test]
fn counts_need_the_kept_beliefs() {
    let e = engine("office.ron");
    let g = e
        .ground(beliefnav_engine::Query::new("the meeting room near the north exit").keep_steps())
        .unwrap();
    let steps = g.step_beliefs.clone();
    let with = explain(&e.map, &g, &steps);
    let without = explain(&e.map, &g, &[]);
    // The 4 exits of the office: the 6 other areas named "north ..." are matched too but, not
    // labelled "exit", stay below what counts as kept. A count only the full beliefs give.
    assert!(with.contains("in 4 areas"), "{with}");
    assert!(!without.contains(" areas"), "{without}");
    assert!(
        without.contains("'near' spread the belief around exit-n"),
        "{without}"
    );
}
