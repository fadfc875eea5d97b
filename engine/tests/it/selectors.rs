//! Honesty and the spatial language beyond the paper, on the shipped maps: the head decides the
//! kind, unknown relations are reported, and the selectors (superlative, order, group,
//! exclusion) pick among the candidates the rest of the phrase leaves.
//!
//! `maps/spine.geojson`, north row west to east: 201 202 203(phone) 204 205 206 207 208(kitchen)
//! 209(whitney) 210(phone) 211 212 213 214; south row: 101 102(phone) 103 104 105 106 LB 111(lab)
//! 112(lab) 113(phone) 114 115 116; WW / EW the wings, X2 / X3 their exits, X1 the main entrance.

use beliefnav_engine::result::{Grounding, Status, StepKind};
use beliefnav_engine::{map::Map, rules::Rules, Engine};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn engine(map: &str) -> Engine {
    let rules = crate::common::rules();
    let map = Map::load(format!("{ROOT}/{map}").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

fn ground(e: &Engine, phrase: &str) -> Grounding {
    e.ground(phrase)
        .unwrap_or_else(|err| panic!("{phrase}: {err}"))
}

/// `is!(engine, "phrase" => "id")`: grounded `ok` to that area, with a step of `kind`.
macro_rules! is {
    ($e:expr, $phrase:expr => $id:expr, $kind:expr) => {{
        let g = ground(&$e, $phrase);
        assert_eq!(
            g.goal.as_ref().map(|g| g.id.as_str()),
            Some($id),
            "{}: {:?}",
            $phrase,
            g.top
        );
        assert_eq!(g.status, Status::Ok, "{}: {:?}", $phrase, g.question);
        assert!(
            g.chain.iter().any(|c| c.kind == $kind),
            "{}: no {:?} step in {:?}",
            $phrase,
            $kind,
            g.chain
        );
        g
    }};
}

#[test]
fn superlatives_rank_the_candidates_by_distance_to_the_landmark() {
    let e = engine("maps/spine.geojson");
    is!(e, "the exit closest to the east wing" => "X3", StepKind::Superlative);
    is!(e, "the lab nearest the lobby" => "111", StepKind::Superlative);
    is!(e, "the phone booth farthest from the west wing" => "113", StepKind::Superlative);
}

#[test]
fn order_counts_the_candidates_from_the_reference() {
    let e = engine("maps/spine.geojson");
    is!(e, "the second office counting from the east wing" => "211", StepKind::Order);
    // The wing is unique, so "on the north side" belongs to the rooms being counted.
    is!(e, "the third room from the west wing on the north side" => "203", StepKind::Order);
    // A region as the reference: counted from the east end, the side applies to the head.
    is!(e, "the second room from the east end on the south side" => "115", StepKind::Order);
}

#[test]
fn a_group_pick_ranks_inside_the_group() {
    let e = engine("maps/spine.geojson");
    // "the eastern of the two labs" is one of a group, not "east of the labs".
    is!(e, "the eastern of the two labs" => "112", StepKind::Precise);
    is!(e, "the middle office of the three on the south side" => "104", StepKind::Group);
    // Four phone booths have no single middle one: say so instead of picking.
    let g = ground(&e, "the middle one of the phone booths");
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
    assert!(
        g.ignored
            .iter()
            .any(|i| i.reason.contains("no single middle")),
        "{:?}",
        g.ignored
    );
}

/// Two corridors running east-west, north (y 9-11) and south (y 0-2), and a third running
/// north-south far below them (x 40-42, y -30 to 0), with rooms along them.
fn three_corridors() -> Engine {
    use crate::common::{engine_of, raw_map, rect};
    let mut areas = vec![
        rect("cn", "corridor", 0.0, 9.0, 40.0, 11.0),
        rect("cs", "corridor", 0.0, 0.0, 40.0, 2.0),
        rect("cw", "corridor", 40.0, -30.0, 42.0, 11.0),
    ];
    for k in 0..4 {
        let x = 10.0 * f64::from(k);
        areas.push(rect(&format!("r{k}"), "office", x, 2.0, x + 10.0, 9.0));
        areas.push(rect(
            &format!("s{k}"),
            "office",
            42.0,
            -30.0 + 7.5 * f64::from(k),
            50.0,
            -22.5 + 7.5 * f64::from(k),
        ));
    }
    engine_of(raw_map("three corridors", areas))
}

#[test]
fn the_words_that_say_which_areas_go_before_the_pick_among_them() {
    let e = three_corridors();
    // The group is the two corridors running east-west; "the lower" of them is the south one,
    // though the north-south corridor reaches much lower. The count fits the group.
    is!(e, "the lower of the two long east-west corridors" => "cs", StepKind::Precise);
    is!(e, "the southern of the two east-west corridors" => "cs", StepKind::Precise);
    // A picking direction needs no count ("the northernmost of ...").
    is!(e, "the northernmost of the east-west corridors" => "cn", StepKind::Precise);
    let g = ground(&e, "the southernmost of the corridors");
    assert_eq!(
        g.goal.as_ref().map(|g| g.id.as_str()),
        Some("cw"),
        "{:?}",
        g.top
    );
    assert!(
        g.chain.iter().all(|c| c.kind != StepKind::Directional),
        "{:?}",
        g.chain
    );
}

#[test]
fn the_way_a_corridor_runs_and_what_it_runs_past_pick_it() {
    let e = three_corridors();
    is!(e, "the corridor that runs north-south" => "cw", StepKind::Precise);
    is!(e, "the southernmost of the corridors running east-west" => "cs", StepKind::Precise);
    // Both east-west corridors pass r0; only the north-south one passes s1 too.
    let g = ground(&e, "the corridor running east past r0");
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
    is!(e, "the corridor that runs north past s1 and s2" => "cw", StepKind::Precise);
}

#[test]
fn exclusion_takes_the_described_place_out_of_the_candidates() {
    let e = engine("maps/spine.geojson");
    is!(e, "the phone booth on the north side that is not next to whitney" => "203", StepKind::Exclusion);
    is!(e, "a lab, but not the electronics lab" => "111", StepKind::Exclusion);
    is!(e, "any restroom except the men's room" => "207", StepKind::Exclusion);
    is!(e, "the restroom which isn't next to the kitchen" => "206", StepKind::Exclusion);
}

#[test]
fn the_head_decides_the_kind_of_place() {
    let e = engine("maps/office.ron");
    // "from" counts from the exit: the answer is a phone room, never the exit itself.
    let g = ground(&e, "the second phone room from the north exit");
    let goal = g.goal.expect("a goal");
    assert!(goal.label.starts_with("phone room"), "{}", goal.label);
    let g = ground(
        &e,
        "the meeting room between the kitchen and the lobby but not yosemite",
    );
    let goal = g.goal.expect("a goal");
    assert!(goal.label.starts_with("meeting room"), "{}", goal.label);
    assert_ne!(goal.id, "124", "yosemite is excluded");
    // Words of a landmark written without a relation the grammar knows cannot win either.
    let g = ground(&e, "the phone room the north exit");
    assert!(g.top[0].label.starts_with("phone room"), "{:?}", g.top);
}

#[test]
fn generic_heads_keep_any_kind() {
    let e = engine("maps/office.ron");
    // The paper's phrase: "area" names no kind, so the working area between them can win.
    let g = ground(&e, "the area between yosemite and hardware");
    assert!(g.goal.is_some(), "{:?}", g.question);
    assert!(
        !g.chain.iter().any(|c| c.kind == StepKind::Kind),
        "{:?}",
        g.chain
    );
}

#[test]
fn a_relation_without_a_rule_is_reported_and_the_answer_is_not_ok() {
    let e = engine("maps/spine.geojson");
    let g = ground(&e, "the kitchen without the coffee machine");
    assert_eq!(g.status, Status::Partial, "{:?}", g.question);
    assert_eq!(g.goal.as_ref().map(|g| g.id.as_str()), Some("208"));
    assert_eq!(g.ignored.len(), 1, "{:?}", g.ignored);
    assert_eq!(g.ignored[0].text, "without the coffee machine");
    assert!(g.ignored[0].reason.contains("`without`"), "{:?}", g.ignored);
    let q = g.question.unwrap();
    assert!(
        q.contains("`without the coffee machine`") && q.contains("208"),
        "{q}"
    );
    assert!(g.chain.iter().any(|c| c.kind == StepKind::Ignored));
}

#[test]
fn words_of_the_head_that_name_nothing_are_reported() {
    let e = engine("maps/spine.geojson");
    let g = ground(&e, "the purple kitchen");
    assert_eq!(g.status, Status::Partial, "{:?}", g.question);
    assert_eq!(g.ignored[0].text, "purple");
}

#[test]
fn typos_in_relation_words_are_read_and_reported() {
    let e = engine("maps/spine.geojson");
    let g = ground(&e, "the phone booth betwen whitney and the office");
    assert_eq!(g.goal.as_ref().map(|g| g.id.as_str()), Some("210"));
    assert!(g.chain.iter().any(|c| c.kind == StepKind::Between));
    assert_eq!(g.typos.len(), 1, "{:?}", g.typos);
    assert_eq!(
        (g.typos[0].written.as_str(), g.typos[0].read_as.as_str()),
        ("betwen", "between")
    );
    assert_eq!(g.typos[0].span, [16, 22]);
    let g = ground(&e, "the conference room accross the hallway from lassen");
    assert!(
        g.chain.iter().any(|c| c.kind == StepKind::Across),
        "{:?}",
        g.chain
    );
    // A map word is never read as a relation word, however close: "hood" stays a room.
    let g = ground(&e, "conference room hood");
    assert!(g.typos.is_empty(), "{:?}", g.typos);
    assert_eq!(g.goal.unwrap().id, "202");
}

#[test]
fn shape_and_orientation_come_from_the_principal_axes() {
    let e = engine("maps/spine.geojson");
    // The wings run north-south, the hallway east-west.
    let g = is!(e, "the long east-west one" => "H1", StepKind::Precise);
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule.contains("orientations[\"east west\"]")),
        "{:?}",
        g.chain
    );
    let g = ground(&e, "the north-south open workspace");
    let mut top2: Vec<&str> = g.top.iter().take(2).map(|t| t.id.as_str()).collect();
    top2.sort();
    assert_eq!(top2, ["EW", "WW"], "{:?}", g.top);
    let map = &e.map;
    let (axis, el) = map.principal_axis(map.index_of("H1").unwrap());
    assert!(el > 0.9 && axis.x.abs() > 0.99, "{axis:?} {el}");
}

