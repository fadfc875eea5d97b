//! The wings of a building (engine/src/map/wings.rs, engine/src/eval/parts.rs): a U-shaped
//! floor has three straight arms, a plain one none; "the west wing" is the westernmost arm as
//! a whole, and a side of it runs its whole length even when the building is drawn askew.

use beliefnav_engine::map::{Map, RawArea};
use beliefnav_engine::result::Grounding;
use beliefnav_engine::{Engine, Query};

use crate::common::{engine_of, raw_map, rules};

/// A rectangle turned by `turn` degrees about the origin.
fn room(id: &str, sub: &str, (x0, y0, x1, y1): (f64, f64, f64, f64), turn: f64) -> RawArea {
    let (c, s) = (turn.to_radians().cos(), turn.to_radians().sin());
    let r = |x: f64, y: f64| (x * c - y * s, x * s + y * c);
    let mut a = RawArea::new(
        id,
        if sub == "corridor" {
            "corridor"
        } else {
            "room"
        },
        vec![r(x0, y0), r(x1, y0), r(x1, y1), r(x0, y1)],
    );
    a.subcategory = Some(sub.into());
    a
}

/// A U-shaped floor, turned by `turn` degrees: a west and an east arm running north (a
/// corridor with offices on both sides), joined along the south by a bar of meeting rooms
/// off a corridor; an auditorium closes the north end of the west arm, and a second one
/// juts out west at the foot of it, the farthest-west area of the plan.
fn u_floor(turn: f64) -> Vec<RawArea> {
    let mut a = Vec::new();
    let mut add = |id: String, sub: &str, r: (f64, f64, f64, f64)| a.push(room(&id, sub, r, turn));
    for (arm, x) in [("w", 0.0), ("e", 60.0)] {
        add(
            format!("{arm}-corridor"),
            "corridor",
            (x, 0.0, x + 3.0, 60.0),
        );
        for k in 0..10 {
            let y = 6.0 * k as f64;
            add(format!("{arm}-W{k}"), "office", (x - 8.0, y, x, y + 6.0));
            add(
                format!("{arm}-E{k}"),
                "office",
                (x + 3.0, y, x + 11.0, y + 6.0),
            );
        }
    }
    add("bar-corridor".into(), "corridor", (11.0, 0.0, 52.0, 3.0));
    for k in 0..5 {
        let x = 11.0 + 8.2 * k as f64;
        add(format!("bar-{k}"), "meeting room", (x, 3.0, x + 8.2, 11.0));
        add(format!("bar-s{k}"), "meeting room", (x, -8.0, x + 8.2, 0.0));
    }
    add("aud-north".into(), "auditorium", (-8.0, 60.0, 11.0, 72.0));
    add("aud-foot".into(), "auditorium", (-22.0, -6.0, -8.0, 8.0));
    a
}

fn ground(e: &Engine, phrase: &str) -> Grounding {
    e.ground(Query::new(phrase)).unwrap()
}

fn map_of(areas: Vec<RawArea>) -> Map {
    Map::from_raw(raw_map("u", areas), &rules().file.map).unwrap()
}

/// The wing of the area `id`.
fn wing_of(map: &Map, id: &str) -> Option<usize> {
    map.wings().of[map.index_of(id).unwrap()]
}

#[test]
fn a_u_shaped_floor_has_three_wings_each_a_whole_arm() {
    let map = map_of(u_floor(0.0));
    let wings = map.wings();
    assert_eq!(wings.members.len(), 3, "{wings:?}");
    let west = wing_of(&map, "w-corridor");
    let east = wing_of(&map, "e-corridor");
    let bar = wing_of(&map, "bar-2");
    assert!(west.is_some() && east.is_some() && bar.is_some());
    assert!(west != east && west != bar && east != bar);
    for k in 3..10 {
        assert_eq!(wing_of(&map, &format!("w-W{k}")), west, "w-W{k}");
        assert_eq!(wing_of(&map, &format!("e-E{k}")), east, "e-E{k}");
    }
    assert_eq!(wing_of(&map, "aud-north"), west);
    // Each arm runs north, the bar east.
    let axis = |w: Option<usize>| wings.axis[w.unwrap()];
    assert!((axis(west) - 90.0).abs() < 15.0, "{}", axis(west));
    assert!((axis(east) - 90.0).abs() < 15.0, "{}", axis(east));
    let bar_axis = axis(bar);
    assert!(!(15.0..=165.0).contains(&bar_axis), "{bar_axis}");
}

