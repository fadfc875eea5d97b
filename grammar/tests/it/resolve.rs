//! The RON meanings the parser resolves so that the evaluator never reads the vocabulary
//! (grammar `resolve.rs`): each flag set where its word is, and not where it is not.
use crate::common::*;
use beliefnav_grammar::{Command, LevelRef, Relation};

fn relation(c: &Command) -> &Relation {
    &c.destination.constraints[0].relation
}

#[test]
fn a_beyond_phrase_is_a_proximity_beyond_its_landmark() {
    let beyond = |input: &str| match relation(&parse(input)) {
        Relation::Proximity { beyond, .. } => *beyond,
        r => panic!("{input:?}: {r:?}"),
    };
    assert!(beyond("the first room past the kitchen"));
    assert!(!beyond("the room near the kitchen"));
}

#[test]
fn an_end_noun_makes_a_side_an_end() {
    let end = |input: &str| match relation(&parse(input)) {
        Relation::Region { end, .. } | Relation::Directional { end, .. } => *end,
        r => panic!("{input:?}: {r:?}"),
    };
    assert!(end("the second office at the east end"));
    assert!(end("the room at the north end of the hallway"));
    assert!(!end("the office on the east side"));
    assert!(!end("the room north of the hallway"));
}

#[test]
fn a_comparative_size_word_compares_two() {
    let sizes = |input: &str| -> Vec<bool> {
        parse(input)
            .destination
            .head
            .sizes
            .iter()
            .map(|s| s.compares)
            .collect()
    };
    assert_eq!(sizes("the smaller auditorium"), [true]);
    assert_eq!(sizes("the small auditorium"), [false]);
}

#[test]
fn a_whole_map_phrase_is_marked_where_it_is_a_landmark() {
    let c = parse("the exit on the south side of the building");
    assert!(c.whole_map);
    assert!(!c.destination.head.whole_map);
    let c = parse("the exit on the south side of the kitchen");
    assert!(!c.whole_map);
}

#[test]
fn a_door_word_of_the_head_asks_for_the_door() {
    assert!(parse("the kitchen door").door);
    assert!(parse("the third door on the north side").door);
    assert!(!parse("the kitchen").door);
    // A door word in a landmark does not make the destination a door.
    assert!(!parse("the room next to the kitchen door").door);
}

#[test]
fn the_reserved_level_values_are_the_ends_of_the_levels() {
    let level = |input: &str| match relation(&parse(input)) {
        Relation::Level { label, .. } => label.clone(),
        r => panic!("{input:?}: {r:?}"),
    };
    assert_eq!(level("the restroom on the top floor"), Some(LevelRef::Top));
    assert_eq!(
        level("the restroom on level -1"),
        Some(LevelRef::Label("-1".into()))
    );
    assert_eq!(
        level("the restroom on the ground floor"),
        Some(LevelRef::Label("0".into()))
    );
}

#[test]
fn a_side_named_by_a_wall_word_after_a_wall_preposition_is_a_wall() {
    // The landmark of "along" (a wall preposition) is the side "the south wall of the building".
    let wall = |input: &str| -> bool {
        let c = parse(input);
        let Relation::Place { landmarks, .. } = &c.destination.constraints[0].relation else {
            return false;
        };
        landmarks.iter().any(|l| {
            l.constraints
                .iter()
                .any(|k| matches!(k.relation, Relation::Directional { wall: true, .. }))
        })
    };
    assert!(wall("the offices along the south wall of the building"));
    assert!(!wall("the offices along the south side of the building"));
}

#[test]
fn a_destination_that_is_one_relation_naming_a_point_asks_for_that_point() {
    let point = |input: &str| {
        let c = parse(input);
        c.destination.constraints.len() == 1 && c.destination.constraints[0].point
    };
    for input in [
        "halfway between the kitchen and 124",
        "the spot between the kitchen and 124",
        "stop between the women's room and joshua tree",
        "the middle of the lobby",
        "go to the north-west corner of the game room",
        "the far end of the north corridor",
        "three metres past the kitchen along the north corridor",
    ] {
        assert!(point(input), "{input:?}");
    }
    for input in [
        // A word standing for a place of its own, a head, a description after it, a door.
        "the one between the kitchen and 124",
        "the room between the kitchen and 124",
        "on the west side of the west wing, the classroom between 212 and 210",
        "the door at the far end of the corridor",
        // Relations with no point reading.
        "next to the kitchen",
        "north of the lobby",
    ] {
        assert!(!point(input), "{input:?}");
    }
}

#[test]
fn a_door_word_before_the_first_relation_belongs_to_the_head() {
    let c = parse("the alarm door at the far west end of the corridor");
    let texts = |ts: &[beliefnav_grammar::Token]| -> Vec<String> {
        ts.iter().map(|t| t.text.to_lowercase()).collect()
    };
    assert!(texts(&c.destination.head.dummies).contains(&"door".to_string()));
    assert!(!texts(&c.destination.constraints[0].dummies).contains(&"door".to_string()));
    assert!(c.door);
    // The relation's span starts after it, the head's ends with it.
    let input = "the alarm door at the far west end of the corridor";
    let rel = c.destination.constraints[0].span;
    assert!(
        input[rel.start..rel.end].starts_with("at the far"),
        "{rel:?}"
    );
    let head = c.destination.head.span.unwrap();
    assert_eq!(&input[head.start..head.end], "the alarm door");
    // A comma between them keeps it where it is.
    let c = parse("the alarm, door at the far west end of the corridor");
    assert!(texts(&c.destination.head.dummies)
        .iter()
        .all(|d| d != "door"));
}

#[test]
fn a_whole_map_phrase_after_of_ends_the_head() {
    let c = parse("the front doors of the building");
    let words: Vec<&str> = c
        .destination
        .head
        .words
        .iter()
        .map(|t| t.text.as_str())
        .collect();
    assert_eq!(words, ["front"]);
    // Not without "of", nor when it is all the head says.
    let c = parse("the front building");
    assert_eq!(
        c.destination.head.words.len(),
        2,
        "{:?}",
        c.destination.head.words
    );
    assert!(parse("the building").destination.head.whole_map);
}
