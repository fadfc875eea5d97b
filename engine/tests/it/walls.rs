//! Walls and thresholds (engine/src/relations/wall.rs, outside.rs, passes.rs): "along the south
//! wall", "right outside X", "the hallway that runs past A and B".

use crate::common;
use beliefnav_engine::map::Area;
use beliefnav_engine::result::Grounding;
use common::{engine, engine_of, goal, note, raw_map, rect};

/// The areas holding at least a tenth of the top probability.
fn candidates(g: &Grounding) -> Vec<String> {
    let top = g.top.first().map_or(0.0, |t| t.p);
    g.top
        .iter()
        .filter(|t| t.p >= 0.1 * top)
        .map(|t| t.id.clone())
        .collect()
}

#[test]
fn along_a_wall_keeps_the_areas_on_that_side_of_the_outline() {
    let e = engine("maps/office.ron");
    let box_hi = e.map.hi;
    let box_lo = e.map.lo;
    // maps/office.ron is an 80 m x 50 m rectangle: its east wall is x = 80.
    for (phrase, on_wall) in [
        (
            "the office along the east wall",
            &(|a: &Area| (a.hi.x - box_hi.x).abs() < 0.01) as &dyn Fn(&Area) -> bool,
        ),
        ("the meeting room against the north wall", &|a| {
            (a.hi.y - box_hi.y).abs() < 0.01
        }),
        ("the office on the south wall", &|a| {
            (a.lo.y - box_lo.y).abs() < 0.01
        }),
    ] {
        let g = e.ground(phrase).unwrap();
        let c = candidates(&g);
        assert!(!c.is_empty(), "{phrase}");
        for id in &c {
            let a = &e.map.areas[e.map.index_of(id).unwrap()];
            assert!(
                on_wall(a),
                "{phrase}: {id} is not on that wall ({:?})",
                g.top
            );
        }
        assert!(
            note(&g, "walls").starts_with("frame: map; the building's side facing"),
            "{phrase}"
        );
    }
    // The outside wall of a part of the building: what is in it or by it on the outline.
    let e = engine("maps/spine.geojson");
    let g = e
        .ground(
            "the door at the far west end of the building, on the outside wall of the west wing",
        )
        .unwrap();
    assert_eq!(goal(&g), "X2", "{:?}", g.top);
}

/// A hall with an exit to a mapped plaza outside.
fn plaza() -> beliefnav_engine::Engine {
    engine_of(raw_map(
        "plaza",
        vec![
            rect("hall", "area", 0.0, 0.0, 20.0, 10.0),
            rect("door", "exit", 8.0, -1.0, 12.0, 0.0),
            rect("plaza", "area", 0.0, -15.0, 20.0, -1.0),
            rect("shop", "room", 20.0, 0.0, 26.0, 10.0),
        ],
    ))
}

#[test]
fn right_outside_is_the_area_beyond_the_door() {
    let e = plaza();
    // Outside the exit is the plaza; inside it, the hall (the existing threshold rule).
    let g = e.ground("right outside the exit").unwrap();
    assert_eq!(goal(&g), "plaza", "{:?}", g.top);
    assert!(note(&g, "outside").contains("opens onto"), "{:?}", g.trace);
    let g = e.ground("just inside the exit").unwrap();
    assert_eq!(goal(&g), "hall", "{:?}", g.top);
    // Outside a room is what its door opens onto.
    let g = e.ground("right outside the shop").unwrap();
    assert_eq!(goal(&g), "hall", "{:?}", g.top);
    // On a map with nothing outside an exit, the exit itself, said so.
    let e = engine("maps/spine.geojson");
    let g = e.ground("just outside the main entrance").unwrap();
    assert_eq!(goal(&g), "X1");
    assert!(
        note(&g, "outside").contains("nothing is mapped outside"),
        "{:?}",
        g.trace
    );
    let g = e.ground("the spot right outside the kitchen").unwrap();
    assert_eq!(goal(&g), "H1", "{:?}", g.top);
}

#[test]
fn the_hallway_that_runs_past_two_places_is_a_corridor_near_both() {
    let e = engine("maps/office.ron");
    let name = |g: &Grounding| {
        let j = e.map.index_of(&goal(g)).unwrap();
        e.map.areas[j].name.clone().unwrap_or_default()
    };
    for (phrase, corridor) in [
        (
            "the corridor that runs past zion and denali",
            "middle corridor",
        ),
        (
            "the hallway that runs past yosemite and the hardware lab",
            "north corridor",
        ),
        (
            "the corridor passing redwood and the library",
            "south corridor",
        ),
        // A corridor named by what it serves.
        (
            "the hallway serving redwood and the library",
            "south corridor",
        ),
    ] {
        let g = e.ground(phrase).unwrap();
        assert_eq!(name(&g), corridor, "{phrase}: {:?}", g.top);
        assert!(
            note(&g, "passes").starts_with("frame: map; corridors near each"),
            "{phrase}"
        );
    }
    // Of a corridor drawn as segments, one passing the landmarks: zion (221) is on c-m-4.
    let g = e
        .ground("the corridor that runs past zion and denali")
        .unwrap();
    let top2: Vec<&str> = g.top.iter().take(2).map(|t| t.id.as_str()).collect();
    assert!(
        top2.contains(&"c-m-4") && top2.contains(&"c-m-3"),
        "{:?}",
        g.top
    );
}

#[test]
fn up_against_and_either_side_of_are_touching_it() {
    let e = engine("maps/spine.geojson");
    let ids = |g: &Grounding| {
        g.top
            .iter()
            .take(3)
            .map(|t| t.id.clone())
            .collect::<Vec<_>>()
    };
    let next = e.ground("the office next to the kitchen").unwrap();
    for said in [
        "the office up against the kitchen",
        "the office right up against the kitchen",
        "the office against the kitchen",
    ] {
        let g = e.ground(said).unwrap();
        assert!(g.ignored.is_empty(), "{said}: {:?}", g.ignored);
        assert_eq!(ids(&g), ids(&next), "{said}");
    }
    // Whitney (209) has phone booth 210 on one side.
    let g = e.ground("the phone booth either side of whitney").unwrap();
    assert_eq!(goal(&g), "210", "{:?}", g.top);
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
}