#[test]
fn a_narrow_room_is_a_long_thin_one_not_the_smallest() {
    use crate::common::{engine_of, raw_map, rect};
    // A strip 2 m by 8 m between a 2 m by 2 m nook and a big room: the strip is narrow, the
    // nook is small.
    let e = engine_of(raw_map(
        "strip",
        vec![
            rect("nook", "room", 0.0, 6.0, 2.0, 8.0),
            rect("strip", "room", 2.0, 0.0, 4.0, 8.0),
            rect("big", "room", 4.0, 0.0, 12.0, 8.0),
        ],
    ));
    for (said, want) in [
        ("the narrow room", "strip"),
        ("the skinny room", "strip"),
        ("the small room", "nook"),
    ] {
        let g = ground(&e, said);
        assert_eq!(crate::common::goal(&g), want, "{said}: {:?}", g.top);
    }
}

#[test]
fn inside_an_exit_is_the_area_it_opens_into() {
    let e = engine("maps/spine.geojson");
    is!(e, "the open workspace just inside the west exit" => "WW", StepKind::Containment);
    is!(e, "the area just inside the main entrance" => "LB", StepKind::Containment);
}

#[test]
fn first_and_last_count_from_the_end_the_phrase_names() {
    let e = engine("maps/spine.geojson");
    let offices: Vec<usize> = (0..e.map.len())
        .filter(|&j| {
            let a = &e.map.areas[j];
            a.category == "office" || a.subcategory.as_deref() == Some("office")
        })
        .collect();
    let extreme = |sign: f64| {
        let j = offices
            .iter()
            .copied()
            .max_by(|&a, &b| {
                (sign * e.map.areas[a].centroid.x).total_cmp(&(sign * e.map.areas[b].centroid.x))
            })
            .unwrap();
        e.map.areas[j].id.as_str()
    };
    is!(e, "the last office at the east end" => extreme(1.0), StepKind::Group);
    is!(e, "the first office at the west end" => extreme(-1.0), StepKind::Group);
    // No end and no reference: still reported, not guessed.
    let g = ground(&e, "the last office");
    assert_ne!(g.status, Status::Ok);
    assert!(
        g.ignored.iter().any(|i| i.text == "last"),
        "{:?}",
        g.ignored
    );
}

