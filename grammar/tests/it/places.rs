//! The relations of `Relation::Place` (engine/src/relations/): each phrase of the RON class
//! becomes its relation with its landmarks, and the words around it keep their old readings.

use crate::common;
use beliefnav_grammar::{PlaceRelation, Relation};
use common::*;

fn place(input: &str) -> (PlaceRelation, Vec<Vec<String>>, String) {
    let c = parse(input);
    let k = &c.destination.constraints[0];
    match &k.relation {
        Relation::Place {
            relation,
            landmarks,
        } => (
            *relation,
            landmarks
                .iter()
                .map(|l| words(l).iter().map(|w| w.to_string()).collect())
                .collect(),
            k.rule.clone(),
        ),
        r => panic!("{input:?}: not a place relation: {r:?}"),
    }
}

#[test]
fn landmark_frame_phrases_take_the_facing_hint_with_them() {
    let (rel, lms, rule) = place("the room left of the printer as you face it");
    assert_eq!(rel, PlaceRelation::LandmarkFrame { angle: 270.0 });
    assert_eq!(lms, vec![vec!["printer".to_string()]]);
    assert_eq!(
        rule,
        "landmark_frame[\"left of\"] + facing_hints[\"as you face it\"]"
    );
    // "right" is a tightener elsewhere ("right next to"), and a side here.
    let (rel, _, _) = place("the office right of the kitchen");
    assert_eq!(rel, PlaceRelation::LandmarkFrame { angle: 90.0 });
    let (rel, _, _) = place("the desk in front of the lobby");
    assert_eq!(rel, PlaceRelation::LandmarkFrame { angle: 0.0 });
    let c = parse("the room right next to the kitchen");
    assert!(
        matches!(
            c.destination.constraints[0].relation,
            Relation::Proximity { .. }
        ),
        "{:#?}",
        c.destination.constraints
    );
    // The robot's own frame is still read first.
    let c = parse("the door in front of you");
    assert!(matches!(
        c.destination.constraints[0].relation,
        Relation::Egocentric { angle, .. } if angle == 0.0
    ));
    // A hint with no landmark frame before it stays a relation the rules do not know.
    let c = parse("the room on the north side as you face it");
    assert!(
        c.destination
            .constraints
            .iter()
            .any(|k| matches!(k.relation, Relation::Unknown { .. })),
        "{:#?}",
        c.destination.constraints
    );
}

#[test]
fn above_and_below_carry_their_floor_step_and_plan_direction() {
    let (rel, lms, rule) = place("the restroom above the lobby");
    assert_eq!(
        rel,
        PlaceRelation::Vertical {
            step: 1,
            angle: 90.0
        }
    );
    assert_eq!(lms, vec![vec!["lobby".to_string()]]);
    assert_eq!(rule, "vertical_prepositions[\"above\"]");
    let (rel, _, _) = place("the room directly below the kitchen");
    assert_eq!(
        rel,
        PlaceRelation::Vertical {
            step: -1,
            angle: 270.0
        }
    );
}

#[test]
fn depth_adjectives_belong_to_the_noun_phrase() {
    let c = parse("the inner of the two stairs");
    let h = &c.destination.head;
    assert_eq!(h.depths.len(), 1, "{h:#?}");
    assert_eq!(h.depths[0].1, beliefnav_grammar::DepthOrder::Inner);
    assert_eq!(h.count.as_ref().map(|c| c.1), Some(2));
    assert_eq!(words(&c.destination), vec!["stairs"]);
    let c = parse("the outermost office");
    assert_eq!(
        c.destination.head.depths[0].1,
        beliefnav_grammar::DepthOrder::Outer
    );
}

