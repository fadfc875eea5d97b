//! The building's outline (engine/src/relations/outline.rs): "inner" and "outer" rank by the
//! distance to it.

use crate::common;
use common::{engine, engine_of, goal, raw_map, rect};

/// A hall with one stair in a corner, on the outer wall, and one in the middle.
fn two_stairs() -> beliefnav_engine::map::RawMap {
    raw_map(
        "hall",
        vec![
            rect("hall", "area", 0.0, 0.0, 30.0, 20.0),
            rect("corner", "stairs", 0.0, 0.0, 3.0, 5.0),
            rect("middle", "stairs", 14.0, 8.0, 17.0, 12.0),
        ],
    )
}

#[test]
fn inner_and_outer_rank_by_the_distance_to_the_outline() {
    let e = engine_of(two_stairs());
    for (phrase, want) in [
        ("the inner of the two stairs", "middle"),
        ("the innermost stairs", "middle"),
        ("the outer of the two stairs", "corner"),
    ] {
        let g = e.ground(phrase).unwrap();
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        let step = g
            .trace
            .iter()
            .find(|t| t.chain.rule.starts_with("depths"))
            .expect("a depth step");
        assert!(
            step.note.as_deref().unwrap_or("").contains("outline"),
            "{:?}",
            step.note
        );
    }
}

#[test]
fn the_inner_phone_room_of_the_office_is_far_from_its_outer_walls() {
    // maps/office.ron is an 80 m x 50 m rectangle: its outline is the map's box.
    let e = engine("maps/office.ron");
    let (lo, hi) = (e.map.lo, e.map.hi);
    let margin = |id: &str| {
        let a = &e.map.areas[e.map.index_of(id).unwrap()];
        (a.lo.x - lo.x)
            .min(a.lo.y - lo.y)
            .min(hi.x - a.hi.x)
            .min(hi.y - a.hi.y)
    };
    let g = e.ground("the inner phone room").unwrap();
    let inner = goal(&g);
    assert!(margin(&inner) >= 10.0, "{inner}: {}", margin(&inner));
    let g = e.ground("the outermost office").unwrap();
    let outer = goal(&g);
    assert!(margin(&outer) <= 0.01, "{outer}: {}", margin(&outer));
    // A single candidate has nothing to rank: reported, not guessed.
    let g = e.ground("the inner kitchen").unwrap();
    assert!(
        g.ignored.iter().any(|i| i.reason.starts_with("depth:")),
        "{:?}",
        g.ignored
    );
}

#[test]
fn the_corner_room_has_outside_walls_on_two_sides_that_meet() {
    // Three rooms in a row north of a corridor: the end rooms are corners, the middle one has
    // one outside wall (north).
    let e = engine_of(raw_map(
        "row",
        vec![
            rect("west", "office", 0.0, 5.0, 5.0, 10.0),
            rect("mid", "office", 5.0, 5.0, 10.0, 10.0),
            rect("east", "office", 10.0, 5.0, 15.0, 10.0),
            rect("hall", "corridor", 0.0, 0.0, 15.0, 5.0),
        ],
    ));
    let g = e.ground("the corner office").unwrap();
    let top: Vec<&str> = g.top.iter().take(2).map(|t| t.id.as_str()).collect();
    assert!(
        top.contains(&"west") && top.contains(&"east"),
        "{:?}",
        g.top
    );
    let mid = g.top.iter().find(|t| t.id == "mid").map_or(0.0, |t| t.p);
    assert!(mid < 0.05, "{:?}", g.top);
    // Two corners: a question, not a guess; a side picks one.
    assert_ne!(g.status, beliefnav_engine::result::Status::Ok);
    assert_eq!(
        goal(&e.ground("the corner office on the east side").unwrap()),
        "east"
    );
    // No corner among the candidates is reported.
    let g = e.ground("the corner corridor").unwrap();
    assert!(
        g.ignored.iter().any(|i| i.text == "corner"),
        "{:?}",
        g.ignored
    );
}
