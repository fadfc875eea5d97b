//! Parses of destination phrases with the vocabulary of rules/default.ron: the shape of the
//! tree and the spans into the user's text. Errors and properties are in errors.rs.

use crate::common;

use beliefnav_grammar::{Constraint, Description, DirMode, Grammar, Relation, SizeOrder, Unknown};
use common::*;

#[test]
fn a_phrase_in_two_competing_classes_is_reported() {
    let base = vocabulary().conflicts();
    let mut v = vocabulary();
    v.directional_prepositions.insert("next to".into(), 90.0);
    let more = v.conflicts();
    assert!(more.iter().any(|(p, _, _)| p == "next to"), "{more:?}");
    assert_eq!(more.len(), base.len() + 1, "{more:?}");
}

#[test]
fn an_unusable_phrase_does_not_compile() {
    let mut v = vocabulary();
    v.proximity.insert("near!".into(), 1.0);
    let e = Grammar::compile(v).expect_err("`near!` is rejected");
    let msg = e.to_string();
    assert!(msg.contains("near!") && msg.contains("proximity"), "{msg}");
    let mut v = vocabulary();
    v.articles.push("  ".into());
    assert!(Grammar::compile(v).is_err(), "an empty article is rejected");
}

#[test]
fn a_new_phrase_is_picked_up_at_compile_time() {
    let mut v = vocabulary();
    v.proximity.insert("in the vicinity of".into(), 0.9);
    let g = Grammar::compile(v).expect("compiles");
    let d = g
        .parse("the meeting room in the vicinity of the north exit")
        .expect("parses")
        .destination;
    assert_eq!(d.constraints.len(), 1, "{d:#?}");
    assert!(
        matches!(d.constraints[0].relation, Relation::Proximity { spread, .. } if spread == 0.9)
    );
    assert_eq!(d.constraints[0].rule, "proximity[\"in the vicinity of\"]");
}

#[test]
fn opener_is_stripped() {
    let input = "could you please head over to the kitchen";
    let c = head!(input => ["kitchen"]);
    let o = c.opener.expect("an opener");
    assert_eq!(at(input, o.span), "could you please head over to");
    assert_eq!(at(input, c.destination.head.span.unwrap()), "the kitchen");
    head!("go to the kitchen" => ["kitchen"]);
    head!("please, the kitchen" => ["kitchen"]);
    // Verbs in a row, each with its objects: "go stand at", "come meet me at".
    for (input, opener) in [
        ("go stand at the kitchen", "go stand at"),
        ("come meet me at the kitchen", "come meet me at"),
        ("head out to the kitchen", "head out to"),
    ] {
        let c = head!(input => ["kitchen"]);
        assert_eq!(at(input, c.opener.expect("an opener").span), opener);
    }
}

#[test]
fn a_verb_after_a_place_said_first_opens_the_rest() {
    // "on the north side of the south corridor, go to the second office": the place said first
    // is the head, the rest an apposition of it, and "go to" no word of the office.
    let input = "on the north side of the south corridor, go to the second office";
    let c = parse(input);
    assert!(matches!(
        c.destination.constraints[..],
        [Constraint {
            relation: Relation::Directional { angle: 90.0, .. },
            ..
        }]
    ));
    let [office] = &c.destination.appositions[..] else {
        panic!("{:?}", c.destination.appositions)
    };
    assert_eq!(words(office), ["office"]);
    assert_eq!(at(input, office.span), "the second office");
    // The same after a carry verb: what is carried is no place either.
    let c = parse("in the west wing, take the parcels to the meeting room");
    assert_eq!(words(&c.destination.appositions[0]), ["meeting", "room"]);
}