#[test]
fn walls_thresholds_and_corridors_that_run_past() {
    let (rel, lms, rule) = place("the office along the south wall");
    assert_eq!(rel, PlaceRelation::Wall { angle: Some(270.0) });
    assert!(lms.is_empty());
    assert_eq!(rule, "walls[\"along wall\"]");
    let (rel, lms, _) = place("the door on the outside wall of the west wing");
    assert_eq!(rel, PlaceRelation::Wall { angle: None });
    assert_eq!(lms, vec![vec!["wing".to_string()]]);
    // A plain wall with a landmark is a side of that landmark, as before.
    let c = parse("the room on the north wall of the hallway");
    assert!(
        matches!(
            c.destination.constraints[0].relation,
            Relation::Directional { .. }
        ),
        "{:#?}",
        c.destination.constraints
    );
    let (rel, lms, rule) = place("wait right outside the kitchen");
    assert_eq!(rel, PlaceRelation::Outside);
    assert_eq!(lms, vec![vec!["kitchen".to_string()]]);
    assert_eq!(rule, "outside[\"outside\"]");
    let c = parse("the hallway that runs past the kitchen and the lobby");
    let d = &c.destination;
    let Relation::Place {
        relation: PlaceRelation::Passes,
        landmarks,
    } = &d.constraints[0].relation
    else {
        panic!("{:#?}", d.constraints);
    };
    let words: Vec<Vec<&str>> = landmarks.iter().map(words).collect();
    assert_eq!(words, vec![vec!["kitchen"], vec!["lobby"]]);
}

#[test]
fn wait_opens_a_command() {
    let c = parse("Wait for me in the lobby");
    assert_eq!(
        c.opener.as_ref().map(|o| o.text.as_str()),
        Some("wait for me in")
    );
    assert_eq!(words(&c.destination), vec!["lobby"]);
}

#[test]
fn across_names_the_corridor_crossed_before_from() {
    let c = parse("the room across the main corridor from the kitchen");
    let k = &c.destination.constraints[0];
    match &k.relation {
        Relation::Across { landmark, crossed } => {
            assert_eq!(words(landmark), ["kitchen"]);
            let crossed = crossed.as_deref().expect("a corridor crossed");
            let input = "the room across the main corridor from the kitchen";
            assert_eq!(
                &input[crossed.span.start..crossed.span.end],
                "the main corridor"
            );
        }
        r => panic!("not across: {r:?}"),
    }
    assert_eq!(k.rule, "across[\"across\"] + across_links[\"from\"]");
    // The fixed phrases keep one landmark.
    for q in [
        "the room across the hall from the kitchen",
        "the room across from the kitchen",
        "the room across the kitchen",
    ] {
        match &parse(q).destination.constraints[0].relation {
            Relation::Across { landmark, crossed } => {
                assert!(crossed.is_none(), "{q}");
                assert_eq!(words(landmark), ["kitchen"], "{q}");
            }
            r => panic!("{q}: not across: {r:?}"),
        }
    }
}

#[test]
fn middles_take_a_landmark_or_stand_alone() {
    let (rel, lms, rule) = place("the phone room in the middle of the corridor");
    assert_eq!(rel, PlaceRelation::Middle);
    assert_eq!(lms, vec![vec!["corridor".to_string()]]);
    assert_eq!(rule, "middles[\"in the middle of\"]");
    let (rel, lms, rule) = place("the corridor in the middle");
    assert_eq!(rel, PlaceRelation::Middle);
    assert!(lms.is_empty());
    assert_eq!(rule, "middles_alone[\"in the middle\"]");
    let (_, lms, _) = place("the office halfway down the hallway");
    assert_eq!(lms, vec![vec!["hallway".to_string()]]);
    // "the middle of the three offices" picks one of a group: no relation.
    let c = parse("the middle of the three offices");
    assert!(
        c.destination.constraints.is_empty(),
        "{:#?}",
        c.destination.constraints
    );
    assert_eq!(c.destination.head.ordinal.as_ref().map(|o| o.1), Some(0));
}

#[test]
fn farthest_first_in_a_noun_phrase_is_from_the_robot() {
    let c = parse("the farthest meeting room");
    assert!(c.destination.head.nearest.is_some());
    assert!(c.destination.head.farthest);
    assert!(c.destination.constraints.is_empty());
    let c = parse("the nearest meeting room");
    assert!(!c.destination.head.farthest);
    // With a landmark it stays the superlative relation.
    let c = parse("the room farthest from the lobby");
    assert!(matches!(
        c.destination.constraints[0].relation,
        Relation::Superlative { .. }
    ));
}

