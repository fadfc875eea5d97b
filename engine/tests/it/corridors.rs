//! Corridors drawn as several named pieces (the shipped office): adjectives that are words of a
//! name ("the middle corridor", eval/named.rs), the corridor crossed ("across the north corridor
//! from sequoia", relations/across.rs) and what opens onto one end of a corridor ("the meeting
//! room at the west end of the middle corridor", relations/inside.rs).

use crate::common;

use beliefnav_engine::result::{Grounding, Status};
use beliefnav_engine::Engine;
use common::{engine, engine_of, goal, note, raw_map, rect};

fn office() -> Engine {
    engine("maps/office.ron")
}

fn ranked(g: &Grounding) -> Vec<&str> {
    g.top.iter().map(|t| t.id.as_str()).collect()
}

/// The two best areas, in id order: a pair the answer cannot tell apart.
fn top_two(g: &Grounding) -> Vec<&str> {
    let mut two: Vec<&str> = ranked(g).into_iter().take(2).collect();
    two.sort();
    two
}

#[test]
fn an_ordinal_that_begins_a_name_is_a_word_of_it() {
    let e = office();
    // "middle" would pick the middle one of the corridors; the office names a "middle corridor".
    let g = e.ground("the west end of the middle corridor").unwrap();
    assert_eq!(goal(&g), "c-m-1", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok);
    assert!(
        !g.chain.iter().any(|c| c.rule.starts_with("ordinals")),
        "{:?}",
        g.chain
    );
    // An ordinal that spells no name still selects: a group step, a phone room as the goal.
    let g = e
        .ground("the middle one of the three phone rooms on the north corridor")
        .unwrap();
    assert!(
        g.chain.iter().any(|c| c.rule.starts_with("ordinals")),
        "{:?}",
        g.chain
    );
    let goal = &e.map.areas[e.map.index_of(&goal(&g)).expect("a goal")];
    assert_eq!(
        goal.subcategory.as_deref(),
        Some("phone room"),
        "{:?}",
        g.top
    );
}

#[test]
fn a_direction_that_begins_a_name_is_a_word_of_it() {
    let e = office();
    // The north entrance hall is a corridor too, and lies farther north: the corridor *named*
    // "north corridor" is meant, not the northernmost corridor.
    let g = e.ground("the north corridor").unwrap();
    assert!(goal(&g).starts_with("c-n-"), "{:?}", g.top);
    let hall = g.top.iter().find(|t| t.id == "c-nh").map_or(0.0, |t| t.p);
    assert!(hall < 0.05, "{:?}", g.top);
    // The whole name is a term of its own in the trace.
    assert!(g
        .trace
        .iter()
        .any(|t| t.words.iter().any(|w| w.word == "north corridor"
            && w.term == "=north corridor"
            && !w.matched.is_empty())));
}

#[test]
fn a_name_with_an_adjective_is_found_on_a_hand_built_map() {
    // No vocabulary of the rules knows "first aid": the map's own name decides.
    let mut aid = rect("r1", "room", 0.0, 0.0, 4.0, 4.0);
    aid.name = Some("first aid room".into());
    let e = engine_of(raw_map(
        "row",
        vec![
            rect("r0", "room", -4.0, 0.0, 0.0, 4.0),
            aid,
            rect("r2", "room", 4.0, 0.0, 8.0, 4.0),
        ],
    ));
    let g = e.ground("the first aid room").unwrap();
    assert_eq!(goal(&g), "r1", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok);
    // Without the name, "first" counts: the first room from the west is r0.
    let g = e.ground("the first room from the west").unwrap();
    assert_eq!(goal(&g), "r0", "{:?}", g.top);
}

#[test]
fn the_corridor_named_is_the_one_crossed() {
    let e = office();
    // Sequoia lies between the north and the middle corridor's blocks; across the north
    // corridor from it is acadia, not a room of its own block.
    let g = e
        .ground("the room across the north corridor from sequoia")
        .unwrap();
    assert_eq!(goal(&g), "112", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok);
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule == "across[\"across\"] + across_links[\"from\"]"),
        "{:?}",
        g.chain
    );
    let g = e
        .ground("the phone room across the middle corridor from denali")
        .unwrap();
    assert_eq!(goal(&g), "210", "{:?}", g.top);
    // Denali does not border the north corridor: said so, not guessed.
    let g = e
        .ground("the room across the north corridor from denali")
        .unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
    assert!(
        note(&g, "across").contains("borders none of the corridors named"),
        "{:?}",
        g.trace
    );
}

