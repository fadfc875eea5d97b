//! Walls and thresholds (engine/src/relations/wall.rs, outside.rs, passes.rs): "along the south
//! wall", "right outside X", "the hallway that runs past A and B".

use beliefnav_engine::map::{Map, RawArea, RawMap};
use beliefnav_engine::result::Grounding;
use beliefnav_engine::{rules::Rules, Engine};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn rules() -> Rules {
    Rules::load(format!("{ROOT}/rules/default.ron").as_ref()).unwrap()
}

fn engine(map: &str) -> Engine {
    let rules = rules();
    let map = Map::load(format!("{ROOT}/{map}").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

fn goal(g: &Grounding) -> String {
    g.goal.as_ref().map(|g| g.id.clone()).unwrap_or_default()
}

/// The areas holding at least a tenth of the top probability.
fn candidates(g: &Grounding) -> Vec<String> {
    let top = g.top.first().map_or(0.0, |t| t.p);
    g.top
        .iter()
        .filter(|t| t.p >= 0.1 * top)
        .map(|t| t.id.clone())
        .collect()
}

fn note(g: &Grounding, rule: &str) -> String {
    g.trace
        .iter()
        .find(|t| t.chain.rule.starts_with(rule))
        .and_then(|t| t.note.clone())
        .unwrap_or_default()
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
            &(|a: &beliefnav_engine::map::Area| (a.hi.x - box_hi.x).abs() < 0.01)
                as &dyn Fn(&beliefnav_engine::map::Area) -> bool,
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
fn plaza() -> Engine {
    let rect = |id: &str, cat: &str, x0: f64, y0: f64, x1: f64, y1: f64| {
        RawArea::new(id, cat, vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
    };
    let raw = RawMap {
        name: "plaza".into(),
        north: 90.0,
        georef: None,
        start: None,
        areas: vec![
            rect("hall", "area", 0.0, 0.0, 20.0, 10.0),
            rect("door", "exit", 8.0, -1.0, 12.0, 0.0),
            rect("plaza", "area", 0.0, -15.0, 20.0, -1.0),
            rect("shop", "room", 20.0, 0.0, 26.0, 10.0),
        ],
        doors: vec![],
    };
    let rules = rules();
    let map = Map::from_raw(raw, &rules.file.map).unwrap();
    Engine::new(map, rules)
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
