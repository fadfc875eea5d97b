//! Places described by what is in them or what is done there (engine/src/eval/contents.rs):
//! a clause opened by a RON `kinds.clauses` word is matched, lexically, against the RON
//! `kinds.contents` lists, on a small hand-built map and on maps/office.ron.

use beliefnav_engine::map::{Map, RawArea};
use beliefnav_engine::result::{Grounding, Status, StepKind};
use beliefnav_engine::rules::Rules;
use beliefnav_engine::{explain::explain, Engine, Query};

use crate::common::{engine, engine_of, goal, raw_map, rect, ROOT};

fn room(id: &str, kind: &str, x0: f64, x1: f64) -> RawArea {
    let mut a = rect(id, "room", x0, 0.0, x1, 6.0);
    a.subcategory = Some(kind.into());
    a
}

/// A row of rooms of different kinds on a corridor, none named after what it holds.
fn floor() -> Vec<RawArea> {
    let mut corridor = rect("c", "corridor", 0.0, 6.0, 48.0, 8.0);
    corridor.subcategory = Some("corridor".into());
    vec![
        corridor,
        room("k", "kitchen", 0.0, 6.0),
        room("g", "entertainment area", 6.0, 12.0),
        room("s", "server room", 12.0, 18.0),
        room("m1", "meeting room", 18.0, 24.0),
        room("m2", "meeting room", 24.0, 30.0),
        room("o1", "office", 30.0, 36.0),
        room("204", "office", 36.0, 42.0),
        room("st", "storage", 42.0, 48.0),
    ]
}

fn ground(e: &Engine, phrase: &str) -> Grounding {
    e.ground(Query::new(phrase)).unwrap()
}

/// The notes of the trace that name a contents clause.
fn contents_note(g: &Grounding) -> String {
    g.trace
        .iter()
        .filter_map(|t| t.note.as_deref())
        .filter(|n| n.contains("says what the place holds"))
        .collect::<Vec<_>>()
        .join(" | ")
}

#[test]
fn a_clause_of_contents_or_activities_picks_the_kind_that_holds_it() {
    let e = engine_of(raw_map("contents", floor()));
    for (phrase, want, kind, listed) in [
        (
            "the room with the foosball table",
            "g",
            "entertainment area",
            "foosball table",
        ),
        (
            "the room full of computer racks",
            "s",
            "server room",
            "computer rack",
        ),
        (
            "where people heat up their lunch",
            "k",
            "kitchen",
            "heat up",
        ),
        ("somewhere for making coffee", "k", "kitchen", "make coffee"),
        (
            "the room that holds the spare boxes",
            "st",
            "storage",
            "box",
        ),
    ] {
        let g = ground(&e, phrase);
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok, "{phrase}: {:?}", g.ignored);
        let note = contents_note(&g);
        assert!(
            note.contains(&format!("`{kind}`")) && note.contains(&format!("`{listed}`")),
            "{phrase}: {note}"
        );
        // The listed phrase is said in the trace, not taken as a typo of a relation word.
        assert!(g.typos.is_empty(), "{phrase}: {:?}", g.typos);
    }
}

#[test]
fn a_word_many_kinds_list_says_less_than_a_word_one_kind_lists() {
    // "wash up" (a kitchen's) covers as many words as "wash" and "cyclist" (a shower room's),
    // but "up" is listed by many kinds ("heat up", "go up") and "cyclist" by one.
    let mut areas = floor();
    areas.push(room("sh", "shower room", 48.0, 54.0));
    let e = engine_of(raw_map("contents", areas));
    let g = ground(&e, "go to where the cyclists wash up");
    assert_eq!(goal(&g), "sh", "{:?}", g.top);
    let second = g.top.get(1).map_or(0.0, |t| t.p);
    assert!(g.top[0].p > 2.0 * second, "{:?}", g.top);
    // A clause opened by "where" alone reads too: "the place where meals get cooked".
    let g = ground(&e, "the place where meals get cooked");
    assert_eq!(goal(&g), "k", "{:?}", g.top);
    assert!(
        contents_note(&g).contains("`kitchen`"),
        "{}",
        contents_note(&g)
    );
}

