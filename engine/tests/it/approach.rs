//! Relations measured from where the robot comes from (relations/before.rs, eval/robot.rs
//! `origin`): "the last room before you reach the lobby", "coming from the west wing, ...".
//!
//! Spine's south row, west to east: 101 102 103 104 105 106(storage) LB(lobby) 111(lab) 112 ...

use crate::common;

use beliefnav_engine::result::Status;
use common::{engine, goal, note};

#[test]
fn before_a_landmark_is_its_near_side_from_the_robot() {
    let e = engine("maps/spine.geojson");
    for (from, want) in [("WW", "106"), ("EW", "111")] {
        let g = e
            .ground(
                beliefnav_engine::Query::new("the last room before you reach the lobby").from(from),
            )
            .unwrap();
        assert_eq!(goal(&g), want, "from {from}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok);
        assert!(note(&g, "before").starts_with("frame: robot approach"));
    }
    // "the next-to-last" is the second before it; the ordinal is not also read as a group pick.
    let g = e
        .ground(beliefnav_engine::Query::new("the next to last room before the lobby").from("WW"))
        .unwrap();
    assert_eq!(goal(&g), "105", "{:?}", g.top);
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
}

#[test]
fn before_with_the_robot_unknown_is_either_side_and_asked_for() {
    // Spine has no start area: with no --from and no pose, "before" has no near side.
    let e = engine("maps/spine.geojson");
    assert!(e.map.start.is_none());
    let g = e
        .ground("the last room before you reach the lobby")
        .unwrap();
    assert!(
        g.ignored
            .iter()
            .any(|i| i.reason.contains("coming from where")),
        "{:?}",
        g.ignored
    );
    assert_ne!(g.status, Status::Ok);
    // The rooms either side of the lobby in its row (106 west, 111 east) are both read, and
    // ahead of the rooms further along it.
    let rank = |id: &str| g.top.iter().position(|t| t.id == id);
    for id in ["106", "111"] {
        assert!(rank(id).is_some_and(|r| r < 3), "{id}: {:?}", g.top);
    }
    // The rest of the phrase may then pick one side.
    let g = e
        .ground("the last room before the lobby, the one west of the lobby")
        .unwrap();
    assert_eq!(
        g.goal.as_ref().map(|g| g.id.as_str()),
        Some("106"),
        "{:?}",
        g.top
    );
    assert_ne!(g.status, Status::Ok);
}

#[test]
fn coming_from_a_place_measures_from_it() {
    let e = engine("maps/spine.geojson");
    for (phrase, want) in [
        (
            "coming from the west wing along the south side, go to the last room before you reach the lobby",
            "106",
        ),
        ("coming from the east wing, go to the last room before you reach the lobby", "111"),
        ("the last room before the lobby, coming from the east wing", "111"),
        ("the last room before the lobby coming from the west wing", "106"),
    ] {
        let g = e.ground(phrase).unwrap();
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        assert!(
            g.chain.iter().any(|c| c.rule.starts_with("origins[")),
            "{phrase}: {:?}",
            g.chain
        );
        assert!(note(&g, "origins").starts_with("frame: robot; it comes from"));
    }
    // The phrase's origin wins over --from.
    let g = e
        .ground(
            beliefnav_engine::Query::new(
                "coming from the east wing, go to the last room before you reach the lobby",
            )
            .from("WW"),
        )
        .unwrap();
    assert_eq!(goal(&g), "111", "{:?}", g.top);
    // An origin that names nothing is reported.
    let g = e
        .ground("coming from the zeppelin hangar, go to the last room before the lobby")
        .unwrap();
    assert!(
        g.ignored
            .iter()
            .any(|i| i.reason.contains("comes from matched nothing")),
        "{:?}",
        g.ignored
    );
}

#[test]
fn with_no_robot_position_a_direction_of_travel_says_which_side_is_past_and_before() {
    // Spine's north row, west to east: ... 207 208 (kitchen) 209 ...; no start area.
    let e = engine("maps/spine.geojson");
    let goal = |phrase: &str| {
        let g = e.ground(phrase).unwrap();
        (g.goal.map(|g| g.id), g.top.len())
    };
    let east = goal("the first room past the kitchen, going east");
    let west = goal("the first room past the kitchen, going west");
    assert_eq!(east.0.as_deref(), Some("209"), "{east:?}");
    assert_eq!(west.0.as_deref(), Some("207"), "{west:?}");
    assert_eq!(
        goal("the last room before the kitchen, going east")
            .0
            .as_deref(),
        Some("207")
    );
    // The trace says where the side came from.
    let g = e
        .ground("the first room past the kitchen, going east")
        .unwrap();
    assert!(
        g.trace.iter().any(|t| t
            .note
            .as_deref()
            .is_some_and(|n| n.starts_with("frame: direction of travel"))),
        "{:?}",
        g.trace
    );
    // Without it, "past" has no side.
    let g = e.ground("the first room past the kitchen").unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
}
