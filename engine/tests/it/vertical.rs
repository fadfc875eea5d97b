//! Floors across levels (engine/src/relations/vertical.rs): "above X" and "below X" are the
//! floor over (under) X's footprint on a map with levels, and the plan direction on one floor.

use crate::common;
use beliefnav_engine::map::Map;
use beliefnav_engine::result::Grounding;
use beliefnav_engine::Engine;
use common::{engine, goal, note, rules};

fn vertical_note(g: &Grounding) -> String {
    note(g, "vertical_prepositions")
}

#[test]
fn above_and_below_are_the_floors_over_and_under_the_footprint() {
    let e = engine("tests/fixtures/two_storeys.ron");
    for (phrase, want) in [
        // Two restrooms upstairs; only R1 is over the lobby.
        ("the restroom above the lobby", "R1"),
        ("the office directly above the lobby", "U1"),
        ("the room below the meeting room", "O1"),
        ("the office under R2", "O2"),
    ] {
        let g = e
            .ground(beliefnav_engine::Query::new(phrase).from("K0"))
            .unwrap();
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        let n = vertical_note(&g);
        assert!(n.starts_with("frame: levels"), "{phrase}: {n}");
    }
    // The plan changes floor by the stairs.
    let g = e
        .ground(beliefnav_engine::Query::new("the restroom above the lobby").from("K0"))
        .unwrap();
    let plan = e
        .plan(&g, Some("K0"), beliefnav_engine::plan::Planner::Shortest)
        .unwrap()
        .expect("a plan");
    let path = &plan.areas;
    let at = |id: &str| path.iter().position(|p| p == id);
    assert!(
        at("S0").is_some() && at("S0") < at("S1"),
        "up the stairs: {path:?}"
    );
    // Nothing is above the top floor: read on the plan, and the trace says so.
    let g = e.ground("the room above the storage room").unwrap();
    assert!(vertical_note(&g).starts_with("frame: map"), "{:?}", g.trace);
}

#[test]
fn on_a_generated_campus_the_room_above_is_on_the_next_floor_of_the_same_building() {
    let rules = rules();
    let raw = beliefnav_engine::gen::campus(300, 3, 7);
    let map = Map::from_raw(raw, &rules.file.map).unwrap();
    let e = Engine::new(map, rules);
    let mut checked = 0;
    for a in &e.map.areas {
        let Some(level) = a.level.as_deref() else {
            continue;
        };
        // Rooms of each building's first floor ("B2:1").
        if !level.ends_with(":1") || a.category != "room" || checked >= 6 {
            continue;
        }
        checked += 1;
        let g = e.ground(&format!("the room above {}", a.id)).unwrap();
        let j = e.map.index_of(&goal(&g)).unwrap();
        let b = &e.map.areas[j];
        let building = level.trim_end_matches(":1");
        assert_eq!(
            b.level.as_deref(),
            Some(format!("{building}:2").as_str()),
            "above {}: {}",
            a.id,
            b.id
        );
        // Its footprint overlaps the landmark's.
        let (lo, hi) = (a.lo.sup(&b.lo), a.hi.inf(&b.hi));
        assert!(
            lo.x < hi.x && lo.y < hi.y,
            "above {}: {} does not overlap",
            a.id,
            b.id
        );
    }
    assert_eq!(checked, 6);
}

#[test]
fn on_a_single_floor_above_stays_north_on_the_plan() {
    let e = engine("maps/spine.geojson");
    let above = e.ground("the room above the lobby").unwrap();
    let north = e.ground("the room north of the lobby").unwrap();
    let ids = |g: &Grounding| g.top.iter().map(|t| t.id.clone()).collect::<Vec<_>>();
    assert_eq!(ids(&above), ids(&north));
    assert!(
        vertical_note(&above).contains("this map has one level"),
        "{:?}",
        above.trace
    );
}

#[test]
fn the_floor_above_a_landmark_is_that_whole_level() {
    let e = engine("tests/fixtures/two_storeys.ron");
    for (phrase, want) in [
        // The meeting room is not over the lobby: the floor is meant, not the footprint.
        ("the meeting room on the floor above the lobby", "M1"),
        ("the kitchen one floor down from the meeting room", "K0"),
        ("the storage room one floor up from the kitchen", "T1"),
    ] {
        let g = e.ground(phrase).unwrap();
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        assert_eq!(g.status, beliefnav_engine::result::Status::Ok, "{phrase}");
        let n = note(&g, "level_steps");
        assert!(n.starts_with("frame: levels;"), "{phrase}: {n}");
    }
    // Both restrooms upstairs are on that floor: the phrase does not pick one.
    let g = e
        .ground("the restroom one floor up from the kitchen")
        .unwrap();
    let mut top2: Vec<&str> = g.top.iter().take(2).map(|t| t.id.as_str()).collect();
    top2.sort();
    assert_eq!(top2, ["R1", "R2"]);
    // No floor below the ground floor: reported, and the answer is not `ok`.
    let g = e.ground("the office on the floor below the lobby").unwrap();
    assert!(
        g.ignored
            .iter()
            .any(|i| i.reason.contains("no level 1 below")),
        "{:?}",
        g.ignored
    );
    assert_ne!(g.status, beliefnav_engine::result::Status::Ok);
}

#[test]
fn a_level_step_is_not_eaten_as_a_dummy() {
    // "one" is a dummy word, but "one floor up" is a level step as a whole.
    let e = engine("tests/fixtures/two_storeys.ron");
    let g = e
        .ground(beliefnav_engine::Query::new("the restroom one floor up").from("L0"))
        .unwrap();
    assert!(
        g.chain.iter().any(|c| c.rule == "levels[\"one floor up\"]"),
        "{:?}",
        g.chain
    );
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
}
