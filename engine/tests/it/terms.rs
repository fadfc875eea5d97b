//! Query terms (engine/src/terms.rs): a synonym concept matches every area of its kind, and the
//! words it covered, as written, rank first the areas labelled with them; a word the rules know
//! is no misspelling; which words make a landmark unique (eval/constraints.rs).

use beliefnav_engine::map::{Map, RawArea};
use beliefnav_engine::result::Status;
use beliefnav_engine::{explain::explain, Engine, Query};

use crate::common::{engine_of, goal, raw_map, rect};

fn room(id: &str, kind: &str, x0: f64, x1: f64) -> RawArea {
    let mut a = rect(id, "room", x0, 0.0, x1, 6.0);
    a.subcategory = Some(kind.into());
    a
}

/// Three store rooms on a corridor; the middle one labelled as the cleaners' own.
fn floor() -> Vec<RawArea> {
    vec![
        rect("c", "corridor", 0.0, 6.0, 18.0, 8.0),
        room("s1", "storage", 0.0, 6.0),
        room("jc", "janitor's closet", 6.0, 12.0),
        room("s2", "storage", 12.0, 18.0),
    ]
}

#[test]
fn a_concept_prefers_the_area_labelled_with_its_words() {
    let e = engine_of(raw_map("terms", floor()));
    for phrase in ["the janitor's closet", "go to the janitors closet"] {
        let g = e.ground(Query::new(phrase)).unwrap();
        assert_eq!(goal(&g), "jc", "{phrase}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok, "{phrase}: {:?}", g.top);
    }
    // The concept alone still means any store: "the storage room" is a question.
    let g = e.ground(Query::new("the storage room")).unwrap();
    assert_eq!(g.status, Status::Ambiguous, "{:?}", g.top);
}

#[test]
fn the_explanation_names_the_concept_once() {
    let e = engine_of(raw_map("terms", floor()));
    let g = e.ground(Query::new("the janitor's closet")).unwrap();
    let why = explain(&e.map, &g, &[]);
    assert!(why.contains("matched `janitor's closet`;"), "{why}");
    assert!(!why.contains("`janitor`"), "{why}");
}

#[test]
fn a_word_the_rules_know_is_not_a_misspelling() {
    // "mail" (of the rules' "mail room") is one letter from "main": on a map with a main
    // entrance and no mail room it is not understood, rather than read as "main".
    let mut entrance = rect("e1", "exit", 18.0, 6.0, 20.0, 8.0);
    entrance.subcategory = Some("main entrance".into());
    let mut areas = floor();
    areas.push(entrance);
    let e = engine_of(raw_map("terms", areas));
    let g = e.ground(Query::new("the mail")).unwrap();
    assert_eq!(g.status, Status::NoMatch, "{:?}", g.top);
    // A misspelling of a map word is still read as it: "mian" is no word the rules know.
    let g = e.ground(Query::new("the mian entrance")).unwrap();
    assert_eq!(goal(&g), "e1", "{:?}", g.top);
}

#[test]
fn a_size_word_makes_no_landmark_unique() {
    // Two halls: a big one away east, a small one between stores s1 and s2. In "north of the
    // big hall between s1 and s2" the between is the hall's: "big" alone would make the big
    // hall the landmark and hand the between to the office.
    let hall = |id: &str, x0: f64, y0: f64, x1: f64, y1: f64| {
        let mut h = rect(id, "lobby", x0, y0, x1, y1);
        h.subcategory = Some("hall".into());
        h
    };
    let areas = vec![
        room("s1", "storage", 0.0, 6.0),
        hall("h1", 6.0, 0.0, 12.0, 6.0),
        room("s2", "storage", 12.0, 18.0),
        hall("h2", 30.0, 0.0, 60.0, 20.0),
        rect("o1", "office", 6.0, 6.0, 12.0, 10.0),
        rect("o2", "office", 40.0, 20.0, 46.0, 24.0),
    ];
    let e = engine_of(raw_map("halls", areas));
    let g = e
        .ground(Query::new(
            "the office north of the big hall between s1 and s2",
        ))
        .unwrap();
    assert_eq!(goal(&g), "o1", "{:?}", g.trace);
}

/// A corridor with an emergency exit at each end and the main entrance in the middle.
fn exits() -> Vec<RawArea> {
    let mut ex_w = rect("ex-w", "exit", -2.0, 0.0, 0.0, 2.0);
    ex_w.subcategory = Some("emergency exit".into());
    let mut ex_e = rect("ex-e", "exit", 30.0, 0.0, 32.0, 2.0);
    ex_e.subcategory = Some("emergency exit".into());
    let mut main = rect("main", "exit", 14.0, -2.0, 16.0, 0.0);
    main.subcategory = Some("main entrance".into());
    vec![
        rect("c", "corridor", 0.0, 0.0, 30.0, 2.0),
        room("r1", "office", 0.0, 10.0),
        ex_w,
        ex_e,
        main,
    ]
}

#[test]
fn a_door_word_is_a_word_of_a_synonym() {
    let e = engine_of(raw_map("exits", exits()));
    // "alarm door" is a synonym of an exit (RON); the grammar reads "door" as a dummy, and
    // the head takes it back from the relation it was read in front of.
    let g = e
        .ground(Query::new(
            "the alarm door at the far west end of the corridor",
        ))
        .unwrap();
    assert_eq!(goal(&g), "ex-w", "{:?}", g.top);
    // "of the building" is the whole map, not a word of the place.
    let g = e
        .ground(Query::new("the front doors of the building"))
        .unwrap();
    assert_ne!(g.status, Status::NoMatch, "{:?}", g.question);
    assert!(
        g.top
            .iter()
            .all(|t| t.id.starts_with("ex") || t.id == "main"),
        "{:?}",
        g.top
    );
}

#[test]
fn a_narrower_sense_ranks_first_the_areas_named_with_it() {
    let e = engine_of(raw_map("exits", exits()));
    // "front door" is an exit (the synonym group) and most of all the main entrance (RON
    // `senses`): the main entrance ranks first, the emergency exits stay candidates.
    let g = e.ground(Query::new("the front door")).unwrap();
    assert_eq!(goal(&g), "main", "{:?}", g.top);
    assert!(g.top.iter().any(|t| t.id == "ex-w"), "{:?}", g.top);
    // "fire door" is the other sense: an emergency exit, not the main entrance.
    let g = e.ground(Query::new("the fire door")).unwrap();
    assert!(goal(&g).starts_with("ex-"), "{:?}", g.top);
    // The group alone still means any exit: "the exit" names no sense, so no exit is first.
    let g = e.ground(Query::new("the exit")).unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.top);
}