#[test]
fn the_plain_across_phrases_stay() {
    let e = engine("maps/spine.geojson");
    for q in [
        "the room across the hall from the kitchen",
        "the room across the main hallway from the kitchen",
    ] {
        let g = e.ground(q).unwrap();
        assert_eq!(goal(&g), "111", "{q}: {:?}", g.top);
    }
}

#[test]
fn what_opens_onto_one_end_of_a_corridor_is_at_that_end() {
    let e = office();
    let g = e
        .ground("the meeting room at the west end of the middle corridor")
        .unwrap();
    assert_eq!(goal(&g), "204", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok);
    // Both offices at the east end of the north corridor, one on each side: asked, not guessed.
    let g = e
        .ground("the office at the east end of the north corridor")
        .unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
    assert_eq!(top_two(&g), ["130", "234"], "{:?}", g.top);
    // On a one-piece hallway the same: the two rooms at its west end.
    let g = engine("maps/spine.geojson")
        .ground("the room at the west end of the hallway")
        .unwrap();
    assert_eq!(top_two(&g), ["101", "201"], "{:?}", g.top);
}

#[test]
fn the_middle_of_a_corridor_is_the_middle_of_all_its_pieces() {
    let e = office();
    let g = e
        .ground("the phone room in the middle of the middle corridor")
        .unwrap();
    assert_eq!(goal(&g), "210", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok);
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule == "middles[\"in the middle of\"]"
                && c.kind == beliefnav_engine::result::StepKind::Middle),
        "{:?}",
        g.chain
    );
    // Alone, the middle of the whole floor: of the east-west corridors, the middle one's centre.
    let g = e.ground("the east-west corridor in the middle").unwrap();
    assert_eq!(goal(&g), "c-m-3", "{:?}", g.top);
    // "in the middle of the building" is the same: the building is the whole map.
    let h = e
        .ground("the east-west corridor in the middle of the building")
        .unwrap();
    assert_eq!(goal(&h), "c-m-3", "{:?}", h.top);
    // The weight is RON's: with a spread of 10 half-lengths the middle says nothing.
    let text = std::fs::read_to_string(format!("{}/rules/default.ron", common::ROOT)).unwrap();
    let wide = text.replace("middle_spread: 0.25", "middle_spread: 10.0");
    let rules = beliefnav_engine::rules::Rules::from_str(&wide, "wide.ron").unwrap();
    let map = beliefnav_engine::map::Map::load(
        format!("{}/maps/office.ron", common::ROOT).as_ref(),
        &rules.file.map,
    )
    .unwrap();
    let g = Engine::new(map, rules)
        .ground("the phone room in the middle of the middle corridor")
        .unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
}

#[test]
fn the_middle_one_of_a_group_stays_a_group() {
    let e = engine("maps/spine.geojson");
    // Three rooms between the west wing and office 204 on the north side: 201, 202, 203.
    let g = e
        .ground("the middle of the three rooms between the west wing and 204")
        .unwrap();
    assert!(
        g.chain
            .iter()
            .all(|c| c.kind != beliefnav_engine::result::StepKind::Middle),
        "{:?}",
        g.chain
    );
}

