//! A plan drawn as separate buildings (engine/src/map/parts.rs, engine/src/eval/parts.rs): a
//! building word with a direction or size is one of the parts, ranked as a whole; on a plan of
//! one piece the same words keep their old reading.

use beliefnav_engine::map::RawArea;
use beliefnav_engine::result::{Grounding, Status};
use beliefnav_engine::{Engine, Query};

use crate::common::{engine_of, goal, raw_map, rect};

fn kind(mut a: RawArea, sub: &str) -> RawArea {
    a.subcategory = Some(sub.into());
    a
}

/// A small building of a corridor with a classroom on each side, its south-west corner at
/// (`x`, `y`).
fn building(tag: &str, x: f64, y: f64) -> Vec<RawArea> {
    vec![
        kind(
            rect(
                &format!("{tag}-c"),
                "corridor",
                x,
                y + 6.0,
                x + 12.0,
                y + 8.0,
            ),
            "corridor",
        ),
        kind(
            rect(&format!("{tag}-n"), "room", x, y + 8.0, x + 12.0, y + 14.0),
            "classroom",
        ),
        kind(
            rect(&format!("{tag}-s"), "room", x, y, x + 12.0, y + 6.0),
            "classroom",
        ),
    ]
}

/// Three buildings drawn apart: west, east and, south between them, a third. The west one is
/// the biggest: it has a lecture hall too.
fn campus() -> Engine {
    let mut areas = building("w", 0.0, 40.0);
    areas.push(kind(
        rect("w-hall", "room", 0.0, 54.0, 12.0, 70.0),
        "auditorium",
    ));
    areas.extend(building("e", 80.0, 40.0));
    areas.extend(building("se", 40.0, 0.0));
    engine_of(raw_map("campus", areas))
}

fn ground(e: &Engine, phrase: &str) -> Grounding {
    e.ground(Query::new(phrase)).unwrap()
}

#[test]
fn a_building_word_picks_one_part_of_a_plan_of_several() {
    let e = campus();
    for (phrase, want) in [
        (
            "the classroom on the north side of the corridor in the western building",
            "w-n",
        ),
        (
            "the classroom south of the corridor in the east building",
            "e-s",
        ),
        ("the northern classroom in the southernmost block", "se-n"),
        (
            "the classroom on the south side of the corridor in the biggest building",
            "w-s",
        ),
    ] {
        let g = ground(&e, phrase);
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok, "{phrase}: {:?}", g.question);
        let note = g
            .trace
            .iter()
            .filter_map(|t| t.note.as_deref())
            .find(|n| n.contains("separate parts"));
        assert!(
            note.is_some_and(|n| n.contains("3 separate parts")),
            "{phrase}"
        );
    }
}

#[test]
fn the_part_is_the_whole_building_not_its_nearest_rooms() {
    // "in the east building" keeps only the east building's areas, not the nearest ones of the
    // others.
    let e = campus();
    let g = ground(&e, "the corridor in the east building");
    assert_eq!(goal(&g), "e-c", "{:?}", g.top);
    assert!(
        g.top.iter().all(|r| r.id == "e-c" || r.p < 0.01),
        "{:?}",
        g.top
    );
}

#[test]
fn on_a_plan_of_one_piece_the_words_are_a_part_of_the_map() {
    // One building only: "the western building" is no part of several, and reads as before
    // (the west of the map, a guess reported as such).
    let e = engine_of(raw_map("one", building("w", 0.0, 0.0)));
    let g = ground(&e, "the classroom in the northern building");
    assert!(
        g.trace
            .iter()
            .filter_map(|t| t.note.as_deref())
            .all(|n| !n.contains("separate parts")),
        "{:?}",
        g.trace
    );
}

#[test]
fn a_locative_in_a_name_says_where_not_what() {
    // "Stairs in reading hall" is stairs: "hall" after "in" is where they are, so "the little
    // hallway" is the corridor, not those stairs.
    let mut stairs = kind(rect("st", "stairs", 20.0, 0.0, 22.0, 2.0), "stairs");
    stairs.name = Some("Stairs in reading hall".into());
    let mut areas = building("w", 0.0, 0.0);
    areas.push(stairs);
    areas.push(kind(
        rect("c2", "corridor", 12.0, 0.0, 40.0, 4.0),
        "corridor",
    ));
    let e = engine_of(raw_map("names", areas));
    let g = ground(&e, "the little hallway");
    assert_eq!(goal(&g), "w-c", "{:?}", g.top);
    let g = ground(&e, "the stairs in reading hall");
    assert_eq!(goal(&g), "st", "{:?}", g.top);
}

/// A regular polygon of `n` corners, radius `r`, centred at (`x`, `y`).
fn polygon(id: &str, sub: &str, n: usize, r: f64, x: f64, y: f64) -> RawArea {
    let pts = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            (x + r * a.cos(), y + r * a.sin())
        })
        .collect();
    kind(RawArea::new(id, "room", pts), sub)
}

#[test]
fn outline_words_rank_by_corners_and_notches() {
    // Three halls: an octagon, a hexagon, a rectangle; two stairs: a U and a plain one.
    let u = RawArea::new(
        "st-u",
        "stairs",
        vec![
            (0.0, 30.0),
            (6.0, 30.0),
            (6.0, 36.0),
            (4.0, 36.0),
            (4.0, 32.0),
            (2.0, 32.0),
            (2.0, 36.0),
            (0.0, 36.0),
        ],
    );
    let e = engine_of(raw_map(
        "outlines",
        vec![
            polygon("oct", "auditorium", 8, 10.0, 0.0, 0.0),
            polygon("hex", "auditorium", 6, 10.0, 40.0, 0.0),
            kind(rect("box", "room", 70.0, -10.0, 90.0, 10.0), "auditorium"),
            kind(u, "stairs"),
            kind(rect("st-i", "stairs", 20.0, 30.0, 26.0, 36.0), "stairs"),
        ],
    ));
    for (phrase, want) in [
        ("the octagonal lecture hall", "oct"),
        ("the eight-sided auditorium", "oct"),
        ("the hexagonal auditorium", "hex"),
        ("the U-shaped stairs", "st-u"),
    ] {
        let g = ground(&e, phrase);
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok, "{phrase}");
    }
}

#[test]
fn a_square_room_is_not_overruled_by_a_slightly_squarer_one() {
    // Two rooms south-west of a hall, the nearer a tenth longer than wide, the farther square.
    // "The square classroom south-west of the hall" is the nearer: both are square to the eye,
    // and the squarer one only a little squarer.
    let e = engine_of(raw_map(
        "square",
        vec![
            kind(rect("hall", "room", 0.0, 0.0, 20.0, 10.0), "auditorium"),
            kind(rect("sw", "room", -12.0, -13.0, -2.0, -2.0), "classroom"),
            kind(rect("s", "room", -6.0, -31.0, 4.0, -21.0), "classroom"),
        ],
    ));
    let g = ground(&e, "the classroom to the southwest of the auditorium");
    assert_eq!(goal(&g), "sw", "without the shape word: {:?}", g.top);
    let g = ground(
        &e,
        "the square classroom to the southwest of the auditorium",
    );
    assert_eq!(goal(&g), "sw", "{:?}", g.top);
}