#[test]
fn on_a_place_comes_after_every_reading_of_on() {
    let (rel, lms, rule) = place("the office on the north corridor");
    assert_eq!(rel, PlaceRelation::On);
    assert_eq!(lms, vec![vec!["corridor".to_string()]]);
    assert_eq!(rule, "on_corridor[\"on\"]");
    // a side, a side and then a relation, the robot's side, a floor, a depth phrase
    for q in [
        "the meeting room on the north side",
        "the meeting room on the south side west of the lobby",
        "the room on your left",
        "the kitchen on the second floor",
    ] {
        let c = parse(q);
        assert!(
            !c.destination.constraints.iter().any(|k| matches!(
                k.relation,
                Relation::Place {
                    relation: PlaceRelation::On,
                    ..
                }
            )),
            "{q}: {:#?}",
            c.destination.constraints
        );
    }
    let c = parse("the room on the corner");
    assert!(c.destination.constraints.is_empty());
    assert_eq!(c.destination.head.depths.len(), 1);
}

#[test]
fn but_excludes_unless_a_negation_follows() {
    let c = parse("any meeting room but yosemite");
    match &c.destination.constraints[0].relation {
        Relation::Exclusion { landmark } => assert_eq!(words(landmark), ["yosemite"]),
        r => panic!("not an exclusion: {r:?}"),
    }
    assert_eq!(c.destination.constraints[0].rule, "negations[\"but\"]");
    // "but not yosemite": the link "but", then the exclusion "not yosemite" of the whole place.
    let c = parse("the meeting room but not yosemite");
    assert!(c.destination.constraints.is_empty(), "{:#?}", c.destination);
    let a = &c.destination.appositions[0];
    assert_eq!(a.constraints[0].rule, "negations[\"not\"]");
}

/// The distance and direction of an offset ("three metres east of X"), or `None`.
fn offset(c: &beliefnav_grammar::Command) -> Option<(f64, f64)> {
    c.destination
        .constraints
        .iter()
        .find_map(|k| match k.relation {
            beliefnav_grammar::Relation::Offset { metres, angle, .. } => Some((metres, angle)),
            _ => None,
        })
}

#[test]
fn a_distance_before_a_direction_is_an_offset_in_metres() {
    for (input, want) in [
        ("three metres east of the kitchen", (3.0, 0.0)),
        ("1.5 m north of 212", (1.5, 90.0)),
        ("half a metre south of the printer", (0.5, 270.0)),
        ("10 ft west of the lobby", (3.048, 180.0)),
        ("go to the spot 2 meters north of the kitchen", (2.0, 90.0)),
        // A number written against its unit is the number and the unit.
        ("wait 3m north of the main entrance", (3.0, 90.0)),
        ("stop 1.5m east of the kitchen", (1.5, 0.0)),
        ("10ft west of the lobby", (3.048, 180.0)),
        // An amount after the unit adds to the one before it.
        ("a metre and a half east of stairs TR05", (1.5, 0.0)),
        ("two metres and a half north of the kitchen", (2.5, 90.0)),
    ] {
        let c = parse(input);
        let got = offset(&c).unwrap_or_else(|| panic!("{input:?}: no offset: {c:#?}"));
        assert!(
            (got.0 - want.0).abs() < 1e-9 && got.1 == want.1,
            "{input:?}: {got:?}"
        );
    }
    // The head keeps its own words; the distance is not one of them.
    let c = parse("the printer 2 meters north of the kitchen");
    assert_eq!(words(&c.destination), ["printer"]);
    // A count before a direction stays a counted step.
    let c = parse("two doors east of the kitchen");
    assert!(offset(&c).is_none(), "{c:#?}");
    // A glued unit keeps the spans of what was typed: the head after it starts where typed.
    let input = "wait 3m north of the kitchen";
    let c = parse(input);
    let head = &landmark_of_offset(&c).head.words[0];
    assert_eq!(&input[head.span.start..head.span.end], "kitchen");
    // A number followed by letters that are no unit stays one word (an id such as "2b").
    let c = parse("room 2b");
    assert_eq!(words(&c.destination), ["room", "2b"]);
}