#[test]
fn a_side_named_by_a_place_is_the_candidate_closest_to_it() {
    let e = engine("maps/office.ron");
    for (side, closest) in [
        (
            "the working area on the kitchen side",
            "the working area closest to the kitchen",
        ),
        (
            "the office on the lobby side",
            "the office closest to the lobby",
        ),
    ] {
        let a = ground(&e, side);
        let b = ground(&e, closest);
        assert_eq!(
            a.top[0].id, b.top[0].id,
            "{side}: {:?} vs {:?}",
            a.top, b.top
        );
        assert!(a.chain.iter().any(|c| c.kind == StepKind::Superlative));
    }
}

#[test]
fn the_other_one_is_not_the_one_in_play() {
    let e = engine("maps/spine.geojson");
    // After an answer (a dialogue), and where the robot stands.
    let g = e
        .ground(beliefnav_engine::Query::new("the other lab").previous(Some("111")))
        .unwrap();
    assert_eq!(
        (g.status, g.goal.as_ref().unwrap().id.as_str()),
        (Status::Ok, "112")
    );
    assert!(g
        .chain
        .iter()
        .any(|c| c.kind == StepKind::Exclusion && c.rule == "others[\"other\"]"));
    let g = e
        .ground(
            beliefnav_engine::Query::new("the other lab")
                .from("112")
                .previous(None),
        )
        .unwrap();
    assert_eq!(
        (g.status, g.goal.as_ref().unwrap().id.as_str()),
        (Status::Ok, "111")
    );
    // Nothing of the kind in play: "other" is reported, not guessed.
    let g = e
        .ground(
            beliefnav_engine::Query::new("the other lab")
                .from("LB")
                .previous(None),
        )
        .unwrap();
    assert_ne!(g.status, Status::Ok);
    assert!(
        g.ignored.iter().any(|i| i.text == "other"),
        "{:?}",
        g.ignored
    );
    // The phrase itself says which one it is other than.
    let g = ground(&e, "the other lab, not the chemistry lab");
    assert_eq!(g.goal.as_ref().unwrap().id, "112");
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
    // "other than" stays a negation.
    let g = ground(&e, "the lab other than 111");
    assert_eq!(g.goal.as_ref().unwrap().id, "112");
}

