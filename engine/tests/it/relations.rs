//! Relations beyond the paper: counted steps, ids written with hyphens, labels for people.

use beliefnav_engine::{map::Map, result::Status, Engine};

fn office() -> Engine {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let rules = crate::common::rules();
    let map = Map::load(format!("{root}/maps/office.ron").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

fn top1(e: &Engine, phrase: &str) -> String {
    e.ground(phrase)
        .unwrap()
        .goal
        .map(|g| g.id)
        .unwrap_or_default()
}

#[test]
fn counted_steps_pick_the_nth_area_in_line() {
    let e = office();
    // North row, west to east: ... wc-w, kitchen, (entrance hall c-nh), 124, 305, 128.
    assert_eq!(top1(&e, "one door east of the kitchen"), "124");
    assert_eq!(top1(&e, "the area two doors east of the kitchen"), "305");
    assert_eq!(top1(&e, "three doors east of the kitchen"), "128");
    let g = e.ground("two doors east of the kitchen").unwrap();
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule.contains("counts[\"two doors\"]")),
        "{:?}",
        g.chain
    );
}

#[test]
fn hyphenated_ids_with_digits_are_one_word() {
    let e = office();
    assert_eq!(top1(&e, "go to c-n-4"), "c-n-4");
    let g = e.ground("the meeting room north of c-m-4").unwrap();
    assert_eq!(g.trace[0].words[0].word, "c-m-4");
    // Without digits a hyphen still splits words: "north-east" is a direction.
    let g = e.ground("the north-east exit").unwrap();
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule.contains("directions[\"north east\"]")),
        "{:?}",
        g.chain
    );
}

#[test]
fn ids_without_digits_are_said_as_words() {
    let e = office();
    assert_eq!(top1(&e, "exit-w"), "exit-w");
    assert_eq!(top1(&e, "wc-m please"), "wc-m");
}

#[test]
fn ambiguous_question_names_places_readably() {
    let e = office();
    let g = e.ground("the phone room").unwrap();
    assert_eq!(g.status, Status::Ambiguous);
    let q = g.question.unwrap();
    assert!(q.starts_with("did you mean ") && q.contains(" or "), "{q}");
    assert!(q.contains("phone room"), "{q}");
}

#[test]
fn an_unknown_kind_of_place_is_no_match_not_a_guess() {
    let e = office();
    // office.ron has no stairs: the constraints alone must not send the robot anywhere.
    let g = e.ground("the stairs in the west wing").unwrap();
    assert_eq!(g.status, Status::NoMatch);
    assert!(g.goal.is_none());
    assert!(
        g.question.as_deref().unwrap().contains("`stairs`"),
        "{:?}",
        g.question
    );
    // A generic head is not an unknown kind.
    let g = e.ground("the place next to the kitchen").unwrap();
    assert_ne!(g.status, Status::NoMatch);
}

#[test]
fn a_bare_direction_after_in_is_a_region_not_a_place() {
    let e = office();
    // "in the south" ranks storage rooms southwards; "in the game room" is containment.
    assert_eq!(top1(&e, "the storage room in the south"), "402");
    let g = e.ground("the phone room in the game room").unwrap();
    assert!(
        g.chain
            .iter()
            .any(|c| c.kind == beliefnav_engine::result::StepKind::Containment),
        "{:?}",
        g.chain
    );
    assert!(
        ["252", "255"].contains(&g.top[0].id.as_str()),
        "{:?}",
        g.top
    );
}

#[test]
fn nearest_first_in_a_noun_phrase_means_nearest_to_the_robot() {
    let e = office();
    let from = |phrase: &str, at: &str| {
        e.ground(beliefnav_engine::Query::new(phrase).from(at))
            .unwrap()
            .goal
            .unwrap()
            .id
    };
    // p-3 is by the south corridor near the lobby, p-2 up by 303 in the north-east.
    assert_eq!(from("the nearest printer", "lobby"), "p-3");
    assert_eq!(from("the nearest printer", "130"), "p-2");
    let g = e
        .ground(beliefnav_engine::Query::new("the closest printer").from("130"))
        .unwrap();
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule.contains("nearest[\"closest\"] from 130")),
        "{:?}",
        g.chain
    );
    // Followed by a landmark, "nearest" introduces it: the printer nearest to the game room.
    let g = e.ground("the printer nearest the game room").unwrap();
    assert!(g
        .chain
        .iter()
        .any(|c| c.kind == beliefnav_engine::result::StepKind::Superlative));
    assert_eq!(g.goal.unwrap().id, "p-3");
}

#[test]
fn nearest_before_an_id_or_article_names_a_landmark() {
    let e = office();
    for phrase in [
        "nearest 124",
        "nearest the kitchen",
        "closest to the kitchen",
    ] {
        let g = e.ground(phrase).unwrap();
        assert!(
            g.chain
                .iter()
                .any(|c| c.kind == beliefnav_engine::result::StepKind::Proximity),
            "{phrase}: {:?}",
            g.chain
        );
    }
}

