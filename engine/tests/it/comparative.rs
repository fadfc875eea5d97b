//! Comparatives compare two: "the smaller X east of Y" is the smaller of the two areas that fit
//! "east of Y" best, while "the smallest X east of Y" ranks every area east of Y. On the real
//! PolyMap IMDF level (maps/polymap-imdf, Apache-2.0).

use beliefnav_engine::result::Status;
use beliefnav_engine::{rules::Rules, Engine};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn polymap() -> Engine {
    crate::common::imdf_level("Academic building №3:1")
}

fn size(e: &Engine, id: &str) -> f64 {
    e.map.areas[e.map.index_of(id).unwrap()].size
}

#[test]
fn a_comparative_picks_between_the_two_best_fits_a_superlative_over_all() {
    let e = polymap();
    let east = e
        .ground(beliefnav_engine::Query::new("the auditorium just east of 109").top(10))
        .unwrap();
    let (a, b) = (&east.top[0].id, &east.top[1].id);
    let smaller = if size(&e, a) < size(&e, b) { a } else { b };
    let g = e.ground("the smaller auditorium just east of 109").unwrap();
    assert_eq!(&g.goal.as_ref().unwrap().id, smaller, "{:?}", g.top);
    assert!(
        g.chain
            .iter()
            .any(|c| c.rule.contains("comparatives[\"smaller\"]")),
        "{:?}",
        g.chain
    );
    // The superlative ranks every auditorium east of 109: a smaller one further off wins.
    let s = e
        .ground("the smallest auditorium just east of 109")
        .unwrap();
    let best = &s.goal.as_ref().unwrap().id;
    assert_ne!(best, smaller);
    assert!(size(&e, best) < size(&e, smaller));
    assert!(east.top.iter().take(2).all(|t| &t.id != best));
    assert_ne!(g.status, Status::NoMatch);
}

/// The shipped rule file with `from` written as `to`, and the error loading it gives.
fn refused(from: &str, to: &str) -> (String, beliefnav_engine::rules::RulesError) {
    let text = std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap();
    let bad = text.replacen(from, to, 1);
    assert_ne!(bad, text);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rules.ron");
    std::fs::write(&path, bad).unwrap();
    let err = Rules::load(&path).err().expect("refused");
    (text, err)
}

#[test]
fn a_comparative_that_is_not_a_size_word_is_refused_with_its_position() {
    let (text, err) = refused(
        "comparatives: [\"bigger\"",
        "comparatives: [\"taller\", \"bigger\"",
    );
    let msg = err.to_string();
    assert!(
        msg.contains("taller") && msg.contains("comparatives"),
        "{msg}"
    );
    use miette::Diagnostic;
    let label = err.labels().and_then(|mut l| l.next()).expect("a position");
    let line_start = text[..label.offset()].rfind('\n').map_or(0, |i| i + 1);
    assert!(
        text[line_start..].starts_with("        comparatives:"),
        "{label:?}"
    );
}

#[test]
fn a_size_superlative_is_the_extreme_of_the_set_however_far_in_it_lies() {
    // A row of rooms west of a lift, the smallest next to it and the biggest farthest away:
    // "the biggest room west of the lift" is the far one, though "west of" weighs the nearest
    // most; "the big room west of the lift" is no superlative and keeps that weighting.
    use crate::common::{engine_of, raw_map, rect};
    let mut lift = rect("lift", "elevator", 40.0, 0.0, 42.0, 4.0);
    lift.subcategory = Some("elevator".into());
    let room = |id: &str, x0: f64, x1: f64| {
        let mut a = rect(id, "room", x0, 0.0, x1, 4.0);
        a.subcategory = Some("office".into());
        a
    };
    let e = engine_of(raw_map(
        "row",
        vec![
            room("far", 0.0, 14.0),
            room("mid", 14.0, 30.0),
            room("near", 30.0, 40.0),
            lift,
        ],
    ));
    let g = e.ground("the biggest office west of the lift").unwrap();
    assert_eq!(g.goal.as_ref().unwrap().id, "mid", "{:?}", g.top);
    assert!(size(&e, "mid") > size(&e, "far") && size(&e, "far") > size(&e, "near"));
    let g = e.ground("the smallest office west of the lift").unwrap();
    assert_eq!(g.goal.as_ref().unwrap().id, "near", "{:?}", g.top);
}

#[test]
fn a_size_superlative_that_is_not_a_size_word_is_refused() {
    let (_, err) = refused(
        "size_superlatives: [\"biggest\"",
        "size_superlatives: [\"tallest\", \"biggest\"",
    );
    let msg = err.to_string();
    assert!(
        msg.contains("tallest") && msg.contains("size_superlatives"),
        "{msg}"
    );
}

#[test]
fn a_direction_pick_that_is_not_a_direction_is_refused() {
    let (_, err) = refused(
        "direction_picks: [\"easternmost\"",
        "direction_picks: [\"furthest\", \"easternmost\"",
    );
    let msg = err.to_string();
    assert!(
        msg.contains("furthest") && msg.contains("direction_picks"),
        "{msg}"
    );
}
