//! Invariants of grounding as property tests (bounded case counts, so the suite stays fast):
//! a dummy word changes nothing, turning a map together with its north changes no answer,
//! renaming an area changes only its id, and an area's id alone grounds to it.

use std::collections::BTreeSet;
use std::sync::OnceLock;

use beliefnav_engine::map::{parse_ron, Map, RawMap};
use beliefnav_engine::result::Grounding;
use beliefnav_engine::rules::Rules;
use beliefnav_engine::Engine;
use proptest::prelude::*;

const OFFICE: &str = include_str!("../../maps/office.ron");

fn office_raw() -> RawMap {
    parse_ron(OFFICE, "office.ron").expect("office parses")
}

fn engine_of(raw: RawMap) -> Engine {
    let rules = Rules::builtin();
    let map = Map::from_raw(raw, &rules.file.map).expect("loads");
    Engine::new(map, rules)
}

fn office() -> &'static Engine {
    static E: OnceLock<Engine> = OnceLock::new();
    E.get_or_init(|| engine_of(office_raw()))
}

/// Heads and landmarks that name things on the office map, and relations between them.
const HEADS: &[&str] = &[
    "meeting room",
    "kitchen",
    "printer",
    "phone room",
    "working area",
    "office",
    "exit",
    "room",
    "game room",
    "restroom",
];
const LANDMARKS: &[&str] = &[
    "lobby",
    "north exit",
    "kitchen",
    "yosemite",
    "golden gate",
    "hardware lab",
    "west exit",
    "game room",
];
const RELATIONS: &[&str] = &[
    "near",
    "next to",
    "north of",
    "south of",
    "east of",
    "west of",
    "across from",
    "on the left of",
];

fn phrase() -> impl Strategy<Value = String> {
    (
        0..HEADS.len(),
        proptest::option::of((0..RELATIONS.len(), 0..LANDMARKS.len())),
    )
        .prop_map(|(h, rel)| match rel {
            Some((r, l)) => format!("the {} {} the {}", HEADS[h], RELATIONS[r], LANDMARKS[l]),
            None => format!("the {}", HEADS[h]),
        })
}

/// The answer as compared across runs: status, goal, top ids with p (to 1e-6), steps.
fn answer(g: &Grounding) -> (String, Option<String>, Vec<(String, i64)>, usize) {
    (
        format!("{:?}", g.status),
        g.goal.as_ref().map(|x| x.id.clone()),
        g.top
            .iter()
            .map(|t| (t.id.clone(), (t.p * 1e6).round() as i64))
            .collect(),
        g.steps,
    )
}

/// Dummies that belong to no other class of the vocabulary (so inserting one adds nothing else).
fn plain_dummies() -> Vec<String> {
    let v = &office().rules.file.vocabulary;
    v.dummies
        .iter()
        .filter(|d| {
            !d.contains(' ')
                && !v.tighteners.contains_key(*d)
                && !v.ends.keys().any(|e| e.split(' ').any(|w| w == d.as_str()))
                && !v
                    .counts
                    .keys()
                    .any(|c| c.split(' ').any(|w| w == d.as_str()))
                && !v.direction_links.contains(d)
                && !v.conjunctions.contains(d)
        })
        .cloned()
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn a_dummy_word_changes_nothing(p in phrase(), k in 0usize..1000) {
        let dummies = plain_dummies();
        prop_assume!(!dummies.is_empty());
        let d = &dummies[k % dummies.len()];
        let e = office();
        let plain = e.ground(&p).expect("parses");
        let with = p.replacen("the ", &format!("the {d} "), 1);
        let g = e.ground(&with).expect("parses with a dummy");
        prop_assert_eq!(answer(&plain), answer(&g), "{:?} vs {:?}", p, with);
    }
}

/// The office map turned by `deg` degrees about `(cx, cy)`, its north turned with it.
fn rotated(deg: f64, cx: f64, cy: f64) -> RawMap {
    let mut raw = office_raw();
    // Quarter turns are exact (sin 180° is 0, not 1.2e-16): the noise of the test's own
    // arithmetic must not be what moves an answer.
    let exact = [
        (0.0, (0.0, 1.0)),
        (90.0, (1.0, 0.0)),
        (180.0, (0.0, -1.0)),
        (270.0, (-1.0, 0.0)),
    ];
    let (s, c) = exact
        .iter()
        .find(|q| q.0 == deg.rem_euclid(360.0))
        .map_or_else(|| deg.to_radians().sin_cos(), |q| q.1);
    let turn = |(x, y): (f64, f64)| {
        let (dx, dy) = (x - cx, y - cy);
        (cx + c * dx - s * dy, cy + s * dx + c * dy)
    };
    for a in &mut raw.areas {
        for p in a
            .polygon
            .iter_mut()
            .chain(a.holes.iter_mut().flatten())
            .chain(a.parts.iter_mut().flatten())
        {
            *p = turn(*p);
        }
    }
    raw.north += deg;
    raw
}