#[test]
fn a_count_after_a_landmark_counts_the_head() {
    let e = engine("maps/spine.geojson");
    // North row west to east: 201 202 203; the count follows "the hall", which has no ordinal.
    let g = is!(e, "the third room on the north side of the hall from the west wing" => "203", StepKind::Order);
    let h = ground(
        &e,
        "the third room on the north side of the hall, counting from the west wing",
    );
    assert_eq!(g.top[0].id, h.top[0].id);
    // The count is used once: the side does not count outwards from the hall as well.
    assert_eq!(
        g.chain.iter().filter(|c| c.kind == StepKind::Order).count(),
        1
    );
}

#[test]
fn past_a_landmark_is_its_far_side_from_the_robot() {
    // South row: ... 114 115 (elbert) 116; the wings WW (west) and EW (east).
    let e = engine("maps/spine.geojson");
    let from_west = e
        .ground(beliefnav_engine::Query::new("the room just past elbert").from("WW"))
        .unwrap();
    let from_east = e
        .ground(beliefnav_engine::Query::new("the room just past elbert").from("EW"))
        .unwrap();
    assert_eq!(
        from_west.goal.as_ref().unwrap().id,
        "116",
        "{:?}",
        from_west.top
    );
    assert_eq!(
        from_east.goal.as_ref().unwrap().id,
        "114",
        "{:?}",
        from_east.top
    );
    let note = |g: &Grounding| {
        g.trace
            .iter()
            .filter_map(|t| t.note.clone())
            .find(|n| n.starts_with("frame: robot approach"))
    };
    assert!(note(&from_west).is_some(), "{:?}", from_west.trace);
    // Where the robot is unknown, "past" stays the proximity RON declares it as.
    let g = ground(&e, "the room just past elbert");
    assert!(note(&g).is_none());
    assert!(g.chain.iter().any(|c| c.kind == StepKind::Proximity));
}

#[test]
fn a_direction_of_travel_orders_the_count() {
    let e = engine("maps/spine.geojson");
    // North-row conference rooms west to east: 201 202 205 209 212 214.
    let north_conference = |from_east: bool, k: usize| {
        let mut rooms: Vec<usize> = (0..e.map.len())
            .filter(|&j| {
                let a = &e.map.areas[j];
                a.subcategory.as_deref() == Some("conference room") && a.centroid.y > 0.0
            })
            .collect();
        rooms.sort_by(|&a, &b| {
            e.map.areas[a]
                .centroid
                .x
                .total_cmp(&e.map.areas[b].centroid.x)
        });
        if from_east {
            rooms.reverse();
        }
        e.map.areas[rooms[k - 1]].id.clone()
    };
    // "first" is the first met on the way, "last" the last, "next-to-last" the one before it.
    let first = north_conference(false, 1);
    let penultimate = north_conference(true, 2);
    is!(e, "the first conference room on the north side as you go east" => first.as_str(), StepKind::Group);
    is!(e, "the next-to-last conference room on the north side as you go east" => penultimate.as_str(), StepKind::Group);
    is!(e, "the second conference room on the north side going west" => north_conference(true, 2).as_str(), StepKind::Group);
    // With nothing to count, the direction of travel is reported, not used.
    let g = ground(&e, "the conference room as you go east");
    assert!(
        g.ignored
            .iter()
            .any(|i| i.reason.contains("orders a count")),
        "{:?}",
        g.ignored
    );
    assert_ne!(g.status, Status::Ok);
}

#[test]
fn an_ordinal_that_begins_like_a_relation_is_an_ordinal() {
    // "next to last" starts like "next to": the ordinal wins, and the last room needs its end.
    let e = engine("maps/spine.geojson");
    let g = ground(&e, "the next to last conference room at the east end");
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule == "ordinals[\"next to last\"]"),
        "{:?}",
        g.chain
    );
    assert!(!g.chain.iter().any(|c| c.rule.starts_with("proximity")));
}

#[test]
fn side_by_side_keeps_the_candidates_that_share_a_wall() {
    let e = engine("maps/spine.geojson");
    // South-row offices: 103 and 104 share a wall; 114 stands alone between 113 and 115.
    let g = ground(
        &e,
        "the eastern of the two side-by-side offices on the south side",
    );
    assert_eq!(goal_id(&g), "104", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok, "{:?}", g.question);
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule.contains("together[\"side by side\"]")),
        "{:?}",
        g.chain
    );
    let g = ground(
        &e,
        "the western of the two offices next to each other on the south side",
    );
    assert_eq!(goal_id(&g), "103", "{:?}", g.top);
    // No two phone booths share a wall: said so, and no answer is forced.
    let g = ground(&e, "the two phone booths side by side");
    assert!(
        g.ignored
            .iter()
            .any(|i| i.reason.contains("no two candidates share a wall")),
        "{:?}",
        g.ignored
    );
    assert_ne!(g.status, Status::Ok);
    // Before "to" the same word is the proximity phrase.
    let g = ground(&e, "the room adjacent to the kitchen");
    assert!(g.chain.iter().any(|c| c.kind == StepKind::Proximity));
}

fn goal_id(g: &Grounding) -> &str {
    g.goal.as_ref().map(|g| g.id.as_str()).unwrap_or("")
}