#[test]
fn what_a_carry_verb_carries_is_part_of_the_opener() {
    let input = "take the spare cables to the team room beside the rack room";
    let c = parse(input);
    assert_eq!(words(&c.destination), ["team", "room"]);
    assert_eq!(
        at(input, c.opener.unwrap().span),
        "take the spare cables to"
    );
    head!("bring the box on the cart into the kitchen" => ["kitchen"]);
    // A relation word in the object gives the carry reading up: the object list reads "the box".
    let input = "take the box next to the printer to the kitchen";
    let c = parse(input);
    assert_eq!(at(input, c.opener.unwrap().span), "take the box");
    // Without a carry particle there is nothing carried: "the spare cables" is the place.
    head!("take the spare cables" => ["spare", "cables"]);
    // Only the RON lists decide: without carry verbs the cargo is read as the destination.
    let mut v = vocabulary();
    v.carry_verbs.clear();
    let g = Grammar::compile(v).expect("compiles");
    let c = g
        .parse("take the spare cables to the team room")
        .expect("parses");
    assert_ne!(words(&c.destination), ["team", "room"]);
}

#[test]
fn a_side_named_by_a_place_ranks_by_closeness_and_a_direction_stays_a_region() {
    let c = parse("the desk area on the hallway side");
    assert_eq!(words(&c.destination), ["desk", "area"]);
    match &c.destination.constraints[0].relation {
        Relation::Superlative { landmark, .. } => assert_eq!(words(landmark), ["hallway"]),
        r => panic!("{r:?}"),
    }
    assert_eq!(c.destination.constraints[0].rule, "place_sides[\"side\"]");
    let c = parse("the desk area on the north side");
    assert!(matches!(
        c.destination.constraints[0].relation,
        Relation::Region { .. }
    ));
}

#[test]
fn articles_are_optional_and_kept_as_dummies() {
    let c = head!("the kitchen" => ["kitchen"]);
    assert_eq!(
        c.destination
            .head
            .dummies
            .iter()
            .map(|t| t.text.as_str())
            .collect::<Vec<_>>(),
        ["the"]
    );
    let c = head!("kitchen" => ["kitchen"]);
    assert!(c.opener.is_none() && c.destination.head.dummies.is_empty());
    head!("a kitchen" => ["kitchen"]);
}

#[test]
fn trailing_comma_and_please_add_nothing() {
    for input in [
        "the kitchen, please",
        "the kitchen please",
        "the kitchen.",
        "  the kitchen ,  please!  ",
    ] {
        let c = parse(input);
        assert_eq!(words(&c.destination), ["kitchen"], "{input:?}");
        assert!(c.destination.constraints.is_empty(), "{input:?}");
        for a in &c.destination.appositions {
            assert!(
                a.head.is_empty() && a.constraints.is_empty(),
                "{input:?}: trailing words describe a place: {a:#?}"
            );
        }
    }
}

#[test]
fn several_constraints_on_one_head() {
    let input = "the working area next to the printer, the one along the north corridor";
    let d = parse(input).destination;
    assert_eq!(words(&d), ["working", "area"]);
    assert_eq!(d.constraints.len(), 1, "{d:#?}");
    let c = &d.constraints[0];
    assert!(matches!(c.relation, Relation::Proximity { .. }), "{c:#?}");
    assert_eq!(c.rule, "proximity[\"next to\"]");
    assert_eq!(at(input, c.phrase.span).trim(), "next to");
    assert_eq!(words(landmark(c)), ["printer"]);
    assert_eq!(d.appositions.len(), 1, "{d:#?}");
    let a = &d.appositions[0];
    assert!(
        a.head.is_empty(),
        "`the one` is not a new head: {:#?}",
        a.head
    );
    assert_eq!(a.constraints.len(), 1);
    assert_eq!(a.constraints[0].rule, "on_corridor[\"along\"]");
    let Relation::Place { landmarks, .. } = &a.constraints[0].relation else {
        panic!("{:#?}", a.constraints[0])
    };
    let corridor = &landmarks[0];
    assert_eq!(words(corridor), ["corridor"]);
    assert_eq!(corridor.head.directions.len(), 1);
    assert_eq!(corridor.head.directions[0].angle, 90.0);
    assert_eq!(at(input, corridor.span), "the north corridor");
}