#[test]
fn head_words_no_area_matches_are_read_as_what_the_place_holds() {
    // "the refrigerator", "the foosball nook": no area is named so, but the kinds' contents
    // lists hold the words; a word no list holds ("nook") stays not understood.
    let e = engine_of(raw_map("contents", floor()));
    for (phrase, want, kind) in [
        ("the refrigerator", "k", "kitchen"),
        ("the foosball nook", "g", "entertainment area"),
        ("the server racks", "s", "server room"),
    ] {
        let g = ground(&e, phrase);
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        assert!(
            contents_note(&g).contains(&format!("`{kind}`")),
            "{phrase}: {}",
            contents_note(&g)
        );
    }
    let g = ground(&e, "the foosball nook");
    assert_eq!(g.unmatched, ["nook"], "{:?}", g.top);
    assert_ne!(g.status, Status::Ok);
    // "the projector room": a room with a projector, which a meeting room's list holds; the
    // two meeting rooms tie, so that is a question.
    let g = ground(&e, "the projector room");
    assert_eq!(g.status, Status::Ambiguous, "{:?}", g.top);
    assert!(
        g.top[..2].iter().all(|t| t.id.starts_with('m')),
        "{:?}",
        g.top
    );
    // A word no list holds stays not understood.
    let g = ground(&e, "the glorp room");
    assert_eq!(g.unmatched, ["glorp"], "{:?}", g.top);
}

#[test]
fn relations_after_a_clause_are_the_heads() {
    // "the room for meetings next to the server room": the server room is beside the room,
    // not a place the meetings hold; before, the clause's words swallowed the relation.
    let e = engine_of(raw_map("contents", floor()));
    for phrase in [
        "the room for meetings next to the server room",
        "the room with the big table right beside the server room",
    ] {
        let g = ground(&e, phrase);
        assert_eq!(goal(&g), "m1", "{phrase}: {:?}", g.top);
        assert!(
            g.trace.iter().any(|t| t.chain.kind == StepKind::Proximity),
            "{phrase}: the relation is grounded"
        );
        assert!(
            g.ignored.iter().all(|i| !i.text.contains("server")),
            "{phrase}: {:?}",
            g.ignored
        );
    }
}

#[test]
fn a_plural_in_a_clause_meets_its_synonym() {
    // "classes" is the plural of "class", a synonym of classroom: the clause names the kind.
    let mut areas = floor();
    areas.push(room("cl", "classroom", 48.0, 54.0));
    let e = engine_of(raw_map("contents", areas));
    for phrase in ["the room for classes", "the room for class"] {
        let g = ground(&e, phrase);
        assert_eq!(goal(&g), "cl", "{phrase}: {:?}", g.top);
        assert!(contents_note(&g).contains("classroom"), "{phrase}");
    }
}

#[test]
fn without_the_clause_the_same_heads_do_not_decide() {
    let e = engine_of(raw_map("contents", floor()));
    let g = ground(&e, "the room");
    assert_ne!(g.status, Status::Ok);
}

#[test]
fn a_clause_no_list_holds_stays_not_understood() {
    let e = engine_of(raw_map("contents", floor()));
    let g = ground(&e, "the room with the glorp");
    assert_ne!(g.status, Status::Ok);
    assert!(
        g.ignored.iter().any(|i| i.text == "with the glorp"),
        "{:?}",
        g.ignored
    );
    assert!(contents_note(&g).is_empty());
}

#[test]
fn an_id_and_a_kind_the_head_names_still_win() {
    let e = engine_of(raw_map("contents", floor()));
    // 204 is an office: the microwave is no reason to go to the kitchen instead.
    let g = ground(&e, "204 with the microwave");
    assert_eq!(goal(&g), "204", "{:?}", g.top);
    assert_eq!(g.status, Status::Partial);
    assert!(g.ignored.iter().any(|i| i.text == "with the microwave"));
    // "the office" keeps to offices: the clause names no office here.
    let g = ground(&e, "the office with the microwave");
    assert!(
        goal(&g).starts_with('o') || goal(&g) == "204",
        "{:?}",
        g.top
    );
    assert_ne!(g.status, Status::Ok);
    // A clause that fits the kind the head names ranks nothing away from it.
    let g = ground(&e, "the meeting room with the whiteboard");
    assert!(goal(&g).starts_with('m'), "{:?}", g.top);
    assert!(contents_note(&g).contains("`meeting room`"));
}

#[test]
fn things_joined_by_and_are_both_what_the_place_holds() {
    let e = engine_of(raw_map("contents", floor()));
    let g = ground(&e, "the spot with the microwaves and the fridge");
    assert_eq!(goal(&g), "k", "{:?}", g.top);
    assert_eq!(g.status, Status::Ok, "{:?}", g.ignored);
    let note = contents_note(&g);
    assert!(
        note.contains("`microwave`") && note.contains("`fridge`"),
        "{note}"
    );
}

#[test]
fn a_thing_two_kinds_hold_leaves_both() {
    let e = engine_of(raw_map("contents", floor()));
    // Both meeting rooms list a whiteboard, and nothing tells them apart.
    let g = ground(&e, "the spot with the whiteboard");
    assert_eq!(g.status, Status::Ambiguous, "{:?}", g.top);
    let ids: Vec<&str> = g.top.iter().take(2).map(|t| t.id.as_str()).collect();
    assert!(ids.contains(&"m1") && ids.contains(&"m2"), "{ids:?}");
}