#[test]
fn a_together_word_that_is_a_proximity_phrase_is_refused() {
    let text = std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap();
    let text = text.replace(
        "together: [\"side by side\",",
        "together: [\"neighbouring\", \"side by side\",",
    );
    let err = Rules::from_str(&text, "rules.ron").err().expect("refused");
    let shown = format!("{err:?}");
    assert!(shown.contains("vocabulary.together"), "{shown}");
    assert!(shown.contains("neighbouring"), "{shown}");
}

/// Two rows of three offices either side of a corridor, north up.
fn two_rows() -> Engine {
    use crate::common::{engine_of, raw_map, rect};
    let mut areas = vec![rect("hall", "corridor", 0.0, 5.0, 30.0, 8.0)];
    for (k, x) in [0.0, 10.0, 20.0].into_iter().enumerate() {
        areas.push(rect(&format!("s{k}"), "office", x, 0.0, x + 10.0, 5.0));
        areas.push(rect(&format!("n{k}"), "office", x, 8.0, x + 10.0, 13.0));
    }
    engine_of(raw_map("two rows", areas))
}

#[test]
fn plan_words_name_the_sides_of_the_drawing() {
    let e = two_rows();
    // A person reading the plan (north up): bottom is south, left is west.
    for (said, want) in [
        ("the bottom left office", "s0"),
        ("the top right office", "n2"),
        ("the upper left office", "n0"),
        ("the lower right office", "s2"),
        ("the leftmost office in the top row", "n0"),
    ] {
        let g = e.ground(said).unwrap();
        assert_eq!(crate::common::goal(&g), want, "{said}: {:?}", g.top);
        assert!(g.ignored.is_empty(), "{said}: {:?}", g.ignored);
    }
}

#[test]
fn on_a_row_is_in_it() {
    let e = two_rows();
    // "on the top row" is what the row holds, not what lies near it (as "on the corridor" is
    // what opens onto the corridor).
    for (said, want) in [
        ("the leftmost office on the top row", "n0"),
        ("the office on the bottom row, at the east end", "s2"),
    ] {
        let g = e.ground(said).unwrap();
        assert_eq!(crate::common::goal(&g), want, "{said}: {:?}", g.top);
        let on = g.trace.iter().find(|t| t.chain.kind == StepKind::On);
        let note = on.and_then(|t| t.note.as_deref()).unwrap_or_default();
        assert_eq!(note, "a group: the areas in it", "{said}");
    }
}

/// Two rows of five offices either side of a corridor, the whole drawn turned 25 degrees
/// clockwise: the north row's west end lies south of the south row's east end. With `lobby` the
/// corridor widens at its west end into a lobby drawn as part of it, so it fills less than half
/// of its axis's box (as the real corridor of IMDF level 3:2 does).
fn askew_rows_with(lobby: bool) -> Engine {
    use crate::common::{engine_of, raw_map};
    let (s, c) = (-25f64).to_radians().sin_cos();
    let turn = |x: f64, y: f64| (x * c - y * s, x * s + y * c);
    let area = |id: &str, cat: &str, x0: f64, y0: f64, x1: f64, y1: f64| {
        let pts = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
        beliefnav_engine::map::RawArea::new(id, cat, pts.iter().map(|p| turn(p.0, p.1)).collect())
    };
    let hall = if lobby {
        let pts = [
            (-12.0, -4.0),
            (0.0, -4.0),
            (0.0, 5.0),
            (50.0, 5.0),
            (50.0, 8.0),
            (-12.0, 8.0),
        ];
        beliefnav_engine::map::RawArea::new(
            "hall",
            "corridor",
            pts.iter().map(|p| turn(p.0, p.1)).collect(),
        )
    } else {
        area("hall", "corridor", 0.0, 5.0, 50.0, 8.0)
    };
    let mut areas = vec![hall];
    for k in 0..5 {
        let x = 10.0 * k as f64;
        areas.push(area(&format!("s{k}"), "office", x, 0.0, x + 10.0, 5.0));
        areas.push(area(&format!("n{k}"), "office", x, 8.0, x + 10.0, 13.0));
    }
    engine_of(raw_map("askew rows", areas))
}

#[test]
fn a_side_without_a_landmark_is_the_row_of_the_corridor() {
    // "on the north side": the row lining the corridor on its north, by the corridor's axis,
    // not the offices farthest north on the map (which mix both rows). A corridor that widens
    // at one end is sided by the arm of it by each office.
    for lobby in [false, true] {
        let e = askew_rows_with(lobby);
        for (said, want) in [
            (
                "the fourth office on the north side, counting from the west end",
                "n3",
            ),
            (
                "the second office on the south side, counting from the east",
                "s3",
            ),
        ] {
            let g = e.ground(said).unwrap();
            assert_eq!(
                crate::common::goal(&g),
                want,
                "{said} ({lobby}): {:?}",
                g.top
            );
            let side = g
                .trace
                .iter()
                .any(|t| t.chain.rule.contains("the row on that side of hall"));
            assert!(side, "{said} ({lobby}): {:?}", g.trace);
        }
    }
}