#[test]
fn relative_clause_attaches_to_the_head() {
    let input = "the room that is next to the kitchen";
    let d = parse(input).destination;
    assert_eq!(words(&d), ["room"]);
    let c = d
        .constraints
        .iter()
        .chain(d.appositions.iter().flat_map(|a| &a.constraints))
        .collect::<Vec<_>>();
    assert_eq!(c.len(), 1, "{d:#?}");
    assert!(
        matches!(c[0].relation, Relation::Proximity { spread, .. } if spread == 0.6),
        "{:#?}",
        c[0]
    );
    assert_eq!(words(landmark(c[0])), ["kitchen"]);
    assert_eq!(at(input, landmark(c[0]).span), "the kitchen");
}

#[test]
fn direction_as_adjective() {
    let d = head!("the north exit" => ["exit"]).destination;
    let dirs: Vec<(&str, f64)> = d
        .head
        .directions
        .iter()
        .map(|x| (x.token.text.as_str(), x.angle))
        .collect();
    assert_eq!(dirs, [("north", 90.0)]);
    let d = head!("the south west area" => ["area"]).destination;
    assert_eq!(
        d.head
            .directions
            .iter()
            .map(|x| x.angle)
            .collect::<Vec<_>>(),
        [225.0]
    );
}

#[test]
fn direction_as_head() {
    let input = "the north of meeting room 202";
    let d = parse(input).destination;
    assert!(
        d.head.words.is_empty(),
        "`north` is not a head word: {:#?}",
        d.head
    );
    assert_eq!(d.constraints.len(), 1);
    match &d.constraints[0].relation {
        Relation::Directional {
            angle,
            mode,
            landmark,
            ..
        } => {
            assert_eq!(*angle, 90.0);
            assert_eq!(*mode, DirMode::Outside);
            assert_eq!(words(landmark), ["meeting", "room", "202"]);
            assert_eq!(at(input, landmark.span), "meeting room 202");
        }
        r => panic!("not directional: {r:?}"),
    }
    assert!(
        d.constraints[0].rule.contains("directions[\"north\"]"),
        "{}",
        d.constraints[0].rule
    );
}

#[test]
fn inside_direction_phrase() {
    let d = parse("the office at the north end of the east hallway").destination;
    assert!(
        matches!(d.constraints[0].relation, Relation::Directional { angle, mode: DirMode::Inside, .. } if angle == 90.0),
        "{:#?}",
        d.constraints
    );
}

#[test]
fn room_numbers_and_names_are_words() {
    head!("room 124" => ["room", "124"]);
    head!("124" => ["124"]);
    head!("area 305" => ["area", "305"]);
    head!("room 100.1" => ["room", "100.1"]);
    head!("go to room 100.1." => ["room", "100.1"]);
    head!("golden gate" => ["golden", "gate"]);
    head!("the golden gate meeting room" => ["golden", "gate", "meeting", "room"]);
}

#[test]
fn size_adjectives() {
    let d = head!("the big storage room" => ["storage", "room"]).destination;
    assert_eq!(
        d.head.sizes.iter().map(|s| s.order).collect::<Vec<_>>(),
        [SizeOrder::Larger]
    );
    let d = head!("the little phone room" => ["phone", "room"]).destination;
    assert_eq!(
        d.head.sizes.iter().map(|s| s.order).collect::<Vec<_>>(),
        [SizeOrder::Smaller]
    );
    let d = head!("the short corridor" => ["corridor"]).destination;
    assert_eq!(
        d.head.sizes.iter().map(|s| s.order).collect::<Vec<_>>(),
        [SizeOrder::Shorter]
    );
}

#[test]
fn between_has_two_landmarks() {
    let input = "the area between yosemite and hardware";
    let d = parse(input).destination;
    assert_eq!(words(&d), ["area"]);
    match &d.constraints[..] {
        [Constraint {
            relation: Relation::Between { first, second },
            rule,
            ..
        }] => {
            assert_eq!(rule, "between[\"between\"]");
            assert_eq!(at(input, first.span), "yosemite");
            assert_eq!(at(input, second.as_ref().unwrap().span), "hardware");
        }
        c => panic!("{c:#?}"),
    }
}