fn landmark_of_offset(c: &beliefnav_grammar::Command) -> &beliefnav_grammar::Description {
    c.destination
        .constraints
        .iter()
        .find_map(|k| match &k.relation {
            beliefnav_grammar::Relation::Offset { landmark, .. } => Some(&**landmark),
            _ => None,
        })
        .expect("an offset")
}

#[test]
fn a_distance_before_a_side_of_the_robot_or_of_a_landmark_is_a_point_too() {
    let c = parse("two metres to your left");
    match c.destination.constraints[0].relation {
        Relation::Egocentric { angle, metres } => assert_eq!((angle, metres), (90.0, Some(2.0))),
        ref r => panic!("{r:?}"),
    }
    let c = parse("a metre in front of the printer");
    match c.destination.constraints[0].relation {
        Relation::Offset { metres, framed, .. } => assert_eq!((metres, framed), (1.0, true)),
        ref r => panic!("{r:?}"),
    }
    // Without a distance they stay sides.
    let c = parse("the room on your left");
    assert!(matches!(
        c.destination.constraints[0].relation,
        Relation::Egocentric { metres: None, .. }
    ));
}

#[test]
fn an_approximation_word_makes_a_distance_vague() {
    let spread = |input: &str| match parse(input).destination.constraints[0].relation {
        Relation::Offset { spread, .. } => spread,
        ref r => panic!("{input:?}: {r:?}"),
    };
    assert_eq!(spread("about three metres east of the kitchen"), 0.25);
    assert_eq!(spread("roughly 2 m north of 212"), 0.25);
    assert_eq!(spread("three metres east of the kitchen"), 0.0);
}

#[test]
fn a_distance_past_a_landmark_along_a_way_is_a_point_on_the_way() {
    let (rel, lms, rule) = place("three metres past the kitchen along the north corridor");
    assert_eq!(
        rel,
        PlaceRelation::Past {
            metres: Some(3.0),
            spread: 0.0
        }
    );
    assert_eq!(lms, vec![vec!["kitchen"], vec!["corridor"]]);
    assert_eq!(
        rule,
        "amounts[\"three\"] + units[\"metres\"] + beyond[\"past\"] + past_ways[\"along\"]"
    );
    // "down" ends the landmark only here: it is no relation of its own.
    let (_, lms, _) = place("2 metres past the lobby down the hallway");
    assert_eq!(lms, vec![vec!["lobby"], vec!["hallway"]]);
    let c = parse("the room down the hall");
    assert_eq!(words(&c.destination), ["room", "down", "hall"]);
    // With no way named, the corridor is found on the map; a vague distance keeps its spread.
    let (rel, lms, _) = place("about a few metres past the kitchen");
    assert_eq!(
        rel,
        PlaceRelation::Past {
            metres: Some(3.0),
            spread: 0.25
        }
    );
    assert_eq!(lms.len(), 1);
    // No distance: a way must be named ("just past X" alone is the area beyond X).
    let (rel, lms, _) = place("just past the kitchen down the hallway");
    assert_eq!(
        rel,
        PlaceRelation::Past {
            metres: None,
            spread: 0.0
        }
    );
    assert_eq!(lms.len(), 2);
    assert!(matches!(
        parse("just past elbert").destination.constraints[0].relation,
        Relation::Proximity { beyond: true, .. }
    ));
}

#[test]
fn a_middle_phrase_may_begin_with_an_ordinal_word() {
    let (rel, lms, _) = place("middle of the west wing");
    assert_eq!(rel, PlaceRelation::Middle);
    assert_eq!(lms, vec![vec!["wing"]]);
    // "the middle of the three offices" is still the middle one of a group.
    let c = parse("the middle of the three offices");
    assert_eq!(c.destination.head.ordinal.as_ref().map(|o| o.1), Some(0));
}