/// A north-south corridor with rooms either side, stairs at the south-west, on one level.
fn column() -> Engine {
    use crate::common::{engine_of, raw_map, rect};
    let mut areas = vec![
        rect("hall", "corridor", 10.0, 0.0, 13.0, 40.0),
        rect("st", "stairs", 0.0, 0.0, 10.0, 10.0),
        rect("e0", "office", 13.0, 0.0, 23.0, 10.0),
    ];
    for (k, y) in [10.0, 20.0, 30.0].into_iter().enumerate() {
        areas.push(rect(
            &format!("w{}", k + 1),
            "office",
            0.0,
            y,
            10.0,
            y + 10.0,
        ));
        areas.push(rect(
            &format!("e{}", k + 1),
            "office",
            13.0,
            y,
            23.0,
            y + 10.0,
        ));
    }
    engine_of(raw_map("column", areas))
}

#[test]
fn a_count_above_a_place_on_a_plan_of_one_level_counts_north() {
    let e = column();
    // "above" on a map of one level is the plan's north; the head's ordinal counts along it,
    // and the side written after the (unique) landmark keeps the row; the count is not
    // reported as unread.
    let g = e
        .ground("the second office above the stairs on the west side of the corridor")
        .unwrap();
    assert_eq!(crate::common::goal(&g), "w2", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok, "{:?} {:?}", g.top, g.ignored);
    let g = e
        .ground("the third office above the stairs on the west side of the corridor")
        .unwrap();
    assert_eq!(crate::common::goal(&g), "w3", "{:?}", g.top);
}

#[test]
fn a_word_and_its_number_are_the_id_written_as_one_token() {
    use crate::common::{engine_of, goal, raw_map, rect};
    let e = engine_of(raw_map(
        "ids",
        vec![
            rect("hall", "corridor", 0.0, 0.0, 30.0, 3.0),
            rect("TR03", "stairs", 0.0, 3.0, 10.0, 10.0),
            rect("TR04", "stairs", 10.0, 3.0, 20.0, 10.0),
            rect("Aufzug1", "elevator", 20.0, 3.0, 30.0, 10.0),
        ],
    ));
    for (said, want) in [
        ("stairs TR 03", "TR03"),
        ("tr 04", "TR04"),
        ("Aufzug 1, please", "Aufzug1"),
    ] {
        let g = e.ground(said).unwrap();
        assert_eq!(goal(&g), want, "{said}: {:?}", g.top);
        assert!(g.ignored.is_empty(), "{said}: {:?}", g.ignored);
    }
}

/// A row of three offices, and above it a narrow one, a wide one over the first two and one
/// over the last two (north up).
fn stacked() -> Engine {
    use crate::common::{engine_of, raw_map, rect};
    engine_of(raw_map(
        "stacked",
        vec![
            rect("a1", "office", 0.0, 0.0, 4.0, 4.0),
            rect("a2", "office", 4.0, 0.0, 8.0, 4.0),
            rect("a3", "office", 8.0, 0.0, 12.0, 4.0),
            rect("b1", "office", 0.0, 4.0, 1.5, 8.0),
            rect("b2", "office", 1.5, 4.0, 7.0, 8.0),
            rect("b3", "office", 7.0, 4.0, 12.0, 8.0),
        ],
    ))
}

#[test]
fn landmarks_joined_by_and_are_both_landmarks_of_the_relation() {
    let e = stacked();
    // Read as "the office above a1, which is a2", the answer was the landmark a2 itself.
    for (said, want) in [
        ("the office above a1 and a2", "b2"),
        ("the office right above the pair a2 and a3", "b3"),
        ("the office below b2 and b3", "a2"),
    ] {
        let g = ground(&e, said);
        assert_eq!(crate::common::goal(&g), want, "{said}: {:?}", g.top);
        let relations = g
            .chain
            .iter()
            .filter(|c| c.kind == StepKind::Directional)
            .count();
        assert_eq!(relations, 2, "{said}: one step per landmark: {:?}", g.chain);
        assert!(g.ignored.is_empty(), "{said}: {:?}", g.ignored);
    }
}

#[test]
fn what_is_excluded_is_out_before_the_count() {
    let e = two_rows();
    let g = ground(&e, "the second office from the west in the top row, not n0");
    assert_eq!(crate::common::goal(&g), "n2", "{:?}", g.top);
    let g = ground(&e, "the second office from the west in the top row");
    assert_eq!(crate::common::goal(&g), "n1", "{:?}", g.top);
}

#[test]
fn a_place_read_only_from_its_adjectives_is_a_guess_to_confirm() {
    let e = two_rows();
    // No area is a wing: "the north wing" is read as the north part of the map, and the
    // answer, though it is the best guess, asks before the robot drives there.
    let g = ground(&e, "the west office in the north wing");
    assert_eq!(crate::common::goal(&g), "n0", "{:?}", g.top);
    assert_eq!(g.status, Status::Partial, "{:?}", g.question);
    assert!(
        g.ignored
            .iter()
            .any(|i| i.text == "wing" && i.reason.contains("no area is")),
        "{:?}",
        g.ignored
    );
    let q = g.question.unwrap_or_default();
    assert!(q.contains("`wing`") && q.contains("n0"), "{q}");
    // Words that name a group ("row") describe the areas, and are not a guess.
    let g = ground(&e, "the west office in the top row");
    assert_eq!(g.status, Status::Ok, "{:?}", g.question);
}