#[test]
fn nested_landmark_keeps_its_own_constraint() {
    let input = "the office between shasta and the phone booth next to hood";
    let d = parse(input).destination;
    assert_eq!(words(&d), ["office"]);
    assert_eq!(d.constraints.len(), 1, "{d:#?}");
    let Relation::Between {
        first,
        second: Some(second),
    } = &d.constraints[0].relation
    else {
        panic!("{d:#?}")
    };
    assert_eq!(words(first), ["shasta"]);
    assert!(first.constraints.is_empty());
    assert_eq!(words(second), ["phone", "booth"]);
    assert_eq!(
        second.constraints.len(),
        1,
        "`next to hood` belongs to the phone booth: {second:#?}"
    );
    assert!(matches!(
        second.constraints[0].relation,
        Relation::Proximity { .. }
    ));
    assert_eq!(at(input, landmark(&second.constraints[0]).span), "hood");
}

#[test]
fn hyphenated_direction_reads_as_two_words() {
    let input = "the north-east office";
    let d = head!(input => ["office"]).destination;
    let dir = &d.head.directions[0];
    assert_eq!(dir.angle, 45.0);
    assert_eq!(dir.token.text, "north east");
    assert_eq!(at(input, dir.token.span), "north-east");
}

#[test]
fn a_hyphenated_compound_is_one_word_though_its_second_word_is_a_relation() {
    // RON `compounds`: "cut-through" is a place, not "the cut" and an unknown "through".
    let input = "the little cut-through between the stairs and the lifts";
    let d = parse(input).destination;
    assert_eq!(d.head.words.len(), 1, "{:?}", d.head.words);
    assert_eq!(at(input, d.head.words[0].span), "cut-through");
    assert!(matches!(
        d.constraints[0].relation,
        Relation::Between { .. }
    ));
    // Written apart, "through" is the relation it always was.
    let d = parse("the shortcut through the middle block").destination;
    assert_eq!(words(&d), ["shortcut"]);
    assert!(matches!(
        d.constraints[0].relation,
        Relation::Unknown { .. }
    ));
    // A pair the rules do not list still splits at its hyphen.
    let mut v = vocabulary();
    v.compounds.clear();
    let g = Grammar::compile(v).unwrap();
    let d = g.parse("the cut-through").unwrap().destination;
    assert_eq!(words(&d), ["cut"]);
}

#[test]
fn curly_apostrophe_spans_point_into_the_original() {
    let input = "go to the men’s room near the kitchen";
    let d = parse(input).destination;
    assert_eq!(words(&d), ["men's", "room"]);
    assert_eq!(at(input, d.head.words[0].span), "men’s");
    assert_eq!(at(input, d.head.span.unwrap()), "the men’s room");
    let c = &d.constraints[0];
    assert_eq!(at(input, c.phrase.span).trim(), "near");
    assert_eq!(at(input, landmark(c).span), "the kitchen");
}

#[test]
fn non_ascii_before_a_phrase_keeps_spans_valid() {
    let input = "«the café» next to the lobby";
    let d = parse(input).destination;
    assert_eq!(at(input, d.head.words[0].span), "café");
    assert_eq!(at(input, landmark(&d.constraints[0]).span), "the lobby");
}

#[test]
fn case_is_ignored_by_vocabulary() {
    let d = parse("The Meeting Room NEAR the North Exit").destination;
    assert_eq!(words(&d), ["meeting", "room"]);
    assert_eq!(d.constraints[0].rule, "proximity[\"near\"]");
    assert_eq!(landmark(&d.constraints[0]).head.directions[0].angle, 90.0);
}

#[test]

fn relation_phrase_span_has_no_surrounding_space() {
    for input in [
        "the meeting room near the north exit",
        "the north of meeting room 202",
        "the area between yosemite and hardware",
    ] {
        for c in &parse(input).destination.constraints {
            let text = at(input, c.phrase.span);
            assert_eq!(
                text,
                text.trim(),
                "{input:?}: relation span {:?}",
                c.phrase.span
            );
        }
    }
}

