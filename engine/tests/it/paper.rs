//! The paper's example phrases on the demo office (maps/office.ron), plus the behaviours the
//! paper's update rules imply: goal points inside their areas, proper distributions, "near X"
//! excluding X, product of constraints, relative clauses, size adjectives, ambiguity, no match.

use std::sync::OnceLock;

use beliefnav_engine::map::geometry::P2;
use beliefnav_engine::map::Map;
use beliefnav_engine::result::{Grounding, Status, StepKind};
use beliefnav_engine::Engine;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn engine() -> &'static Engine {
    static E: OnceLock<Engine> = OnceLock::new();
    E.get_or_init(|| {
        let rules = crate::common::rules();
        let map = Map::load(format!("{ROOT}/maps/office.ron").as_ref(), &rules.file.map)
            .expect("office map loads");
        Engine::new(map, rules)
    })
}

fn ground(phrase: &str) -> Grounding {
    engine()
        .ground(phrase)
        .unwrap_or_else(|e| panic!("{phrase:?} does not parse: {e:?}"))
}

fn top1(g: &Grounding) -> &str {
    g.goal.as_ref().map(|g| g.id.as_str()).unwrap_or("<none>")
}

fn summary(g: &Grounding) -> String {
    let top: Vec<String> = g
        .top
        .iter()
        .map(|r| format!("{} {:.3}", r.id, r.p))
        .collect();
    format!(
        "status {:?}, top [{}], unmatched {:?}",
        g.status,
        top.join(", "),
        g.unmatched
    )
}

/// `ground!(test_name: "phrase" => "area id")`: the phrase's top-1 area is that id.
macro_rules! ground {
    ($name:ident: $phrase:expr => $id:expr) => {
        #[test]
        fn $name() {
            let g = ground($phrase);
            assert_eq!(top1(&g), $id, "{:?}: {}", $phrase, summary(&g));
        }
    };
}

// ── the paper's phrases (Sec. I, III, IV) ───────────────────────────────────────────────────
ground!(paper_room_124: "go to room 124" => "124");
ground!(paper_meeting_room_near_north_exit: "the meeting room near the north exit" => "124");
ground!(paper_printer_west_of_golden_gate: "the printer to the west of the golden gate meeting room" => "p-1");
ground!(paper_north_phone_room_near_entertainment: "go to the north phone room near the entertainment area" => "252");
ground!(paper_area_between_yosemite_and_hardware: "the area between yosemite and hardware" => "305");
ground!(paper_meeting_room_north_of_entertainment: "the meeting room to the north of the entertainment area" => "221");
ground!(paper_north_of_meeting_room_202: "the north of meeting room 202" => "307");
ground!(paper_south_west_area: "the south west area" => "310");
ground!(paper_area_305: "go to area 305" => "305");
// Sec. V (hardware): the same target, precisely and implicitly, as typed.
ground!(paper_hardware_precise: "Go to the area 305" => "305");
ground!(paper_hardware_between: "Go to the area between Yosemite and hardware" => "305");
ground!(paper_sentence_punctuation: "Go to the meeting room near the north exit." => "124");

// ── more one-liners whose answer follows from the map's geometry ────────────────────────────
ground!(bare_number: "124" => "124");
ground!(name_only: "yosemite" => "124");
ground!(hyphenated_direction: "the south-west area" => "310");
ground!(relative_clause_next_to_north_exit: "the meeting room that is next to the north exit" => "124");
ground!(relative_clause_which_is_right_next_to_lobby: "the meeting room which is right next to the lobby" => "404");
ground!(biggest_office: "the biggest office" => "130");
ground!(smallest_office: "the smallest office" => "207");
ground!(big_storage: "the big storage room" => "402");
ground!(little_storage: "the little storage room" => "249");
ground!(typo_in_name: "go to yosemitte" => "124");
ground!(alias: "the break room" => "kitchen");
ground!(curly_apostrophe: "the men’s room" => "wc-m");
ground!(opener_and_trailing_please: "could you please head over to the kitchen, please" => "kitchen");

#[test]
fn precise_phrases_are_confident() {
    for phrase in [
        "go to room 124",
        "go to area 305",
        "the meeting room near the north exit",
    ] {
        let g = ground(phrase);
        assert_eq!(g.status, Status::Ok, "{phrase:?}: {}", summary(&g));
        assert!(g.question.is_none(), "{phrase:?} asks {:?}", g.question);
    }
}