#[test]
fn senses_are_read_from_the_rule_file() {
    // Without the section, "front door" is just an exit: the three tie, and that is a question.
    let mut rules = (*crate::common::rules()).clone();
    rules.file.senses.clear();
    let map = Map::from_raw(raw_map("exits", exits()), &rules.file.map).unwrap();
    let e = Engine::new(map, rules);
    let g = e.ground(Query::new("the front door")).unwrap();
    assert_eq!(g.status, Status::Ambiguous, "{:?}", g.top);
}

#[test]
fn a_hyphenated_compound_is_the_synonym_it_spells() {
    // "cut-through" (RON `compounds`) is one word for the grammar and "cut through", a
    // corridor synonym, for the terms; before, "through" opened an unknown relation and "the
    // cut" matched nothing.
    let e = engine_of(raw_map("exits", exits()));
    let g = e
        .ground(Query::new("the cut-through by the office"))
        .unwrap();
    assert_eq!(goal(&g), "c", "{:?}", g.top);
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
}

#[test]
fn a_form_of_a_word_the_rules_list_is_not_a_misspelling() {
    // "cooking" is one letter from "looking" (of "looking onto"), and a form of the "cook" a
    // kitchen's contents list: the word is kept, and it finds the kitchen.
    let e = crate::common::engine("maps/wharf.geojson");
    let g = e.ground("the cooking spot beside the dining room").unwrap();
    assert!(g.typos.is_empty(), "{:?}", g.typos);
    assert!(g.top[0].label.contains("kitchen"), "{:?}", g.top);
}

#[test]
fn a_counted_door_word_after_a_word_of_the_head_is_a_word_of_it() {
    // "the two alarm doors" counts alarm doors (a synonym of emergency exits); "the third door"
    // counts the rooms behind doors, no door of a kind.
    let e = crate::common::engine("maps/wharf.geojson");
    let g = e.ground("the two alarm doors").unwrap();
    assert_ne!(g.status, Status::NoMatch, "{:?}", g.top);
    assert!(
        g.top[..2]
            .iter()
            .all(|t| t.label.contains("emergency exit")),
        "{:?}",
        g.top
    );
}

#[test]
fn a_hyphenated_compound_of_three_words_is_one_word() {
    // RON compounds: "back-of-house" is one word of the place, not "back" and a relation.
    let e = crate::common::engine("maps/wharf.geojson");
    let cmd = e.parse("the back-of-house kitchen").unwrap();
    let words = crate::common::head_words(&cmd);
    assert_eq!(words, ["back\u{2011}of\u{2011}house", "kitchen"]);
}