#[test]
fn counted_direction_keeps_its_count() {
    let g = common::grammar();
    let c = g
        .parse("the phone booth two doors east of the kitchen")
        .unwrap();
    let rel = &c.destination.constraints[0].relation;
    match rel {
        beliefnav_grammar::Relation::Directional { count, angle, .. } => {
            assert_eq!(*count, Some(2));
            assert_eq!(*angle, 0.0);
        }
        other => panic!("expected a counted directional, got {other:?}"),
    }
    assert_eq!(
        c.destination
            .head
            .words
            .iter()
            .map(|w| w.text.as_str())
            .collect::<Vec<_>>(),
        ["phone", "booth"]
    );
}

#[test]
fn a_typo_in_a_relation_word_is_read_as_that_word() {
    let c = parse("the room betwen the lobby and the kitchen");
    assert!(matches!(
        c.destination.constraints[0].relation,
        Relation::Between { .. }
    ));
    assert_eq!(c.corrections.len(), 1);
    let fix = &c.corrections[0];
    assert_eq!(
        (fix.written.as_str(), fix.read_as.as_str()),
        ("betwen", "between")
    );
    assert_eq!(at(&c.input, fix.span), "betwen");
    // A dropped letter in a short word, and a transposition.
    let c = parse("the room nxt to the lobby");
    assert_eq!(c.corrections[0].read_as, "next");
    let c = parse("the room nroth of the lobby");
    assert_eq!(c.corrections[0].read_as, "north");
}

#[test]
fn real_words_are_not_typos_of_short_vocabulary_words() {
    // "booth" is one edit from "both", "rest" from "west": neither is read as them.
    for phrase in [
        "the phone booth",
        "the rest area",
        "the room near the booth",
        // "sit" is "sits" less its last letter: a real word, not a slip.
        "the sit down room",
    ] {
        let c = parse(phrase);
        assert!(c.corrections.is_empty(), "{phrase}: {:?}", c.corrections);
    }
}

#[test]
fn an_unknown_preposition_ends_the_head_and_is_kept_apart() {
    let c = parse("the kitchen with the coffee machine");
    assert_eq!(words(&c.destination), ["kitchen"]);
    match &c.destination.constraints[0].relation {
        Relation::Unknown {
            landmark: Some(l),
            why: Unknown::NoRule,
        } => assert_eq!(words(l), ["coffee", "machine"]),
        r => panic!("{r:?}"),
    }
}

#[test]
fn group_picks_are_noun_phrases_not_directions() {
    let c = parse("the western of the two labs");
    assert!(
        c.destination.constraints.is_empty(),
        "{:?}",
        c.destination.constraints
    );
    assert_eq!(c.destination.head.directions[0].angle, 180.0);
    assert_eq!(c.destination.head.count.as_ref().map(|x| x.1), Some(2));
    let c = parse("the last room from the lobby");
    assert_eq!(c.destination.head.ordinal.as_ref().map(|x| x.1), Some(-1));
    assert!(matches!(
        c.destination.constraints[0].relation,
        Relation::Order { .. }
    ));
}

#[test]
fn a_picking_direction_picks_from_a_group_with_no_count() {
    // RON `direction_picks`: "the northernmost of the corridors" is the northernmost corridor;
    // a direction that is no pick stays a side of its landmark ("the north of the building").
    let c = parse("the northernmost of the east-west corridors");
    assert!(c.destination.constraints.is_empty(), "{:?}", c.destination);
    assert_eq!(c.destination.head.directions[0].angle, 90.0);
    assert_eq!(words(&c.destination), ["corridor"]);
    assert_eq!(c.destination.head.orientations[0].angle, 0.0);
    for phrase in ["the north of the building", "north of the kitchen"] {
        let c = parse(phrase);
        assert!(
            matches!(
                c.destination.constraints[..],
                [Constraint {
                    relation: Relation::Directional { angle: 90.0, .. },
                    ..
                }]
            ),
            "{phrase}: {:?}",
            c.destination
        );
    }
}

