//! Landmarks that name the whole map ("the building", eval/whole.rs), what lies at the end of a
//! landmark with nothing inside ("the exit at the bottom of the lobby", relations/inside.rs) and
//! "the far end" with the robot's position unknown (relations/end.rs).

use crate::common;

use beliefnav_engine::map::Map;
use beliefnav_engine::result::{Grounding, Status};
use beliefnav_engine::{rules::Rules, Engine};
use common::{engine, engine_of, goal, raw_map, rect, ROOT};

fn spine() -> Engine {
    engine("maps/spine.geojson")
}

fn spine_with(edit: impl Fn(String) -> String) -> Engine {
    let text = std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap();
    let rules = Rules::from_str(&edit(text), "edited.ron").unwrap();
    let map = Map::load(
        format!("{ROOT}/maps/spine.geojson").as_ref(),
        &rules.file.map,
    )
    .unwrap();
    Engine::new(map, rules)
}

fn rules_of(g: &Grounding) -> Vec<String> {
    g.chain.iter().map(|c| c.rule.clone()).collect()
}

fn ranked(g: &Grounding) -> Vec<&str> {
    g.top.iter().map(|t| t.id.as_str()).collect()
}

#[test]
fn a_side_of_the_building_is_a_region_of_the_map() {
    let e = spine();
    let g = e
        .ground("the exit on the south side of the building")
        .unwrap();
    assert_eq!(goal(&g), "X1", "{:?}", g.top);
    assert!(
        rules_of(&g).iter().any(|r| r == "whole_map[\"building\"]"),
        "{:?}",
        g.chain
    );
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
    assert_eq!(g.status, Status::Ok);
    // The east side of the same building is another exit: the direction is read, not dropped.
    let g = e
        .ground("the exit on the east side of the building")
        .unwrap();
    assert_eq!(goal(&g), "X3", "{:?}", g.top);
}

#[test]
fn being_in_the_building_changes_nothing() {
    let e = spine();
    let with = e
        .ground("the biggest meeting room in the building")
        .unwrap();
    let without = e.ground("the biggest meeting room").unwrap();
    assert_eq!(ranked(&with), ranked(&without));
    assert_eq!(with.status, without.status);
    assert!(with.ignored.is_empty(), "{:?}", with.ignored);
    assert!(
        rules_of(&with).iter().any(|r| r.contains("whole_map")),
        "{:?}",
        with.chain
    );
}

#[test]
fn the_wall_of_the_building_is_the_outline() {
    let e = spine();
    let with = e
        .ground("the phone booth along the south wall of the building")
        .unwrap();
    let without = e.ground("the phone booth along the south wall").unwrap();
    assert_eq!(ranked(&with), ranked(&without));
    assert!(with.ignored.is_empty(), "{:?}", with.ignored);
}

#[test]
fn outside_the_whole_map_is_nowhere() {
    // "north of the building": no area lies outside it, so the landmark names nothing.
    let g = spine().ground("the exit north of the building").unwrap();
    assert!(
        g.ignored.iter().any(|i| i.text.contains("north of")),
        "{:?}",
        g.ignored
    );
    assert_ne!(g.status, Status::Ok);
}

#[test]
fn an_area_named_building_stays_a_landmark() {
    // A campus: the building is an area that contains rooms, so "the south side of the
    // building" is inside that area, not the south of the whole map.
    let e = engine_of(raw_map(
        "campus",
        vec![
            rect("B", "building", 0.0, 0.0, 20.0, 20.0),
            rect("r-n", "room", 5.0, 14.0, 15.0, 19.0),
            rect("r-s", "room", 5.0, 1.0, 15.0, 6.0),
            rect("far-s", "room", 30.0, -30.0, 40.0, -20.0),
        ],
    ));
    let g = e
        .ground("the room on the south side of the building")
        .unwrap();
    assert_eq!(goal(&g), "r-s", "{:?}", g.top);
    assert!(
        !rules_of(&g).iter().any(|r| r.contains("whole_map")),
        "{:?}",
        g.chain
    );
    // Without such an area the same phrase is the south of the map.
    let e = engine_of(raw_map(
        "floor",
        vec![
            rect("r-n", "room", 5.0, 14.0, 15.0, 19.0),
            rect("r-s", "room", 5.0, 1.0, 15.0, 6.0),
            rect("far-s", "room", 30.0, -30.0, 40.0, -20.0),
        ],
    ));
    let g = e
        .ground("the room on the south side of the building")
        .unwrap();
    assert_eq!(goal(&g), "far-s", "{:?}", g.top);
}

#[test]
fn what_lies_at_the_end_of_a_landmark_belongs_to_that_end() {
    let e = spine();
    // The main entrance is outside the lobby, against its south wall.
    let g = e.ground("the exit at the bottom of the lobby").unwrap();
    assert_eq!(goal(&g), "X1", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok);
    // With no head of another kind, the landmark's own end stays the answer.
    assert_eq!(
        goal(&e.ground("the north end of the west wing").unwrap()),
        "WW"
    );
    // The weight is RON's: at 0, nothing beyond the end is in play and the exits tie.
    let off = spine_with(|t| t.replace("end_neighbour_weight: 0.3", "end_neighbour_weight: 0.0"));
    let g = off.ground("the exit at the bottom of the lobby").unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
}

#[test]
fn the_far_end_of_a_wing_is_away_from_the_middle() {
    let e = spine();
    let g = e
        .ground("the exit at the far end of the west wing")
        .unwrap();
    assert_eq!(goal(&g), "X2", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok);
    let g = e
        .ground("the exit at the far end of the east wing")
        .unwrap();
    assert_eq!(goal(&g), "X3", "{:?}", g.top);
    // A corridor through the middle has no far end from there: both ends stay in play.
    let g = e.ground("the room at the far end of the hallway").unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
}

#[test]
fn out_is_a_particle_of_the_opener() {
    let g = spine().ground("head out to the east exit").unwrap();
    assert_eq!(goal(&g), "X3");
    assert!(g.unmatched.is_empty(), "{:?}", g.unmatched);
    assert_eq!(g.status, Status::Ok);
}

#[test]
fn a_word_in_front_of_what_an_area_is_does_not_name_it() {
    // An open-plan studio holds the word "plan", but is no plan: "the bottom left corner of
    // the plan" is the map's; a map with an area that *is* a plan keeps it as the landmark.
    let office = |id: &str, x0: f64, y0: f64| rect(id, "office", x0, y0, x0 + 10.0, y0 + 5.0);
    let mut studio = rect("st", "open area", 20.0, 0.0, 40.0, 10.0);
    studio.subcategory = Some("open-plan studio".into());
    let areas = vec![
        rect("c", "corridor", 0.0, 10.0, 40.0, 13.0),
        office("sw", 0.0, 0.0),
        office("w2", 10.0, 0.0),
        office("nw", 0.0, 13.0),
        office("n2", 10.0, 13.0),
        studio,
    ];
    let e = engine_of(raw_map("studio", areas));
    let g = e
        .ground("the office in the bottom left corner of the plan")
        .unwrap();
    assert_eq!(goal(&g), "sw", "{:?}", g.trace);
    assert!(
        rules_of(&g).iter().any(|r| r.contains("whole_map")),
        "{:?}",
        rules_of(&g)
    );
}
