//! Whatever people type, grounding never panics and never returns NaN or an outside goal; the
//! final belief is a distribution and the JSON output holds numbers where its schema says so.

use beliefnav_engine::{map::geometry::P2, map::Map, Engine};
use proptest::prelude::*;
use std::sync::OnceLock;

fn office() -> &'static Engine {
    static E: OnceLock<Engine> = OnceLock::new();
    E.get_or_init(|| {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
        let rules = crate::common::rules();
        let map = Map::load(format!("{root}/maps/office.ron").as_ref(), &rules.file.map).unwrap();
        Engine::new(map, rules)
    })
}

/// Words that exercise every class: relations, directions, counts, map names, ids, junk.
const WORDS: &[&str] = &[
    "the",
    "a",
    "go",
    "to",
    "please",
    "near",
    "next",
    "between",
    "and",
    "across",
    "from",
    "north",
    "south-west",
    "of",
    "side",
    "end",
    "in",
    "at",
    "that",
    "is",
    "two",
    "doors",
    "big",
    "little",
    "meeting",
    "room",
    "124",
    "c-n-1",
    "yosemite",
    "golden",
    "gate",
    "printer",
    "exit",
    "kitchen",
    ",",
    "men's",
    "’",
    "100.1",
    "xyzzy",
    "nearest",
    "opposite",
    "above",
    "the one",
    "corner",
    "west",
    "east",
    "area",
    "305",
    "-",
    "??",
    "№3",
];

fn check(phrase: &str) {
    let e = office();
    if let Ok(g) = e.ground(phrase) {
        let mut sum = 0.0;
        for t in &g.top {
            assert!(
                t.p.is_finite() && (0.0..=1.0 + 1e-9).contains(&t.p),
                "{phrase:?}: p = {}",
                t.p
            );
            sum += t.p;
        }
        // Each p is rounded to 6 decimals: five of them can overshoot 1 by 2.5e-6.
        assert!(sum <= 1.0 + 1e-5, "{phrase:?}: top sums to {sum}");
        assert!(g.margin.is_finite());
        if let Some(goal) = &g.goal {
            let i = e.map.index_of(&goal.id).unwrap();
            let at = P2::new(goal.point[0], goal.point[1]);
            // A door asked for ("doors" in the salad) is on the area's boundary, else inside it.
            let on_it = if goal.door {
                (e.map.closest_point(i, &at) - at).norm() < 1e-3
            } else {
                e.map.contains(i, &at)
            };
            assert!(on_it, "{phrase:?}: goal point off {}", goal.id);
        }
        for s in &g.trace {
            for t in &s.top {
                assert!(t.p.is_finite(), "{phrase:?}: NaN in the trace");
            }
        }
        // The final belief: finite, non-negative, a distribution.
        if !g.belief.is_empty() {
            assert!(
                g.belief.iter().all(|(_, p)| p.is_finite() && *p >= 0.0),
                "{phrase:?}: {:?}",
                g.belief
            );
            let total: f64 = g.belief.iter().map(|(_, p)| p).sum();
            assert!(
                (total - 1.0).abs() < 1e-6,
                "{phrase:?}: belief sums to {total}"
            );
        }
        let json = serde_json::to_value(&g).expect("serialises");
        numbers_are_numbers(&json, "", phrase);
    }
}

/// Where the JSON schema has a number (probabilities, margins, weights, lengths, points,
/// spans, similarities), the value is one: serde writes NaN and infinities as `null`.
fn numbers_are_numbers(v: &serde_json::Value, key: &str, phrase: &str) {
    use serde_json::Value;
    let number = |x: &Value, what: &str| {
        assert!(x.is_number(), "{phrase:?}: `{what}` is {x}, not a number");
    };
    match (key, v) {
        ("p" | "margin" | "weight" | "length", x) => number(x, key),
        ("point" | "span", Value::Array(xs)) => xs.iter().for_each(|x| number(x, key)),
        ("waypoints", Value::Array(ps)) => ps
            .iter()
            .flat_map(|p| p.as_array().into_iter().flatten())
            .for_each(|x| number(x, key)),
        ("matched", Value::Array(pairs)) => pairs
            .iter()
            .filter_map(|p| p.get(1))
            .for_each(|x| number(x, "matched similarity")),
        (_, Value::Array(xs)) => xs.iter().for_each(|x| numbers_are_numbers(x, key, phrase)),
        (_, Value::Object(o)) => o
            .iter()
            .for_each(|(k, x)| numbers_are_numbers(x, k, phrase)),
        _ => {}
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn word_salad_grounds_or_errs_cleanly(idx in proptest::collection::vec(0..WORDS.len(), 0..18)) {
        let phrase = idx.iter().map(|&i| WORDS[i]).collect::<Vec<_>>().join(" ");
        check(&phrase);
    }

    #[test]
    fn arbitrary_text_grounds_or_errs_cleanly(s in "\\PC{0,80}") {
        check(&s);
    }
}