#[test]
fn what_lies_on_a_corridor_opens_onto_it() {
    let e = office();
    // Redwood and arches are the meeting rooms with a door onto the south corridor.
    let g = e.ground("the meeting room on the south corridor").unwrap();
    assert_eq!(top_two(&g), ["202", "404"], "{:?}", g.top);
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule == "on_corridor[\"on\"]"
                && c.kind == beliefnav_engine::result::StepKind::On),
        "{:?}",
        g.chain
    );
    // 210 and 252 have doors onto the middle corridor, 203 and 255 onto the south corridor.
    for (q, want) in [
        ("the phone room off the middle corridor", ["210", "252"]),
        ("the phone room off the south corridor", ["203", "255"]),
    ] {
        let g = e.ground(q).unwrap();
        assert_eq!(top_two(&g), want, "{q}: {:?}", g.top);
    }
    // A landmark that is no corridor: near it, as before.
    let g = e.ground("the phone room along the game room").unwrap();
    assert!(
        note(&g, "on_corridor").contains("is no corridor"),
        "{:?}",
        g.trace
    );
    // "on" before a side, the robot's side or a floor keeps those readings.
    let g = e.ground("the meeting room on the north side").unwrap();
    assert!(g
        .chain
        .iter()
        .all(|c| c.kind != beliefnav_engine::result::StepKind::On));
}

#[test]
fn a_clause_with_no_head_of_its_own_keeps_the_heads_kind() {
    let e = office();
    // No meeting room on the south corridor faces the lobby: the answer stays one of the two
    // meeting rooms (asked about), never the library that does face it.
    let g = e
        .ground("the meeting room on the south corridor that faces the lobby")
        .unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
    assert_eq!(top_two(&g), ["202", "404"], "{:?}", g.top);
}

#[test]
fn an_ordinal_short_of_areas_in_line_counts_along_the_corridor() {
    let e = engine("maps/spine.geojson");
    // The lobby's own row has one office east of it (114); along the hallway, both sides, the
    // offices east of the lobby are 211 (north) then 114.
    let g = e.ground("the second office east of the lobby").unwrap();
    assert_eq!(goal(&g), "114", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok);
    // Phone booths east of the lobby: 210 (north), then 113 (south).
    let g = e
        .ground("the second phone booth east of the lobby")
        .unwrap();
    assert_eq!(goal(&g), "113", "{:?}", g.top);
    // In line there are enough: the lobby's own row counts, as before.
    let g = e.ground("two doors east of the lobby").unwrap();
    assert_eq!(goal(&g), "112", "{:?}", g.top);
    // Beyond what the corridor holds, it says nothing.
    let g = e.ground("the ninth office east of the lobby").unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
}