#[test]
fn area_305_does_not_match_other_numbers() {
    let g = ground("area 305");
    assert_eq!(top1(&g), "305", "{}", summary(&g));
    for r in &g.top[1..] {
        assert!(
            r.p < 0.01,
            "{} gets p={} from `area 305`: {}",
            r.id,
            r.p,
            summary(&g)
        );
    }
    let g = ground("area 304");
    assert_eq!(top1(&g), "304", "{}", summary(&g));
}

#[test]
fn unknown_number_matches_no_similar_number() {
    // Ids only match exactly: "room 125" is not 124 (nor 128).
    let g = ground("room 125");
    assert!(g.unmatched.iter().any(|w| w == "125"), "{}", summary(&g));
    assert_ne!(g.status, Status::Ok, "{}", summary(&g));
}

const PHRASES: &[&str] = &[
    "go to room 124",
    "the meeting room near the north exit",
    "the printer to the west of the golden gate meeting room",
    "go to the north phone room near the entertainment area",
    "the area between yosemite and hardware",
    "the meeting room to the north of the entertainment area",
    "the north of meeting room 202",
    "the south west area",
    "go to area 305",
    "near the kitchen",
    "the meeting room",
    "the phone room north of the library and east of the lobby",
];

#[test]
fn goal_point_lies_inside_the_goal_area() {
    let e = engine();
    for phrase in PHRASES {
        let g = ground(phrase);
        let goal = g
            .goal
            .as_ref()
            .unwrap_or_else(|| panic!("{phrase:?} has no goal"));
        let i = e.map.index_of(&goal.id).expect("goal id is on the map");
        let p = P2::new(goal.point[0], goal.point[1]);
        assert!(
            e.map.contains(i, &p),
            "{phrase:?}: goal point {p:?} is outside {}",
            goal.id
        );
    }
}

#[test]
fn every_area_goal_point_is_inside_its_area() {
    let m = &engine().map;
    for (i, a) in m.areas.iter().enumerate() {
        assert!(
            m.contains(i, &a.goal),
            "area {} has its goal point {:?} outside",
            a.id,
            a.goal
        );
    }
}

#[test]
fn probabilities_are_finite_sorted_and_sum_to_at_most_one() {
    for phrase in PHRASES {
        let g = ground(phrase);
        let sum: f64 = g.top.iter().map(|r| r.p).sum();
        assert!(sum <= 1.0 + 1e-6, "{phrase:?}: top sums to {sum}");
        for r in &g.top {
            assert!(
                r.p.is_finite() && r.p >= 0.0,
                "{phrase:?}: {} has p={}",
                r.id,
                r.p
            );
        }
        assert!(
            g.top.windows(2).all(|w| w[0].p >= w[1].p),
            "{phrase:?}: top not sorted: {}",
            summary(&g)
        );
        assert!(
            g.margin.is_finite() && g.margin >= 0.0,
            "{phrase:?}: margin {}",
            g.margin
        );
        let goal = g.goal.as_ref().expect("goal");
        assert_eq!(goal.id, g.top[0].id);
        assert!((goal.p - g.top[0].p).abs() < 1e-9);
        for t in &g.trace {
            let s: f64 = t.top.iter().map(|r| r.p).sum();
            assert!(
                s <= 1.0 + 1e-6 && t.top.iter().all(|r| r.p.is_finite()),
                "{phrase:?}: trace step {} sums to {s}",
                t.step
            );
        }
    }
}

#[test]
fn near_a_landmark_never_returns_the_landmark() {
    for (phrase, landmark) in [
        ("near the kitchen", "kitchen"),
        ("the room next to the lobby", "lobby"),
        ("the area near the north exit", "exit-n"),
    ] {
        let g = ground(phrase);
        assert!(g.goal.is_some(), "{phrase:?}: {}", summary(&g));
        assert!(
            g.top.iter().all(|r| r.id != landmark),
            "{phrase:?} returns its own landmark: {}",
            summary(&g)
        );
        assert!(
            g.chain.iter().any(|c| c.kind == StepKind::Proximity),
            "{phrase:?} has no proximity step"
        );
    }
}

#[test]
fn nothing_matchable_is_no_match_with_the_words_listed() {
    let g = ground("the flux capacitor");
    assert_eq!(g.status, Status::NoMatch, "{}", summary(&g));
    assert!(g.goal.is_none() && g.top.is_empty(), "{}", summary(&g));
    for w in ["flux", "capacitor"] {
        assert!(
            g.unmatched.iter().any(|u| u == w),
            "`{w}` not listed as unmatched: {:?}",
            g.unmatched
        );
        assert!(
            g.question.as_deref().unwrap_or("").contains(w),
            "question {:?} does not name `{w}`",
            g.question
        );
    }
}