#[test]
fn on_the_office_map() {
    let e = engine("maps/office.ron");
    for (phrase, want) in [
        ("the room with the foosball table", "250"),
        ("the room full of computer racks", "226"),
        ("where people heat up their lunch", "kitchen"),
        ("somewhere for making coffee", "kitchen"),
        ("the one with the shelves of books", "213"),
    ] {
        let g = ground(&e, phrase);
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        assert_eq!(g.status, Status::Ok, "{phrase}: {:?}", g.ignored);
    }
}

#[test]
fn explains_a_contents_clause() {
    let e = engine("maps/office.ron");
    let g = e
        .ground(Query::new("the room full of computer racks").keep_steps())
        .unwrap();
    let steps = g.step_beliefs.clone();
    let text = explain(&e.map, &g, &steps);
    assert!(text.contains("as listed for `server room"), "{text}");
    insta::assert_snapshot!("office_contents", text);
}

fn rules_with(edit: impl Fn(String) -> String) -> Result<Rules, String> {
    let text = std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap();
    Rules::from_str(&edit(text), "edited.ron").map_err(|e| format!("{e:?}"))
}

#[test]
fn the_lists_are_read_from_the_rule_file() {
    let phrase = "the room with the trampoline";
    let before = engine_of(raw_map("contents", floor()));
    assert_ne!(goal(&ground(&before, phrase)), "g");
    let rules = rules_with(|t| {
        t.replacen(
            "\"entertainment area\": [\"foosball\",",
            "\"entertainment area\": [\"trampoline\", \"foosball\",",
            1,
        )
    })
    .unwrap();
    let rules = std::sync::Arc::new(rules);
    let map = Map::from_raw(raw_map("contents", floor()), &rules.file.map).unwrap();
    let after = Engine::new(map, rules);
    let g = ground(&after, phrase);
    assert_eq!(goal(&g), "g", "{:?}", g.top);
    assert!(contents_note(&g).contains("`trampoline`"));
}

#[test]
fn a_clause_opener_that_is_no_relation_is_refused() {
    let Err(err) =
        rules_with(|t| t.replacen("clauses: [\"with\",", "clauses: [\"amid\", \"with\",", 1))
    else {
        panic!("a clause opener that is no relation loaded");
    };
    assert!(
        err.contains("kinds.clauses") && err.contains("amid"),
        "{err}"
    );
    assert!(err.contains("unknown_relations"), "{err}");
}

#[test]
fn a_kind_named_with_room_or_area_finds_the_list_without_it() {
    // The map says "shower room" and "locker area"; the rule file lists "shower" and "locker".
    let mut areas = floor();
    areas.push(room("sh", "shower room", 48.0, 54.0));
    areas.push(room("lk", "locker area", 54.0, 60.0));
    let e = engine_of(raw_map("contents", areas));
    for (phrase, want) in [
        ("the room with the towels", "sh"),
        ("where everybody stashes their helmets", "lk"),
    ] {
        let g = ground(&e, phrase);
        assert_eq!(goal(&g), want, "{phrase}: {:?}", g.top);
        assert!(!contents_note(&g).is_empty(), "{phrase}");
    }
}

#[test]
fn workshop_rooms_are_found_by_what_is_made_there() {
    // The RON lists of a design office's making rooms: models, 3D prints, workbenches.
    let mut areas = floor();
    areas.push(room("mm", "model-making room", 48.0, 54.0));
    areas.push(room("3d", "3d print room", 54.0, 60.0));
    areas.push(room("ws", "workshop", 60.0, 66.0));
    let e = engine_of(raw_map("contents", areas));
    for (said, want) in [
        ("the room where they build scale models out of foam", "mm"),
        (
            "the room where machines print plastic parts layer by layer",
            "3d",
        ),
        ("the room with the workbench and the saws", "ws"),
    ] {
        let g = ground(&e, said);
        assert_eq!(goal(&g), want, "{said}: {:?}", g.top);
    }
}

#[test]
fn who_the_opener_names_and_the_verbs_particle_are_words_of_the_clause() {
    // "where visitors check in": "visitors" is a word of the opener, "in" ends the sentence
    // as the verb's particle, not a relation of the head; the clause reads whole.
    let e = engine("maps/spine.geojson");
    let g = ground(&e, "the welcome area where visitors check in");
    assert_eq!(g.status, Status::Ok, "{:?}", g.ignored);
    assert!(g.ignored.is_empty(), "{:?}", g.ignored);
    let note = contents_note(&g);
    assert!(note.contains("`where visitors check in`"), "{note}");
    assert!(note.contains("(`visitor`)"), "{note}");
}
