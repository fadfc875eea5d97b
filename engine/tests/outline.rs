//! The building's outline (engine/src/relations/outline.rs): "inner" and "outer" rank by the
//! distance to it.

use beliefnav_engine::map::{Map, RawArea, RawMap};
use beliefnav_engine::result::Grounding;
use beliefnav_engine::{rules::Rules, Engine};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn rules() -> Rules {
    Rules::load(format!("{ROOT}/rules/default.ron").as_ref()).unwrap()
}

fn engine_of(raw: RawMap) -> Engine {
    let rules = rules();
    let map = Map::from_raw(raw, &rules.file.map).unwrap();
    Engine::new(map, rules)
}

fn office() -> Engine {
    let rules = rules();
    let map = Map::load(format!("{ROOT}/maps/office.ron").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

fn goal(g: &Grounding) -> String {
    g.goal.as_ref().map(|g| g.id.clone()).unwrap_or_default()
}

fn rect(id: &str, category: &str, x0: f64, y0: f64, x1: f64, y1: f64) -> RawArea {
    RawArea::new(id, category, vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
}

/// A hall with one stair in a corner, on the outer wall, and one in the middle.
fn two_stairs() -> RawMap {
    RawMap {
        name: "hall".into(),
        north: 90.0,
        georef: None,
        start: None,
        areas: vec![
            rect("hall", "area", 0.0, 0.0, 30.0, 20.0),
            rect("corner", "stairs", 0.0, 0.0, 3.0, 5.0),
            rect("middle", "stairs", 14.0, 8.0, 17.0, 12.0),
        ],
        doors: vec![],
    }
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
    let e = office();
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