#[test]
fn constraints_combine_as_a_product() {
    // North of the library alone is phone room 210 (it sits on the library's north wall); east of
    // the lobby alone is 255 (the nearest phone room east of it). 210 is not east of the lobby and
    // 255 is not north of the library (it is level with it): only 252 satisfies both.
    let a = ground("the phone room north of the library");
    let b = ground("the phone room east of the lobby");
    let both = ground("the phone room north of the library and east of the lobby");
    assert_eq!(top1(&a), "210", "north of the library: {}", summary(&a));
    assert_eq!(top1(&b), "255", "east of the lobby: {}", summary(&b));
    assert_eq!(top1(&both), "252", "both: {}", summary(&both));
    assert!(
        both.chain.iter().any(|c| c.kind == StepKind::Combine),
        "no product step in {:?}",
        both.chain
    );
    assert_eq!(
        both.chain
            .iter()
            .filter(|c| c.kind == StepKind::Directional)
            .count(),
        2,
        "{:?}",
        both.chain
    );
}

#[test]
fn relative_clause_constrains_the_head() {
    let g = ground("the meeting room that is next to the north exit");
    let plain = ground("the meeting room");
    assert_eq!(top1(&g), "124", "{}", summary(&g));
    assert_eq!(g.status, Status::Ok, "{}", summary(&g));
    assert_ne!(
        plain.status,
        Status::Ok,
        "without the clause: {}",
        summary(&plain)
    );
    let prox = g
        .chain
        .iter()
        .find(|c| c.kind == StepKind::Proximity)
        .expect("a proximity step");
    assert!(prox.rule.contains("next to"), "rule {:?}", prox.rule);
}

#[test]
fn size_adjectives_pick_opposite_ends() {
    for kind in ["office", "storage room"] {
        let big = ground(&format!("the big {kind}"));
        let little = ground(&format!("the little {kind}"));
        assert_ne!(
            top1(&big),
            top1(&little),
            "{kind}: big {} / little {}",
            summary(&big),
            summary(&little)
        );
        let m = &engine().map;
        let size = |g: &Grounding| m.areas[m.index_of(top1(g)).unwrap()].size;
        assert!(size(&big) > size(&little), "{kind}: the big one is smaller");
        assert!(
            big.chain.iter().any(|c| c.rule.contains("sizes[\"big\"]")),
            "{:?}",
            big.chain
        );
    }
}

#[test]
fn direction_adjective_ranks_within_the_kind() {
    let m = &engine().map;
    let y = |g: &Grounding| m.areas[m.index_of(top1(g)).unwrap()].centroid.y;
    let (n, s) = (
        ground("the northern phone room"),
        ground("the southern phone room"),
    );
    assert!(
        y(&n) > y(&s),
        "north {} / south {}",
        summary(&n),
        summary(&s)
    );
    assert_eq!(top1(&ground("the north exit")), "exit-n");
    assert_eq!(top1(&ground("the east exit")), "exit-e");
}

#[test]
fn ambiguous_answer_asks_naming_both_candidates() {
    let g = ground("the meeting room");
    assert_eq!(g.status, Status::Ambiguous, "{}", summary(&g));
    let q = g
        .question
        .as_deref()
        .expect("an ambiguous answer asks a question");
    assert!(g.top.len() >= 2, "{}", summary(&g));
    for r in &g.top[..2] {
        assert!(
            q.contains(&r.label),
            "question {q:?} does not name {}",
            r.label
        );
    }
    assert!(
        g.top[0].p < 0.5,
        "one meeting room of many is confidently chosen: {}",
        summary(&g)
    );
}

#[test]
fn chain_spans_point_into_the_input() {
    for phrase in PHRASES {
        let g = ground(phrase);
        for c in &g.chain {
            let text = phrase
                .get(c.span[0]..c.span[1])
                .unwrap_or_else(|| panic!("{phrase:?}: span {:?} out of range", c.span));
            assert_eq!(
                text.trim(),
                c.text,
                "{phrase:?}: chain step text and span disagree"
            );
        }
    }
}

#[test]
fn steps_count_non_dummy_modifiers() {
    let g = ground("the meeting room near the north exit");
    assert_eq!(g.steps, 3, "{:?}", g.chain);
    let g = ground("go to room 124");
    assert_eq!(g.steps, 1, "{:?}", g.chain);
}

#[test]
fn grounding_is_deterministic() {
    for phrase in PHRASES {
        let a = serde_json::to_string(&ground(phrase)).unwrap();
        let b = serde_json::to_string(&ground(phrase)).unwrap();
        assert_eq!(a, b, "{phrase:?}");
    }
}