#[test]
fn the_way_a_head_runs_is_its_orientation_and_what_it_runs_past_a_relation() {
    // RON `runs`: "the corridor that runs north-south" is "the north-south corridor".
    let c = parse("the corridor that runs north-south");
    assert!(c.destination.constraints.is_empty(), "{:?}", c.destination);
    assert_eq!(c.destination.head.orientations[0].angle, 90.0);
    // A direction gives its axis: running east is running east-west.
    let c = parse("the corridor running west past the pantry and the print room");
    assert_eq!(c.destination.head.orientations[0].angle, 0.0);
    match &c.destination.constraints[..] {
        [k] => match &k.relation {
            Relation::Place { landmarks, .. } => {
                assert_eq!(words(&landmarks[0]), ["pantry"]);
                assert_eq!(words(&landmarks[1]), ["print", "room"]);
            }
            r => panic!("{r:?}"),
        },
        ks => panic!("{ks:?}"),
    }
    // "going east" stays the way the robot walks, and "runs north of X" no way of running.
    let c = parse("the first office on the south corridor going east");
    assert!(
        c.destination.head.orientations.is_empty(),
        "{:?}",
        c.destination
    );
    let c = parse("the corridor that runs north of the kitchen");
    assert!(
        c.destination.head.orientations.is_empty(),
        "{:?}",
        c.destination
    );
}

#[test]
fn the_places_a_corridor_joins_are_its_landmarks_but_a_connecting_passage_is_a_name() {
    let c = parse("the passage connecting the west corridor to the west exit by the lifts");
    match &c.destination.constraints[..] {
        // The relation after the places joined is the head's.
        [k, by] => {
            match &k.relation {
                Relation::Place { landmarks, .. } => {
                    assert_eq!(words(&landmarks[0]), ["corridor"]);
                    assert_eq!(words(&landmarks[1]), ["exit"]);
                }
                r => panic!("{r:?}"),
            }
            assert_eq!(by.phrase.text, "by");
        }
        ks => panic!("{ks:?}"),
    }
    let c = parse("the small connecting passage");
    assert_eq!(words(&c.destination), ["connecting", "passage"]);
    assert!(c.destination.constraints.is_empty());
}

#[test]
fn after_a_head_word_a_direction_of_a_counted_group_is_a_relation_to_it() {
    // The group pick reads before the first head word only: after one, "north of the two
    // phone booths" places the head relative to the pair.
    let c = parse("the storeroom just north of the two little phone booths");
    assert_eq!(words(&c.destination), ["storeroom"]);
    match &c.destination.constraints[..] {
        [k] => match &k.relation {
            Relation::Directional {
                angle, landmark, ..
            } => {
                assert_eq!(*angle, 90.0);
                assert_eq!(words(landmark), ["phone", "booths"]);
                assert_eq!(landmark.head.count.as_ref().map(|x| x.1), Some(2));
            }
            r => panic!("{r:?}"),
        },
        ks => panic!("{ks:?}"),
    }
    let c = parse("the northern of the two offices next to the kitchen");
    assert_eq!(c.destination.head.directions[0].angle, 90.0);
    assert_eq!(c.destination.head.count.as_ref().map(|x| x.1), Some(2));
}

#[test]
fn a_particle_left_at_the_end_is_kept_apart() {
    // "check in": no place follows the "in", so it is an unknown relation, not a parse error.
    let c = parse("the welcome area where visitors check in");
    fn particle(d: &Description) -> bool {
        d.constraints.iter().any(|k| {
            matches!(k.relation, Relation::Unknown { landmark: None, .. })
                || k.relation.landmarks().into_iter().any(particle)
        }) || d.appositions.iter().any(particle)
    }
    assert!(particle(&c.destination), "{:#?}", c.destination);
    // A relation that needs a place and has none is kept too, as a relation with no place.
    let c = parse("the kitchen next to");
    assert!(matches!(
        c.destination.constraints[..],
        [Constraint {
            relation: Relation::Unknown {
                landmark: None,
                why: Unknown::NoPlace
            },
            ..
        }]
    ));
}

