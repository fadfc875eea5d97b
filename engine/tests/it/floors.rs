//! Floors in phrases: "on level -1", "on the ground floor", "upstairs" keep the areas on that
//! level; a level the map does not have is reported, never guessed.

use beliefnav_engine::result::{Status, StepKind};
use beliefnav_engine::{map::Map, Engine};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn engine(map: &str) -> Engine {
    let rules = crate::common::rules();
    let map = Map::load(format!("{ROOT}/{map}").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

#[test]
fn a_level_label_keeps_the_areas_on_that_level() {
    // Berlin Hbf (real OSM data): two shoe shops and two supermarkets on different levels.
    let e = engine("maps/berlin-hbf.osm");
    for (phrase, want) in [
        ("the shoe shop on level -1", "Tamaris"),
        ("the supermarket on level -1", "REWE City"),
    ] {
        let g = e.ground(phrase).unwrap();
        assert_eq!(
            g.goal.as_ref().map(|g| g.id.as_str()),
            Some(want),
            "{phrase}: {:?}",
            g.top
        );
        assert_eq!(g.status, Status::Ok, "{phrase}: {:?}", g.question);
        let step = g
            .trace
            .iter()
            .find(|t| t.chain.kind == StepKind::Level)
            .expect("a level step");
        assert!(
            step.note.as_deref().unwrap_or("").contains("on level `-1`"),
            "{:?}",
            step.note
        );
    }
}

#[test]
fn named_and_relative_floors() {
    let e = engine("tests/fixtures/basement.ron");
    let goal = |phrase: &str, from: Option<&str>| {
        let g = e
            .ground(beliefnav_engine::Query::new(phrase).from_opt(from))
            .unwrap();
        (g.goal.map(|g| g.id), g.status)
    };
    assert_eq!(
        goal("the room in the basement", None).0.as_deref(),
        Some("B01")
    );
    assert_eq!(
        goal("the room on the ground floor", None).0.as_deref(),
        Some("G01")
    );
    assert_eq!(
        goal("the room downstairs", Some("G02")).0.as_deref(),
        Some("B01")
    );
    assert_eq!(
        goal("the room upstairs", Some("B02")).0.as_deref(),
        Some("G01")
    );
    // The stairs are on both levels ("-1;0"), so each level's filter keeps them.
    assert_eq!(
        goal("the stairs on level -1", None),
        (Some("S1".into()), Status::Ok)
    );
}

#[test]
fn a_level_the_map_lacks_is_reported() {
    let e = engine("tests/fixtures/basement.ron");
    let g = e.ground("the kitchen on level 7").unwrap();
    assert_eq!(g.status, Status::Partial);
    assert_eq!(g.ignored[0].text, "on level 7");
    assert!(g.ignored[0].reason.contains("`-1`, `0`"), "{:?}", g.ignored);
    // "upstairs" needs to know where the robot is: the map has no start.
    let g = e.ground("the kitchen upstairs").unwrap();
    assert!(g.ignored[0].reason.contains("--from"), "{:?}", g.ignored);
}

#[test]
fn egocentric_directions_turn_with_the_robot() {
    use beliefnav_engine::Pose;
    let e = engine("maps/spine.geojson");
    // In the main hallway (H1, running east-west): facing east, the left is the north row.
    let at = |heading_deg| {
        Some(Pose {
            x: 8.0,
            y: 1.5,
            heading_deg,
        })
    };
    let side = |heading| {
        let g = e
            .ground(
                beliefnav_engine::Query::new("the conference room on your left")
                    .at_opt(at(heading)),
            )
            .unwrap();
        let step = g
            .trace
            .iter()
            .find(|t| t.chain.rule.starts_with("egocentric"))
            .unwrap();
        assert!(
            step.note
                .as_deref()
                .unwrap()
                .starts_with("frame: robot, in H1"),
            "{:?}",
            step.note
        );
        g.goal.unwrap().id
    };
    assert!(
        side(0.0).starts_with('2'),
        "facing east, left is north: {}",
        side(0.0)
    );
    assert!(
        side(180.0).starts_with('1'),
        "facing west, left is south: {}",
        side(180.0)
    );
    // Without a pose the frame is unknown: reported, not guessed.
    let g = e.ground("the conference room on your left").unwrap();
    assert_ne!(g.status, Status::Ok);
    assert!(
        g.ignored.iter().any(|i| i.reason.contains("--at")),
        "{:?}",
        g.ignored
    );
}

#[test]
fn an_area_on_two_levels_joins_them() {
    // The stairs S1 are tagged on levels "-1;0" (as OSM does): they open onto both floors.
    let e = engine("tests/fixtures/basement.ron");
    let g = e
        .ground(beliefnav_engine::Query::new("the kitchen").from("B01"))
        .unwrap();
    let plan = e
        .plan(&g, Some("B01"), beliefnav_engine::plan::Planner::Shortest)
        .unwrap()
        .expect("a path up the stairs");
    assert_eq!(plan.areas.first().map(String::as_str), Some("B01"));
    assert_eq!(plan.areas.last().map(String::as_str), Some("G01"));
    assert!(plan.areas.iter().any(|a| a == "S1"), "{:?}", plan.areas);
}