#[test]
fn a_row_placed_only_by_its_adjectives_on_a_building_drawn_askew_is_a_guess() {
    // The two rows turned by 20 degrees, north still up: the offices step down evenly, and no
    // band of them is clearly the top row.
    let (s, c) = 20f64.to_radians().sin_cos();
    let turn = |(x, y): (f64, f64)| (c * x - s * y, s * x + c * y);
    let mut areas = Vec::new();
    for (k, x) in [0.0, 10.0, 20.0].into_iter().enumerate() {
        for (id, y0, y1) in [(format!("s{k}"), 0.0, 5.0), (format!("n{k}"), 8.0, 13.0)] {
            let corners = [(x, y0), (x + 10.0, y0), (x + 10.0, y1), (x, y1)];
            let polygon = corners.into_iter().map(turn).collect();
            areas.push(beliefnav_engine::map::RawArea::new(&id, "office", polygon));
        }
    }
    let raw = crate::common::raw_map("askew rows", areas);
    let e = crate::common::engine_of(raw);
    let g = ground(&e, "the third office from the east end of the top row");
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
    assert!(
        g.ignored
            .iter()
            .any(|i| i.text == "row" && i.reason.contains("no area is")),
        "{:?}",
        g.ignored
    );
    // Drawn square, the top row stands apart: the same count is an answer.
    let g = ground(
        &two_rows(),
        "the third office from the east end of the top row",
    );
    assert_eq!(crate::common::goal(&g), "n0", "{:?}", g.top);
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
}

#[test]
fn a_count_from_an_end_runs_along_each_row_and_asks_which() {
    let e = two_rows();
    // Offices on both sides of the hall: the second from the east is s1 or n1, not the other
    // office level with the first.
    for (said, want) in [
        ("the second office from the east", ["s1", "n1"]),
        (
            "the third office from the east end of the hall",
            ["s0", "n0"],
        ),
        (
            "the first office from the west along the hall",
            ["s0", "n0"],
        ),
    ] {
        let g = ground(&e, said);
        assert_eq!(g.status, Status::Ambiguous, "{said}: {:?}", g.top);
        let top: Vec<&str> = g.top.iter().take(2).map(|r| r.id.as_str()).collect();
        assert!(want.iter().all(|w| top.contains(w)), "{said}: {:?}", g.top);
        let q = g.question.unwrap_or_default();
        assert!(want.iter().all(|w| q.contains(w)), "{said}: {q}");
    }
    // One side named: one row, one answer.
    let g = ground(
        &e,
        "the second office from the east on the north side of the hall",
    );
    assert_eq!(crate::common::goal(&g), "n1", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok, "{:?}", g.question);
    // A row too short for the count is no row to count in.
    let g = ground(&e, "the fourth office from the east");
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
}