#[test]
fn ordinals_count_only_areas_like_the_head() {
    let e = office();
    // South row east of the lobby: 404 (meeting room), 406 (office), 312 (working area), 408 (office).
    assert_eq!(top1(&e, "the first office east of the lobby"), "406");
    assert_eq!(top1(&e, "the second office east of the lobby"), "408");
    // North row east of the kitchen, corridors skipped: 124 (room), 305 (area), 128 (room).
    assert_eq!(top1(&e, "the second room east of the kitchen"), "128");
    // There is no third meeting room in line west of 124: the count says nothing.
    let g = e.ground("the third meeting room west of 124").unwrap();
    assert!(
        g.trace.iter().any(|t| t
            .note
            .as_deref()
            .is_some_and(|n| n.contains("no area stands"))),
        "{:?}",
        g.trace
    );
}

#[test]
fn tighteners_narrow_the_relation_they_precede() {
    let e = office();
    let plain = e.ground("the room east of the kitchen").unwrap();
    let tight = e.ground("the room just east of the kitchen").unwrap();
    assert_eq!(plain.goal.as_ref().unwrap().id, "124");
    assert_eq!(tight.goal.as_ref().unwrap().id, "124");
    assert!(
        tight.margin > plain.margin,
        "just: {} vs {}",
        tight.margin,
        plain.margin
    );
    let near = e.ground("the office near wc-m").unwrap();
    let right_near = e.ground("the office right near wc-m").unwrap();
    assert!(right_near.margin > near.margin);
    let c = e
        .rules
        .grammar
        .parse("the office directly north of the lobby")
        .unwrap();
    assert_eq!(c.destination.constraints[0].tight, 0.5);
}

#[test]
fn at_the_end_of_a_hallway_means_near_its_ends() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let rules = crate::common::rules();
    let map = Map::load(
        format!("{root}/maps/spine.geojson").as_ref(),
        &rules.file.map,
    )
    .unwrap();
    let e = Engine::new(map, rules);
    // The main hallway runs east-west; the rooms at its two ends are the four corner rooms.
    let g = e.ground("the room at the end of the hallway").unwrap();
    let mut top4: Vec<&str> = g.top.iter().take(4).map(|t| t.id.as_str()).collect();
    top4.sort();
    assert_eq!(top4, ["101", "116", "201", "214"], "{:?}", g.top);
    assert!(g
        .chain
        .iter()
        .any(|c| c.kind == beliefnav_engine::result::StepKind::End));
    // "the far end" from the west wing is the east end.
    let far = e
        .ground(beliefnav_engine::Query::new("the room at the far end of the hallway").from("WW"))
        .unwrap();
    assert!(
        ["116", "214"].contains(&far.top[0].id.as_str()),
        "{:?}",
        far.top
    );
    assert!(
        far.top
            .iter()
            .take(2)
            .all(|t| t.id == "116" || t.id == "214"),
        "{:?}",
        far.top
    );
}

#[test]
fn farthest_first_in_a_noun_phrase_means_farthest_from_the_robot() {
    let e = office();
    let g = e
        .ground(beliefnav_engine::Query::new("the farthest printer").from("lobby"))
        .unwrap();
    // From the lobby, p-3 is the nearest printer: the farthest is another one.
    assert_ne!(g.goal.as_ref().unwrap().id, "p-3", "{:?}", g.top);
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule.contains("farthest[\"farthest\"] from lobby")),
        "{:?}",
        g.chain
    );
    let near = e
        .ground(beliefnav_engine::Query::new("the nearest printer").from("130"))
        .unwrap();
    let far = e
        .ground(beliefnav_engine::Query::new("the furthest printer").from("130"))
        .unwrap();
    assert_ne!(near.goal.unwrap().id, far.goal.unwrap().id);
}

/// The two best areas of a grounding, in order.
fn top2(e: &Engine, phrase: &str) -> Vec<String> {
    let g = e.ground(phrase).unwrap();
    g.top.iter().take(2).map(|r| r.id.clone()).collect()
}

#[test]
fn diagonally_across_is_one_place_along_not_straight_across() {
    let e = office();
    // Across the north corridor from the kitchen (x 31-38): 222 (33.5-36.5) straight across,
    // with 220 (27.5-33.5) and 224 (36.5-44.5) on either side of it.
    let straight = e.ground("the room across from the kitchen").unwrap();
    assert!(
        straight.top.iter().take(3).any(|r| r.id == "222"),
        "{:?}",
        straight.top
    );
    let g = e
        .ground("the room diagonally across from the kitchen")
        .unwrap();
    let mut two: Vec<&str> = g.top.iter().take(2).map(|r| r.id.as_str()).collect();
    two.sort();
    assert_eq!(two, ["220", "224"], "{:?}", g.top);
    assert!(g.top.iter().take(3).all(|r| r.id != "222"), "{:?}", g.top);
    // Both neighbours fit: a question, not a guess.
    assert_eq!(g.status, Status::Ambiguous, "{:?}", g.top);
    let step = g
        .chain
        .iter()
        .find(|c| c.kind.name() == "diagonal")
        .expect("a diagonal step");
    assert_eq!(step.rule, "relations[\"diagonally across from\"]");
    // A side picks one of them.
    assert_eq!(
        top1(&e, "the eastern room diagonally across from the kitchen"),
        "224"
    );
    assert_eq!(
        top1(&e, "the western room diagonally across from the kitchen"),
        "220"
    );
    // Other phrases of the same relation, with a hyphen as written.
    assert_eq!(
        top2(&e, "the room kitty-corner from the kitchen"),
        top2(&e, "the room diagonally across from the kitchen")
    );
}