#[test]
fn a_wish_with_a_particle_opens_the_command() {
    // "i'd like you at X": politeness, then a particle, then the place.
    let c = parse("I'd like you at the kitchen");
    assert_eq!(
        c.opener.as_ref().map(|o| o.text.as_str()),
        Some("i'd like you at")
    );
    assert_eq!(words(&c.destination), ["kitchen"]);
    let c = parse("we need you in the lab near the lobby");
    assert_eq!(
        c.opener.as_ref().map(|o| o.text.as_str()),
        Some("we need you in")
    );
    assert_eq!(words(&c.destination), ["lab"]);
    assert_eq!(words(landmark(&c.destination.constraints[0])), ["lobby"]);
    // The longer phrase still wins where a verb follows.
    let c = parse("I'd like you to go to the kitchen");
    assert_eq!(
        c.opener.as_ref().map(|o| o.text.as_str()),
        Some("i'd like you to go to")
    );
}

/// The relation's phrase and the landmark words of each of `d`'s constraints.
fn relations_of<'a>(input: &'a str, d: &'a Description) -> Vec<(&'a str, Vec<&'a str>)> {
    d.constraints
        .iter()
        .map(|c| (at(input, c.phrase.span).trim(), words(landmark(c))))
        .collect()
}

#[test]
fn a_bare_name_after_and_is_a_second_landmark_of_the_relation() {
    for (input, phrase) in [
        ("the hallway outside 1050 and 1049", "outside"),
        (
            "the larger room just above the little pair 1086 and 1087",
            "above",
        ),
        ("the corridor next to 1086 and 1087", "next to"),
        ("the printer near the kitchen and the lobby", "near"),
    ] {
        let d = parse(input).destination;
        assert!(d.appositions.is_empty(), "{input:?}: {d:#?}");
        let rel = relations_of(input, &d);
        assert_eq!(rel.len(), 2, "{input:?}: {rel:?}");
        assert!(rel.iter().all(|(p, _)| *p == phrase), "{input:?}: {rel:?}");
        assert_eq!(d.span.end, input.len(), "{input:?}");
        assert_eq!(
            at(input, d.constraints[1].span),
            input.rsplit(" and ").next().unwrap()
        );
    }
    // Three of them, and the deepest relation that ends before the "and": "next to the
    // kitchen, which is above 1086 and above 1087".
    let input = "the room next to the kitchen above 1086 and 1087 and 1088";
    let d = parse(input).destination;
    assert_eq!(d.constraints.len(), 1, "{d:#?}");
    let kitchen = landmark(&d.constraints[0]);
    let rel = relations_of(input, kitchen);
    assert_eq!(
        rel,
        [
            ("above", vec!["1086"]),
            ("above", vec!["1087"]),
            ("above", vec!["1088"])
        ]
    );
    assert_eq!(at(input, d.constraints[0].span), &input[9..]);
}

#[test]
fn what_is_more_than_a_name_after_and_stays_the_same_place() {
    for input in [
        // a clause, a pick, a relation of its own, and no relation before it
        "the room near the kitchen, and the one with a window",
        "the room near the kitchen and the second one",
        "the room near the kitchen and next to the lobby",
        "the kitchen and the lobby",
        // "in" two rooms at once is no place; "between" has its own "and"
        "the printer in the kitchen and the lobby",
    ] {
        let d = parse(input).destination;
        let landmarks = d.constraints.len();
        assert!(
            landmarks <= 1 && (!d.appositions.is_empty() || input.contains(" and next")),
            "{input:?}: {d:#?}"
        );
    }
    let input = "the room between 1086 and 1087";
    let d = parse(input).destination;
    assert!(matches!(&d.constraints[..], [c] if matches!(c.relation, Relation::Between { .. })));
}

#[test]
fn on_top_of_is_above() {
    let input = "the room that sits right on top of restroom 1006";
    let d = parse(input).destination;
    let c = d
        .constraints
        .iter()
        .chain(d.appositions.iter().flat_map(|a| &a.constraints))
        .next()
        .expect("a relation");
    assert_eq!(c.rule, "vertical_prepositions[\"on top of\"]", "{c:#?}");
    assert_eq!(words(landmark(c)), ["restroom", "1006"]);
}