#[test]
fn a_side_said_with_its_after_a_comma_is_the_side_of_the_landmark() {
    use crate::common::{engine_of, raw_map, rect};
    // Offices w, b west of lab c (b next to it, w beyond b), n north of it, e east of it.
    let e = engine_of(raw_map(
        "its",
        vec![
            rect("w", "office", 0.0, 0.0, 4.0, 4.0),
            rect("b", "office", 4.0, 0.0, 8.0, 4.0),
            rect("c", "lab", 8.0, 0.0, 12.0, 4.0),
            rect("n", "office", 8.0, 4.0, 12.0, 8.0),
            rect("e", "office", 12.0, 0.0, 16.0, 4.0),
        ],
    ));
    // West of the lab, near it: b; read as the west one of the offices near the lab, it was w.
    for (said, want) in [
        ("the office near the lab, on its west side", "b"),
        ("the office near the lab, on its north side", "n"),
        ("the office near the lab, on its east side", "e"),
    ] {
        let g = ground(&e, said);
        assert_eq!(crate::common::goal(&g), want, "{said}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok, "{said}: {:?}", g.question);
    }
}

#[test]
fn a_depth_word_on_a_side_names_the_side_and_ranks_nothing() {
    let e = two_rows();
    let g = ground(
        &e,
        "the second office from the east on the outer (north) side of the hall",
    );
    assert_eq!(crate::common::goal(&g), "n1", "{:?}", g.top);
    let outer = |k: StepKind| g.chain.iter().any(|c| c.kind == k && c.text == "outer");
    assert!(outer(StepKind::Dummy), "{:?}", g.chain);
    assert!(!outer(StepKind::Superlative), "{:?}", g.chain);
    // With a head word it still ranks: "the outer office".
    let g = ground(&e, "the outer office on the north side of the hall");
    assert!(
        g.chain
            .iter()
            .any(|c| c.kind == StepKind::Superlative && c.text == "outer"),
        "{:?}",
        g.chain
    );
}

#[test]
fn a_count_on_the_side_of_a_corridor_needs_the_end_it_counts_from() {
    let e = column();
    // Along the row that lines the corridor, not away from it; from an end that is said.
    let g = ground(&e, "the second office on the east side of the hall");
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
    assert!(
        crate::common::note(&g, "ordinals").contains("counted from where"),
        "{:?}",
        g.trace
    );
    let g = ground(
        &e,
        "the second office on the east side of the hall from the north",
    );
    assert_eq!(crate::common::goal(&g), "e2", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok, "{:?}", g.question);
}

#[test]
fn an_id_the_importer_gave_a_level_is_said_without_it() {
    use crate::common::{engine_of, raw_map, rect};
    // OSM ways on a level are imported as `w123@1`; the plan shows `w123`.
    let e = engine_of(raw_map(
        "osm ids",
        vec![
            rect("w870541268@1", "corridor", 0.0, 0.0, 20.0, 3.0),
            rect("w870541269@1", "corridor", 0.0, 3.0, 20.0, 6.0),
        ],
    ));
    let g = ground(&e, "halfway along corridor w870541268");
    assert_eq!(crate::common::goal(&g), "w870541268@1", "{:?}", g.top);
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
    // A number no area has is a name the map lacks: what "corridor" picks alone is a guess.
    let g = ground(&e, "halfway along corridor w999");
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
    assert!(
        g.ignored
            .iter()
            .any(|i| i.text == "w999" && i.reason.contains("no area is named")),
        "{:?}",
        g.ignored
    );
}

#[test]
fn a_particle_ending_the_head_is_how_the_sentence_goes_on() {
    // "down" in "the kitchen down by whitney" names no place: the head is "the kitchen".
    let e = engine("maps/spine.geojson");
    for phrase in ["the kitchen down by whitney", "the lab over near the lobby"] {
        let g = ground(&e, phrase);
        assert!(
            g.ignored
                .iter()
                .all(|i| !matches!(i.text.as_str(), "down" | "over")),
            "{phrase}: {:?}",
            g.ignored
        );
        assert_ne!(g.status, Status::NoMatch, "{phrase}");
    }
    let g = ground(&e, "the kitchen down by whitney");
    assert_eq!(goal_id(&g), "208", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok, "{:?}", g.question);
    // After a count the particle says which way to count; where the count runs one way only
    // it chooses nothing, and is reported.
    let g = ground(&e, "the second room up from the lobby");
    let up = g.ignored.iter().find(|i| i.text == "up");
    assert!(
        up.is_some_and(|i| i.reason.contains("chose nothing")),
        "{:?}",
        g.ignored
    );
}

#[test]
fn how_to_count_may_come_first_or_between_the_parts() {
    let e = crate::common::engine("maps/wharf.geojson");
    let answer = |phrase: &str| {
        let g = e
            .ground(beliefnav_engine::Query::new(phrase))
            .unwrap_or_else(|err| panic!("{phrase}: {err}"));
        (g.status, g.goal.map(|g| g.id))
    };
    let said = answer(
        "the second office on the south side of the south corridor, counting from the west end",
    );
    assert_eq!(said.0, beliefnav_engine::result::Status::Ok, "{said:?}");
    for phrase in [
        "counting from the west end, the second office on the south side of the south corridor",
        "on the south side of the south corridor, counting from the west end, the second office",
    ] {
        assert_eq!(answer(phrase), said, "{phrase}");
    }
}

#[test]
fn short_is_measured_along_the_long_axis_not_by_floor_area() {
    use crate::common::{engine_of, raw_map, rect};
    // A long narrow corridor of 60 m2 and a short wide one of 72 m2, a room between them.
    let e = engine_of(raw_map(
        "two corridors",
        vec![
            rect("long", "corridor", 0.0, 0.0, 30.0, 2.0),
            rect("room", "office", 0.0, 2.0, 12.0, 8.0),
            rect("stub", "corridor", 0.0, 8.0, 12.0, 14.0),
        ],
    ));
    for said in [
        "the short corridor",
        "the shorter corridor",
        "the shortest corridor",
    ] {
        let g = e.ground(said).unwrap();
        assert_eq!(crate::common::goal(&g), "stub", "{said}: {:?}", g.top);
    }
    // "small" still goes by floor area.
    let g = e.ground("the smallest corridor").unwrap();
    assert_eq!(crate::common::goal(&g), "long", "{:?}", g.top);
}

#[test]
fn up_or_down_after_a_counted_head_picks_the_way_the_count_goes() {
    // Counted from e2, midway along the east row, the first office each way is e1 or e3; "up"
    // (north on the plan) and "down" say which, and are understood.
    let e = column();
    for (said, want) in [
        (
            "the first office up from e2 on the east side of the hall",
            "e3",
        ),
        (
            "the first office down from e2 on the east side of the hall",
            "e1",
        ),
    ] {
        let g = e.ground(said).unwrap();
        assert_eq!(crate::common::goal(&g), want, "{said}: {:?}", g.top);
        assert!(g.ignored.is_empty(), "{said}: {:?}", g.ignored);
    }
    // Without the way the count is a question.
    let g = e
        .ground("the first office from e2 on the east side of the hall")
        .unwrap();
    assert_eq!(g.status, Status::Ambiguous, "{:?}", g.top);
}