#[test]
fn a_plain_strip_has_one_run_and_so_no_wings() {
    let areas: Vec<RawArea> = u_floor(0.0)
        .into_iter()
        .filter(|a| a.id.starts_with("bar"))
        .collect();
    let map = map_of(areas);
    assert_eq!(map.wings().members.len(), 1, "{:?}", map.wings());
    let e = engine_of(raw_map(
        "bar",
        u_floor(0.0)
            .into_iter()
            .filter(|a| a.id.starts_with("bar"))
            .collect(),
    ));
    let g = ground(&e, "the meeting room in the west wing");
    assert!(
        !g.trace.iter().any(|t| t.chain.rule.contains("wing_heads")),
        "{:?}",
        g.trace
    );
}

#[test]
fn an_arm_crossed_half_way_by_another_stays_one_wing() {
    // The bar meets the west arm half-way up instead of at its foot: the cells where they
    // cross cut the arm in two, and the two halves are one wing again.
    let mut areas = Vec::new();
    areas.push(room("w-corridor", "corridor", (0.0, 0.0, 3.0, 80.0), 0.0));
    for k in 0..13 {
        let y = 6.0 * k as f64;
        areas.push(room(
            &format!("w-W{k}"),
            "office",
            (-8.0, y, 0.0, y + 6.0),
            0.0,
        ));
        if !(5..=7).contains(&k) {
            areas.push(room(
                &format!("w-E{k}"),
                "office",
                (3.0, y, 11.0, y + 6.0),
                0.0,
            ));
        }
    }
    areas.push(room(
        "bar-corridor",
        "corridor",
        (3.0, 36.0, 90.0, 42.0),
        0.0,
    ));
    for k in 0..10 {
        let x = 11.0 + 8.0 * k as f64;
        areas.push(room(
            &format!("bar-n{k}"),
            "meeting room",
            (x, 42.0, x + 8.0, 50.0),
            0.0,
        ));
        areas.push(room(
            &format!("bar-s{k}"),
            "meeting room",
            (x, 28.0, x + 8.0, 36.0),
            0.0,
        ));
    }
    let map = map_of(areas);
    let north = wing_of(&map, "w-W12");
    assert!(north.is_some());
    assert_eq!(wing_of(&map, "w-W0"), north, "{:?}", map.wings());
    assert_ne!(wing_of(&map, "bar-n5"), north);
}

#[test]
fn the_north_end_of_the_west_wing_is_the_end_of_that_arm() {
    let e = engine_of(raw_map("u", u_floor(0.0)));
    let g = ground(&e, "the auditorium at the north end of the west wing");
    assert_eq!(crate::common::goal(&g), "aud-north", "{:?}", g.trace);
    let step = g
        .trace
        .iter()
        .find(|t| t.chain.rule.contains("wing_heads"))
        .unwrap_or_else(|| panic!("{:?}", g.trace));
    assert!(
        step.note.as_deref().unwrap_or("").contains("3 wings"),
        "{:?}",
        step.note
    );
}