#[test]
fn a_landmark_with_constraints_of_its_own_keeps_the_heads_count() {
    let e = office();
    // "the west hallway on the north corridor's south side" is grounded with a constraint of its
    // own; the head's ordinal must still count east of it: 220, 222, 224 along that row. (Before,
    // grounding the landmark reset the head's ordinal and the count was lost.)
    let said = "room east of the west hallway on the north corridor's south side";
    for (nth, want) in [("first", "220"), ("second", "222"), ("third", "224")] {
        let g = e.ground(format!("the {nth} {said}").as_str()).unwrap();
        assert_eq!(goal(&g), want, "{nth}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok, "{nth}: {:?}", g.top);
    }
}

#[test]
fn a_side_of_a_corridor_is_the_row_that_lines_it() {
    let e = office();
    // Meeting rooms north of the south corridor: redwood (202) lines it; golden gate (204) and
    // olympic (208) lie further north, in the row that lines the middle corridor.
    let g = e
        .ground("the meeting room on the north side of the south corridor")
        .unwrap();
    assert_eq!(goal(&g), "202", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok, "{:?}", g.top);
    assert!(
        g.trace.iter().any(|t| t
            .note
            .as_deref()
            .unwrap_or("")
            .contains("lines the corridor")),
        "the trace says why"
    );
}

#[test]
fn a_count_from_an_end_counts_the_row_from_its_own_end() {
    let e = office();
    // The offices lining the south corridor's north side: 205 (x 23), 207 (x 29). "From the
    // east" is the row's own east end, not the areas at the east edge of the map.
    for (said, want) in [
        (
            "the second office on the north side of the south corridor counting from the west",
            "207",
        ),
        (
            "the second office on the north side of the south corridor counting from the east",
            "205",
        ),
        (
            "the first office from the east end on the north side of the south corridor",
            "207",
        ),
        (
            "the first office from the west end on the north side of the south corridor",
            "205",
        ),
    ] {
        let g = e.ground(said).unwrap();
        assert_eq!(goal(&g), want, "{said}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok, "{said}: {:?}", g.top);
    }
}

#[test]
fn the_end_of_a_row_is_within_the_row() {
    let e = office();
    // "the row" is the group the rest describes (RON `matching.group_heads`): its east end is
    // its own last office (207), not an office bordering the row further east.
    for (said, want) in [
        (
            "the last office at the east end of the row on the north side of the south corridor",
            "207",
        ),
        (
            "the last office at the west end of the row on the north side of the south corridor",
            "205",
        ),
    ] {
        let g = e.ground(said).unwrap();
        assert_eq!(goal(&g), want, "{said}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok, "{said}");
    }
}

/// A walkway drawn under two rooms at its west end (as real IMDF levels draw them), with two
/// rooms bordering it at its east end.
fn walkway_under_rooms() -> Engine {
    let mut hall = rect("hall", "corridor", 0.0, 0.0, 30.0, 10.0);
    hall.name = Some("hall".into());
    engine_of(raw_map(
        "walkway",
        vec![
            hall,
            rect("ra", "room", 0.0, 6.0, 6.0, 10.0),
            rect("rb", "room", 0.0, 0.0, 6.0, 4.0),
            rect("rc", "room", 24.0, 10.0, 30.0, 16.0),
            rect("rd", "room", 24.0, -6.0, 30.0, 0.0),
        ],
    ))
}

#[test]
fn across_a_room_drawn_over_the_walkway_is_its_other_side() {
    let e = walkway_under_rooms();
    let g = e.ground("the room opposite ra").unwrap();
    assert_eq!(goal(&g), "rb", "{:?}", g.top);
    let g = e.ground("the room across the hall from rb").unwrap();
    assert_eq!(goal(&g), "ra", "{:?}", g.top);
}

#[test]
fn a_corridor_holding_rooms_still_has_what_borders_its_ends() {
    let e = walkway_under_rooms();
    // ra and rb lie in the walkway's polygon, at its west end: not at its east end.
    let g = e.ground("the room at the east end of the hall").unwrap();
    assert_eq!(top_two(&g), ["rc", "rd"], "{:?}", g.top);
    let g = e.ground("the room at the west end of the hall").unwrap();
    assert_eq!(top_two(&g), ["ra", "rb"], "{:?}", g.top);
}

#[test]
fn a_side_of_a_corridor_holding_rooms_is_still_the_row_that_lines_it() {
    let e = walkway_under_rooms();
    // ra lies in the walkway's polygon, in its north half; rc borders it on the north. The
    // north side of the hall is the row along it there, not only what its polygon holds.
    let g = e.ground("the room on the north side of the hall").unwrap();
    let p = |id: &str| g.top.iter().find(|t| t.id == id).map_or(0.0, |t| t.p);
    assert!(p("rc") > 0.3, "{:?}", g.top);
    assert!(p("rb") < 0.05 && p("rd") < 0.05, "{:?}", g.top);
}

/// A hall running 20 degrees south of east with five rooms on each side, 6 m apart: its far
/// rooms on the north side lie south of its near rooms on the south side, and one room on the
/// south side is much deeper than the others.
fn askew_hall() -> Engine {
    let (c, s) = (20f64.to_radians().cos(), -(20f64.to_radians().sin()));
    let at = |t: f64, a: f64| (t * c - a * s, t * s + a * c);
    let quad = |id: &str, cat: &str, t0: f64, t1: f64, a0: f64, a1: f64| {
        beliefnav_engine::map::RawArea::new(
            id,
            cat,
            vec![at(t0, a0), at(t1, a0), at(t1, a1), at(t0, a1)],
        )
    };
    let mut areas = vec![quad("hall", "corridor", 0.0, 32.0, -1.5, 1.5)];
    for k in 0..5 {
        let t = 1.0 + 6.0 * f64::from(k);
        areas.push(quad(&format!("n{k}"), "office", t, t + 6.0, 1.5, 6.5));
        // s2 is three times as deep as the others.
        let deep = if k == 2 { -16.5 } else { -6.5 };
        areas.push(quad(&format!("s{k}"), "office", t, t + 6.0, deep, -1.5));
    }
    engine_of(raw_map("askew", areas))
}

#[test]
fn a_side_of_a_corridor_drawn_askew_is_its_row_by_the_corridors_axis() {
    let e = askew_hall();
    let g = e
        .ground("the office on the south side of the hall")
        .unwrap();
    let south: Vec<f64> = g
        .top
        .iter()
        .filter(|t| t.id.starts_with('s'))
        .map(|t| t.p)
        .collect();
    assert!(south.iter().sum::<f64>() > 0.99, "{:?}", g.top);
    // The row is the row: the deep office lines the hall as the others do, no less likely.
    let (lo, hi) = south
        .iter()
        .fold((1.0f64, 0.0f64), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    assert!(hi - lo < 1e-3, "{:?}", g.top);
    // Counted east from the first office on that side: the third beyond it.
    let g = e
        .ground("the third office on the south side of the hall, counting east from s0")
        .unwrap();
    assert_eq!(goal(&g), "s3", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok, "{:?} {:?}", g.top, g.ignored);
    // Counted west from the last one, the count goes the other way.
    let g = e
        .ground("the first office on the south side of the hall counting west from s4")
        .unwrap();
    assert_eq!(goal(&g), "s3", "{:?}", g.top);
}

#[test]
fn a_count_from_a_place_midway_along_a_row_runs_both_ways() {
    // Offices a0 a1, then the restroom, then b0 b1, along the north side of a hall.
    let mut areas = vec![rect("hall", "corridor", 0.0, 0.0, 30.0, 3.0)];
    for (id, x) in [
        ("a0", 0.0),
        ("a1", 6.0),
        ("wc", 12.0),
        ("b0", 18.0),
        ("b1", 24.0),
    ] {
        let kind = if id == "wc" { "restroom" } else { "office" };
        areas.push(rect(id, kind, x, 3.0, x + 6.0, 8.0));
    }
    let e = engine_of(raw_map("row", areas));
    // Each way has a second office: the phrase did not say which way, so it asks.
    let g = e
        .ground("the second office on the north side of the hall counting from the restroom")
        .unwrap();
    assert_eq!(g.status, Status::Ambiguous, "{:?}", g.top);
    assert_eq!(top_two(&g), ["a0", "b1"], "{:?}", g.top);
    // Said which way, it is one.
    let g = e
        .ground("the second office on the north side of the hall counting east from the restroom")
        .unwrap();
    assert_eq!(goal(&g), "b1", "{:?}", g.top);
    // The first office is next to it both ways: still a question, not the nearer by a hair.
    let g = e
        .ground("the first office counting from the restroom")
        .unwrap();
    assert_eq!(top_two(&g), ["a1", "b0"], "{:?}", g.top);
    assert_eq!(g.status, Status::Ambiguous, "{:?}", g.top);
}

#[test]
fn a_relation_word_is_no_misspelling_of_a_map_term() {
    let e = engine("maps/spine.geojson");
    // "halfway" is one edit from "hallway", but the rules know it (`middles`: "halfway along").
    let g = e.ground("halfway").unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
    // A real misspelling still reads.
    let g = e.ground("the hallwya").unwrap();
    assert_eq!(goal(&g), "H1", "{:?}", g.top);
}

#[test]
fn a_count_from_a_reference_does_not_order_mirror_images() {
    let e = office();
    // Phone rooms 203 and 216 are mirror images across the middle block from the west exit:
    // equally far, so neither is "the first" or "the second".
    for q in [
        "the first phone room from the west exit",
        "the second phone room from the west exit",
    ] {
        let g = e.ground(q).unwrap();
        assert_ne!(g.status, Status::Ok, "{q}: {:?}", g.top);
        assert_eq!(top_two(&g), ["203", "216"], "{q}: {:?}", g.top);
        assert!(
            note(&g, "orders").contains("as far as"),
            "{q}: {:?}",
            g.trace
        );
    }
}

#[test]
fn but_before_a_place_excludes_it() {
    let e = office();
    let g = e
        .ground("any meeting room but yosemite near the north exit")
        .unwrap();
    assert!(g.top.first().is_some_and(|t| t.id != "124"), "{:?}", g.top);
    assert!(
        g.top.iter().all(|t| t.id != "124" || t.p < 0.01),
        "{:?}",
        g.top
    );
}

#[test]
fn a_landmark_with_doors_on_two_sides_faces_no_one_way() {
    // The lobby has doors north (south corridor) and west (south entrance hall): "behind" it
    // is not a side, and with no robot pose the frame is unknown.
    let g = office().ground("the room behind the lobby").unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
}

#[test]
fn travel_written_after_a_landmark_orders_the_heads_count() {
    let e = office();
    // Offices on the south corridor, west to east: 205, 207, 406, 408.
    let g = e
        .ground("the last office on the south corridor going east")
        .unwrap();
    assert_eq!(goal(&g), "408", "{:?}", g.top);
    let g = e
        .ground("the first office on the south corridor going east")
        .unwrap();
    assert_eq!(goal(&g), "205", "{:?}", g.top);
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
}

#[test]
fn along_a_side_is_on_that_side() {
    let e = engine("maps/spine.geojson");
    // The phone booths on the north side of the hallway are 203 and 210; "along" that side is
    // in it, not near it (which would bring in the south side's booths across the hallway).
    let along = e
        .ground("the phone booth along the north side of the hallway")
        .unwrap();
    assert_eq!(top_two(&along), ["203", "210"], "{:?}", along.top);
    assert!(
        note(&along, "on_corridor").contains("a side"),
        "{:?}",
        along.trace
    );
}

#[test]
fn a_side_of_a_part_named_only_by_adjectives_is_within_it() {
    // A row of rooms and no wing: "the east wing" is the east part of the map, and its east
    // side lies within it (a side outside would leave its own easternmost rooms out).
    let rooms: Vec<_> = (0..6)
        .map(|k| {
            let x = 4.0 * k as f64;
            rect(&format!("r{k}"), "room", x, 0.0, x + 4.0, 4.0)
        })
        .collect();
    let e = engine_of(raw_map("row", rooms));
    let g = e
        .ground("the room on the east side of the east wing")
        .unwrap();
    assert_eq!(goal(&g), "r5", "{:?}", g.top);
    assert!(
        g.chain
            .iter()
            .any(|c| c.kind == beliefnav_engine::result::StepKind::Inside),
        "{:?}",
        g.chain
    );
}

#[test]
fn the_end_of_a_place_is_the_end_of_the_place_its_words_name_best() {
    use crate::common::{engine_of, raw_map, rect};
    // "the bottom corridor" is B (y 0-2); W, short and far west, is a weaker reading of it. The
    // west end of the bottom corridor is B's west end, not W for lying farthest west.
    let e = engine_of(raw_map(
        "two corridors",
        vec![
            rect("B", "corridor", 0.0, 0.0, 30.0, 2.0),
            rect("W", "corridor", -20.0, 0.0, -18.0, 6.0),
            rect("bw", "office", 0.0, 2.0, 4.0, 6.0),
            rect("be", "office", 26.0, 2.0, 30.0, 6.0),
            rect("w1", "office", -18.0, 0.0, -14.0, 4.0),
        ],
    ));
    let g = e.ground("the west end of the bottom corridor").unwrap();
    let goal = g.goal.as_ref().unwrap();
    assert_eq!(goal.id, "B", "{:?}", g.top);
    assert!(goal.point[0] < 4.0, "{:?}", goal.point);
    let g = e
        .ground("the office at the west end of the bottom corridor")
        .unwrap();
    assert_eq!(crate::common::goal(&g), "bw", "{:?}", g.top);
}

/// A hall drawn as one polygon shaped like a Γ: an arm running north, x 0-3, and at its top an
/// arm running east, y 37-40. Offices e0 (top, in the corner under the east arm) to e4 line the
/// north arm's east side, w0-w4 its west side, and n0, n1 lie north of the east arm.
fn gamma_hall() -> Engine {
    let hall = beliefnav_engine::map::RawArea::new(
        "hall",
        "corridor",
        vec![
            (0.0, 0.0),
            (3.0, 0.0),
            (3.0, 37.0),
            (20.0, 37.0),
            (20.0, 40.0),
            (0.0, 40.0),
        ],
    );
    let mut areas = vec![hall];
    for k in 0..5 {
        let top = 37.0 - 6.0 * f64::from(k);
        areas.push(rect(&format!("e{k}"), "office", 3.0, top - 6.0, 9.0, top));
        areas.push(rect(&format!("w{k}"), "office", -6.0, top - 6.0, 0.0, top));
    }
    areas.push(rect("n0", "office", 3.0, 40.0, 9.0, 46.0));
    areas.push(rect("n1", "office", 9.0, 40.0, 15.0, 46.0));
    engine_of(raw_map("gamma", areas))
}

#[test]
fn a_room_by_a_corridors_bend_is_sided_by_the_wall_it_turns_to_it() {
    let e = gamma_hall();
    // e0 lies by the bend, where neither arm's axis holds: its west wall faces the hall, so it
    // is on the east side, and n0 (which faces the east arm from the north) is not.
    let g = e.ground("the office on the east side of the hall").unwrap();
    let east: f64 = g
        .top
        .iter()
        .filter(|t| t.id.starts_with('e'))
        .map(|t| t.p)
        .sum();
    assert!(east > 0.95, "{:?}", g.top);
    let p = |id: &str| g.top.iter().find(|t| t.id == id).map_or(0.0, |t| t.p);
    assert!((p("e0") - p("e2")).abs() < 0.02, "{:?}", g.top);
    // Counted from the top, the corner office is the first.
    let g = e
        .ground("the second office from the top on the east side of the hall")
        .unwrap();
    assert_eq!(goal(&g), "e1", "{:?}", g.top);
    let g = e
        .ground("the first office from the top on the west side of the hall")
        .unwrap();
    assert_eq!(goal(&g), "w0", "{:?}", g.top);
}

#[test]
fn a_corridor_named_by_the_places_it_joins_is_the_one_next_to_each() {
    // maps/annex.geojson: C6 joins the west corridor C2 to the west exit, C8 leads to the north
    // emergency exit, C7 passes the pantry and the print station.
    let e = engine("maps/annex.geojson");
    for (phrase, id) in [
        (
            "the short hallway connecting the west corridor to the west exit",
            "C6",
        ),
        ("the hallway leading up to the north emergency exit", "C8"),
        (
            "the corridor linking the pantry and the print station",
            "C7",
        ),
    ] {
        let g = e.ground(phrase).unwrap();
        assert_eq!(goal(&g), id, "{phrase}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok, "{phrase}: {:?}", g.question);
        assert!(
            g.chain.iter().any(|c| c.rule.starts_with("connects[")),
            "{phrase}: {:?}",
            g.chain
        );
    }
}

#[test]
fn a_place_said_before_the_verb_is_where_the_rest_is() {
    let e = office();
    let plain = e
        .ground("the second office on the north side of the south corridor counting from the west")
        .unwrap();
    let fronted = e
        .ground("on the north side of the south corridor, go to the second office counting from the west")
        .unwrap();
    assert_eq!(goal(&fronted), goal(&plain), "{:?}", fronted.top);
    assert_eq!(
        fronted.status,
        Status::Ok,
        "{:?} {:?}",
        fronted.question,
        fronted.unmatched
    );
}

#[test]
fn a_room_entered_through_its_own_lobby_still_stands_in_the_row() {
    // The real IMDF level 3:5: classroom 509в, by the men's toilets, has no door onto the
    // corridor (it is entered through 509) but its wall is on it, so it is in the north row.
    let e = common::imdf_level("Academic building №3:5");
    let g = e
        .ground("the last classroom on the north side before you hit the men's toilets")
        .unwrap();
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule.contains("the row on that side of")),
        "{:?}",
        g.chain
    );
    let p = |label: &str| {
        g.top
            .iter()
            .find(|t| t.label.contains(label))
            .map_or(0.0, |t| t.p)
    };
    assert!(p("Classroom 509в") > 0.3, "{:?}", g.top);
}
