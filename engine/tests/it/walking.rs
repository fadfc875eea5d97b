//! Superlatives by walking distance (relations/superlative.rs, plan.rs `DoorGraph::walking`):
//! "the office closest to the kitchen" is the one the shortest walk reaches, not the one whose
//! wall is nearest on the plan.

use crate::common;

use beliefnav_engine::map::Map;
use beliefnav_engine::result::Grounding;
use beliefnav_engine::{rules::Rules, Engine};
use common::{goal, raw_map, rect, ROOT};

/// A corridor along y 0..3; the kitchen north of its west end; office-a shares the kitchen's
/// east wall but its door is the middle of its long corridor wall, 10 m east; office-b is across
/// the corridor, its door opposite the kitchen's.
fn floor(walking: bool) -> Engine {
    let rules = if walking {
        common::rules()
    } else {
        let text = std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap();
        let text = text.replace("superlative_walking: true", "superlative_walking: false");
        Rules::from_str(&text, "rules.ron").unwrap().into()
    };
    let mut raw = raw_map(
        "walk",
        vec![
            rect("corridor", "corridor", 0.0, 0.0, 30.0, 3.0),
            rect("kitchen", "kitchen", 0.0, 3.0, 5.0, 8.0),
            rect("office-a", "office", 5.0, 3.0, 20.0, 8.0),
            rect("office-b", "office", 0.0, -5.0, 5.0, 0.0),
        ],
    );
    raw.doors = [
        ("kitchen", "corridor"),
        ("office-a", "corridor"),
        ("office-b", "corridor"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    let map = Map::from_raw(raw, &rules.file.map).unwrap();
    Engine::new(map, rules)
}

fn superlative_note(g: &Grounding) -> String {
    g.trace
        .iter()
        .find(|t| t.chain.rule.starts_with("superlatives"))
        .and_then(|t| t.note.clone())
        .unwrap_or_default()
}

#[test]
fn the_nearest_by_walking_is_the_shortest_walk() {
    let g = floor(true)
        .ground("the office closest to the kitchen")
        .unwrap();
    assert_eq!(goal(&g), "office-b", "{:?}", g.top);
    let note = superlative_note(&g);
    assert!(note.contains("by walking"), "{note}");
    // kitchen centre (2.5, 5.5) -> its door (2.5, 3) -> office-b's door (2.5, 0) -> its centre.
    assert!(note.contains("8.0 m"), "{note}");
    let far = floor(true)
        .ground("the office farthest from the kitchen")
        .unwrap();
    assert_eq!(goal(&far), "office-a", "{:?}", far.top);
}

#[test]
fn on_the_plan_the_shared_wall_is_nearest() {
    let g = floor(false)
        .ground("the office closest to the kitchen")
        .unwrap();
    assert_eq!(goal(&g), "office-a", "{:?}", g.top);
    assert!(superlative_note(&g).contains("by plan distance"));
}

#[test]
fn with_no_door_path_the_plan_decides_and_says_so() {
    let rules = common::rules();
    let mut raw = raw_map(
        "islands",
        vec![
            rect("kitchen", "kitchen", 0.0, 0.0, 5.0, 5.0),
            rect("office-a", "office", 20.0, 0.0, 25.0, 5.0),
            rect("office-b", "office", 40.0, 0.0, 45.0, 5.0),
        ],
    );
    // One door that joins nothing on the way: explicit doors, none to the offices.
    raw.areas.push(rect("store", "storage", 0.0, 5.0, 5.0, 8.0));
    raw.doors = vec![("kitchen".into(), "store".into())];
    let map = Map::from_raw(raw, &rules.file.map).unwrap();
    let e = Engine::new(map, rules);
    let g = e.ground("the office closest to the kitchen").unwrap();
    assert_eq!(goal(&g), "office-a", "{:?}", g.top);
    assert!(
        superlative_note(&g).contains("no door path"),
        "{}",
        superlative_note(&g)
    );
}

#[test]
fn the_far_side_of_a_landmark_is_beyond_it_from_the_robot() {
    // Spine's north row: ... 207 (restroom), 208 (kitchen), 209 (whitney) ...
    let e = common::engine("maps/spine.geojson");
    let from_east = e
        .ground(beliefnav_engine::Query::new("the room on the far side of the kitchen").from("EW"))
        .unwrap();
    assert_eq!(goal(&from_east), "207", "{:?}", from_east.top);
    let from_west = e
        .ground(beliefnav_engine::Query::new("the room on the far side of the kitchen").from("WW"))
        .unwrap();
    assert_eq!(goal(&from_west), "209", "{:?}", from_west.top);
    assert!(from_west
        .chain
        .iter()
        .any(|c| c.rule == "proximity[\"on the far side of\"]"));
}