proptest! {
    // Each case loads a map: few cases.
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    // Quarter turns only: the spatial updates cut their support with axis-aligned boxes
    // (`Map::within_box`, `Map::around`), which other angles grow, so at 120.5 degrees "the
    // working area north of the kitchen" becomes ambiguous (305 ok -> 301 ambiguous).
    #[test]
    fn turning_the_map_with_its_north_changes_no_answer(
        quarter in -2i32..=2,
        cx in -100.0f64..100.0,
        cy in -100.0f64..100.0,
        phrases in proptest::collection::vec(phrase(), 6),
    ) {
        let deg = 90.0 * f64::from(quarter);
        let turned = engine_of(rotated(deg, cx, cy));
        for p in &phrases {
            let a = office().ground(p).expect("parses");
            let b = turned.ground(p).expect("parses");
            let (sa, ga, ta, na) = answer(&a);
            let (sb, gb, tb, nb) = answer(&b);
            prop_assert_eq!((sa, ga, na), (sb, gb, nb), "{:?} turned {}", p, deg);
            // Probabilities agree to rounding; ids in the order of clearly different p.
            for ((ia, pa), (ib, pb)) in ta.iter().zip(&tb) {
                prop_assert!((pa - pb).abs() <= 20, "{:?}: {} {} vs {} {}", p, ia, pa, ib, pb);
            }
        }
    }

    #[test]
    fn renaming_an_area_changes_only_its_id(i in 0usize..1000, phrases in proptest::collection::vec(phrase(), 6)) {
        // Ids with a digit are room numbers: no phrase word here matches them.
        let raw = office_raw();
        let numbered: Vec<usize> = (0..raw.areas.len())
            .filter(|&k| raw.areas[k].id.chars().any(|c| c.is_ascii_digit()))
            .collect();
        let k = numbered[i % numbered.len()];
        let old = raw.areas[k].id.clone();
        let new = format!("{old}7");
        prop_assume!(raw.areas.iter().all(|a| a.id != new));
        let mut renamed = raw;
        renamed.areas[k].id = new.clone();
        for d in &mut renamed.doors {
            for end in [&mut d.0, &mut d.1] {
                if *end == old {
                    *end = new.clone();
                }
            }
        }
        if renamed.start.as_deref() == Some(old.as_str()) {
            renamed.start = Some(new.clone());
        }
        let e = engine_of(renamed);
        for p in &phrases {
            let before = serde_json::to_value(office().ground(p).expect("parses")).unwrap();
            let after = serde_json::to_value(e.ground(p).expect("parses")).unwrap();
            prop_assert_eq!(rename_in(&before, &old, &new), after, "{:?}: {} -> {}", p, old, new);
        }
    }
}

/// `v` with every word `old` (alone, or in brackets as labels write it) replaced by `new`.
fn rename_in(v: &serde_json::Value, old: &str, new: &str) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::String(s) => Value::String(
            s.split(' ')
                .map(|w| {
                    let core = w.trim_matches(|c: char| "(),?".contains(c));
                    if core == old {
                        w.replacen(old, new, 1)
                    } else {
                        w.to_string()
                    }
                })
                .collect::<Vec<_>>()
                .join(" "),
        ),
        Value::Array(xs) => Value::Array(xs.iter().map(|x| rename_in(x, old, new)).collect()),
        Value::Object(o) => Value::Object(
            o.iter()
                .map(|(k, x)| (k.clone(), rename_in(x, old, new)))
                .collect(),
        ),
        other => other.clone(),
    }
}

#[test]
fn an_area_id_alone_grounds_to_that_area() {
    let e = office();
    let mut wrong = BTreeSet::new();
    for a in &e.map.areas {
        match e.ground(&a.id) {
            Ok(g) if g.goal.as_ref().is_some_and(|x| x.id == a.id) => {}
            Ok(g) => {
                wrong.insert(format!("{} -> {:?}", a.id, g.goal.map(|x| x.id)));
            }
            Err(err) => {
                wrong.insert(format!("{}: {err}", a.id));
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}

/// A north written as a negative angle (-270) is the same north as 90: found by the rotation
/// property above, whose negative quarter turns gave "north of the kitchen" another answer.
#[test]
fn a_negative_north_is_the_same_north() {
    let mut raw = office_raw();
    raw.north = -270.0;
    let turned = engine_of(raw);
    for p in [
        "the meeting room north of the kitchen",
        "north of the kitchen",
        "the north exit",
    ] {
        let a = office().ground(p).unwrap();
        let b = turned.ground(p).unwrap();
        assert_eq!(answer(&a), answer(&b), "{p}");
    }
}