#[test]
fn a_bit_and_slightly_say_nothing_a_relation_does_not() {
    let e = office();
    let plain = e.ground("the room east of the kitchen").unwrap();
    for phrase in [
        "the room a bit east of the kitchen",
        "the room slightly east of the kitchen",
    ] {
        let g = e.ground(phrase).unwrap();
        let ids = |g: &beliefnav_engine::result::Grounding| -> Vec<(String, f64)> {
            g.top.iter().map(|t| (t.id.clone(), t.p)).collect()
        };
        assert_eq!(g.status, plain.status, "{phrase}");
        assert_eq!(ids(&g), ids(&plain), "{phrase}");
        assert!(g.unmatched.is_empty(), "{phrase}: {:?}", g.unmatched);
    }
    // With no head it is no longer nothing at all: the areas just east, and a question.
    let g = e.ground("a bit east of the kitchen").unwrap();
    assert_ne!(g.status, Status::NoMatch, "{:?}", g.top);
}

#[test]
fn a_side_of_a_place_that_holds_others_includes_what_borders_it_there() {
    use crate::common::{engine_of, goal, raw_map, rect};
    // The foyer holds an information desk, so it is a container; the restrooms border it.
    let e = engine_of(raw_map(
        "foyer",
        vec![
            rect("foyer", "foyer", 0.0, 0.0, 20.0, 20.0),
            rect("desk", "information", 10.0, 10.0, 11.0, 11.0),
            rect("r-ne", "restroom", 20.0, 14.0, 24.0, 20.0),
            rect("r-sw", "restroom", -4.0, 0.0, 0.0, 4.0),
            rect("r-far", "restroom", -30.0, 0.0, -26.0, 4.0),
        ],
    ));
    let g = e
        .ground("the restroom on the north-east side of the foyer")
        .unwrap();
    assert_eq!(goal(&g), "r-ne", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok, "{:?}", g.question);
    let g = e
        .ground("the restroom on the south-west side of the foyer")
        .unwrap();
    assert_eq!(goal(&g), "r-sw", "{:?}", g.top);
    // What lies inside still comes first for a head of its kind.
    let g = e
        .ground("the information desk on the north-east side of the foyer")
        .unwrap();
    assert_eq!(goal(&g), "desk", "{:?}", g.top);
}

/// A hall (x 0-10, y 0-12) with a notch on its east side (x 8-10, y 2-10) holding three small
/// rooms n (north), m, s, and a corridor along the east (x 10-12, y -5 to 20); an office east
/// of the corridor.
fn notched_hall() -> Engine {
    use crate::common::{engine_of, raw_map, rect};
    let hall = beliefnav_engine::map::RawArea::new(
        "hall",
        "meeting room",
        vec![
            (0.0, 0.0),
            (10.0, 0.0),
            (10.0, 2.0),
            (8.0, 2.0),
            (8.0, 10.0),
            (10.0, 10.0),
            (10.0, 12.0),
            (0.0, 12.0),
        ],
    );
    let areas = vec![
        hall,
        rect("s", "storage", 8.0, 2.0, 10.0, 4.6),
        rect("m", "storage", 8.0, 4.6, 10.0, 7.3),
        rect("n", "storage", 8.0, 7.3, 10.0, 10.0),
        rect("corridor", "corridor", 10.0, -5.0, 12.0, 20.0),
        rect("office", "office", 12.0, 0.0, 18.0, 12.0),
    ];
    engine_of(raw_map("notched hall", areas))
}

#[test]
fn between_two_places_facing_along_a_stretch_is_every_area_along_it() {
    let e = notched_hall();
    // The line between the hall's and the corridor's centres crosses only the middle room;
    // all three lie between the two.
    let g = e
        .ground("the storage room between the meeting room and the corridor")
        .unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
    let p = |id: &str| g.top.iter().find(|t| t.id == id).map_or(0.0, |t| t.p);
    assert!(p("n") > 0.3 && p("m") > 0.3 && p("s") > 0.3, "{:?}", g.top);
    let g = e
        .ground(
            "the northernmost of the three storage rooms between the meeting room and the corridor",
        )
        .unwrap();
    assert_eq!(
        g.goal.as_ref().map(|g| g.id.as_str()),
        Some("n"),
        "{:?}",
        g.top
    );
    assert_eq!(g.status, Status::Ok, "{:?}", g.question);
}