#[test]
fn what_a_person_says_around_the_place_is_no_place() {
    // Hesitations before the verb, what is carried up to a particle or to a place that takes
    // none, and what to do once there: none of it is a place word.
    for (input, opener, place) in [
        ("uh, go to the kitchen", "uh, go to", "the kitchen"),
        (
            "okay so just head to the kitchen",
            "okay so just head to",
            "the kitchen",
        ),
        (
            "drop the boxes in the kitchen",
            "drop the boxes in",
            "the kitchen",
        ),
        (
            "take the letters 2 m past the kitchen",
            "take the letters",
            "2 m past the kitchen",
        ),
        (
            "bring the cart halfway between the kitchen and the lobby",
            "bring the cart",
            "halfway between the kitchen and the lobby",
        ),
    ] {
        let c = parse(input);
        let o = c.opener.as_ref().map(|o| at(input, o.span)).unwrap_or("");
        assert_eq!(o, opener, "{input:?}: {c:#?}");
        assert_eq!(at(input, c.destination.span).trim(), place, "{input:?}");
    }
    for input in [
        "go to the kitchen and wait there",
        "go to the kitchen and wait",
        "go to the kitchen and stop, thanks",
        // what to do with what is carried, at the very end, is no place either
        "the kitchen - leave the box there",
        "the kitchen, and drop the parcels off",
        "put it in the kitchen",
    ] {
        let c = parse(input);
        assert_eq!(words(&c.destination), ["kitchen"], "{input:?}: {c:#?}");
        assert!(c.destination.appositions.is_empty(), "{input:?}");
        assert!(c.unread.is_none(), "{input:?}: {:?}", c.unread);
    }
    // ...but where it is left is a place: the relation is kept, not dropped with the cargo.
    let c = parse("the kitchen, and leave the box outside the door");
    assert!(
        !c.destination.appositions.is_empty() || !c.destination.constraints.is_empty(),
        "{c:#?}"
    );
}

#[test]
fn a_part_that_only_says_how_to_count_orders_the_part_that_counts() {
    let c = common::parse("counting from the west end, the second office on the south side");
    let d = &c.destination;
    assert!(d.head.ordinal.is_some(), "{d:?}");
    assert!(d.appositions.is_empty(), "{:?}", d.appositions);
    let kinds: Vec<&str> = d.constraints.iter().map(|c| c.relation.name()).collect();
    assert!(kinds.contains(&"order"), "{kinds:?}");
    // With nothing that counts, it stays a part of its own.
    let c = common::parse("counting from the west end, the office on the south side");
    assert_eq!(c.destination.appositions.len(), 1, "{:?}", c.destination);
}

#[test]
fn a_demonstrative_opens_a_landmark_and_that_after_a_head_opens_a_clause() {
    // "of that lonely little classroom": the landmark of the relation, "that" its article.
    let input = "the stairs to the west of that lonely little classroom";
    let c = parse(input);
    let [west] = &c.destination.constraints[..] else {
        panic!("{:?}", c.destination.constraints)
    };
    assert!(matches!(west.relation, Relation::Directional { angle, .. } if angle == 180.0));
    let room = landmark(west);
    assert_eq!(words(room), ["classroom"]);
    assert_eq!(
        at(input, room.head.span.unwrap()),
        "that lonely little classroom"
    );
    head!("go to those stairs" => ["stairs"]);
    // After a head word "that" still opens a clause about it.
    let c = parse("the room that faces the lobby");
    assert_eq!(words(&c.destination), ["room"]);
    assert_eq!(c.destination.appositions.len(), 1, "{:?}", c.destination);
}

#[test]
fn a_wish_for_the_place_opens_a_command() {
    // "i need the quiet hall", "i need to get to the lab": what the person wants is the place.
    for (input, opener, head) in [
        ("i need the quiet hall", "i need", vec!["quiet", "hall"]),
        ("I need to get to the lab", "I need to get to", vec!["lab"]),
        (
            "i'm looking for the kitchen",
            "i'm looking for",
            vec!["kitchen"],
        ),
        // The longer wish with a person still wins.
        (
            "i need you at the kitchen",
            "i need you at",
            vec!["kitchen"],
        ),
    ] {
        let c = parse(input);
        assert_eq!(
            at(input, c.opener.expect("an opener").span),
            opener,
            "{input}"
        );
        assert_eq!(words(&c.destination), head, "{input}");
    }
}