#[test]
fn a_side_of_a_wing_drawn_askew_runs_its_whole_length() {
    // Turned 25 degrees, the west arm's north end lies farther west than the east offices at
    // its foot: the west side is still the offices west of its corridor, end to end.
    let e = engine_of(raw_map("u", u_floor(25.0)));
    let g = ground(&e, "the office on the west side of the west wing");
    let map = &e.world.map;
    let west: f64 = g
        .belief
        .iter()
        .filter(|(i, _)| map.areas[*i].id.starts_with("w-W"))
        .map(|(_, p)| p)
        .sum();
    assert!(west > 0.9, "{west} {:?}", g.trace);
    // Along its whole length: the west offices near both ends weigh alike (the one at the
    // very foot lies where the auditorium juts out, and goes with it).
    let p = |id: &str| {
        let i = map.index_of(id).unwrap();
        g.belief.iter().find(|x| x.0 == i).map_or(0.0, |x| x.1)
    };
    let (foot, head) = (p("w-W1"), p("w-W9"));
    assert!(foot > 0.5 * head && head > 0.5 * foot, "{foot} {head}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, ..Default::default() })]

    /// Whatever the plan (rooms of any size strewn anywhere, on one level or two), the wings
    /// are a partition of the areas they reach, each wing's centre and direction are finite,
    /// and "the west wing" grounds without a panic.
    #[test]
    fn any_plan_gives_wings_that_partition_its_areas(
        rooms in proptest::collection::vec((-200.0f64..200.0, -200.0f64..200.0, 0.2f64..60.0, 0.2f64..60.0, proptest::bool::ANY), 1..40),
    ) {
        let areas: Vec<RawArea> = rooms
            .iter()
            .enumerate()
            .map(|(k, &(x, y, w, h, up))| {
                let mut a = room(&format!("r{k}"), "office", (x, y, x + w, y + h), 0.0);
                a.level = Some(if up { "1" } else { "0" }.into());
                a
            })
            .collect();
        let e = engine_of(raw_map("strewn", areas));
        let map = &e.world.map;
        let wings = map.wings();
        proptest::prop_assert_eq!(wings.of.len(), map.len());
        for (i, w) in wings.of.iter().enumerate() {
            if let Some(w) = w {
                proptest::prop_assert!(wings.members[*w].contains(&i));
            }
        }
        let total: usize = wings.members.iter().map(Vec::len).sum();
        proptest::prop_assert_eq!(total, wings.of.iter().flatten().count());
        for (c, a) in wings.centre.iter().zip(&wings.axis) {
            proptest::prop_assert!(c.x.is_finite() && c.y.is_finite() && a.is_finite());
            proptest::prop_assert!((0.0..180.0).contains(a), "{a}");
        }
        let g = e.ground(Query::new("the office at the north end of the west wing")).unwrap();
        proptest::prop_assert!(g.belief.iter().all(|(_, p)| p.is_finite()));
    }
}

#[test]
fn the_inner_side_of_a_wing_faces_the_middle_of_the_floor() {
    // The U's courtyard lies east of its west arm and west of its east arm, whichever way the
    // plan is turned: the inner side of the west wing is the row east of its corridor.
    for turn in [0.0, 25.0] {
        let e = engine_of(raw_map("u", u_floor(turn)));
        for (phrase, row) in [
            ("the office on the inner side of the west wing", "w-E"),
            ("the office on the outer side of the west wing", "w-W"),
            ("the office on the inner side of the east wing", "e-W"),
            ("the office along the outer side of the east wing", "e-E"),
        ] {
            let g = ground(&e, phrase);
            assert!(
                g.top.len() >= 3 && g.top.iter().all(|t| t.id.starts_with(row)),
                "{phrase} (turned {turn}): {:?}",
                g.top
            );
            let note = g
                .trace
                .iter()
                .filter_map(|t| t.note.as_deref())
                .find(|n| n.contains("middle of the floor"));
            assert!(
                note.is_some(),
                "{phrase}: the trace says where the middle is"
            );
            // The middle is read from the plan's shape: a guess, so the answer asks.
            assert_ne!(
                g.status,
                beliefnav_engine::result::Status::Ok,
                "{phrase}: {:?}",
                g.top
            );
        }
    }
}

#[test]
fn a_landmark_in_the_middle_of_its_floor_has_no_inner_side() {
    // A square room with rooms all round it: its centre is the floor's; no side faces it, and
    // the phrase says so rather than picking one.
    let mut areas = vec![room("core", "meeting room", (0.0, 0.0, 10.0, 10.0), 0.0)];
    for (k, r) in [
        (-10.0, 0.0, 0.0, 10.0),
        (10.0, 0.0, 20.0, 10.0),
        (0.0, -10.0, 10.0, 0.0),
        (0.0, 10.0, 10.0, 20.0),
    ]
    .into_iter()
    .enumerate()
    {
        areas.push(room(&format!("o{k}"), "office", r, 0.0));
    }
    let e = engine_of(raw_map("square", areas));
    let g = ground(&e, "the office on the inner side of the meeting room");
    assert_ne!(
        g.status,
        beliefnav_engine::result::Status::Ok,
        "{:?}",
        g.top
    );
    assert!(
        g.ignored.iter().any(|i| i.text.contains("inner side")),
        "{:?}",
        g.ignored
    );
}
