//! Replays `fuzz/corpus/*` through the checks of the cargo-fuzz targets (`fuzz/fuzz_targets/`,
//! `fuzz/src/lib.rs`), without libfuzzer: a finding saved to the corpus stays fixed in
//! `cargo test`. Text targets only; the structure-aware ones (geojson, imdf) have no corpus.

use std::path::Path;

use beliefnav_engine::map::geometry::P2;
use beliefnav_engine::map::{Map, RawMap};
use beliefnav_engine::rules::Rules;
use beliefnav_engine::Engine;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// The corpus files of one target, as text (libfuzzer skips non-UTF-8 input for `&str`
/// targets, and so does this). An empty corpus fails: a replay of nothing checks nothing.
fn corpus(target: &str) -> Vec<(String, String)> {
    let dir = Path::new(ROOT).join("fuzz/corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|f| f.unwrap().path())
        .collect();
    files.sort();
    let out: Vec<(String, String)> = files
        .iter()
        .filter_map(|f| {
            // A fuzzer running on the same folder replaces its own finds as it goes: one gone
            // since the listing is skipped.
            let bytes = match std::fs::read(f) {
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => return None,
                read => read.unwrap(),
            };
            let text = String::from_utf8(bytes).ok()?;
            Some((f.display().to_string(), text))
        })
        .collect();
    assert!(!out.is_empty(), "no corpus for {target}");
    out
}

// The fuzz targets' own map check, so that the replay and the fuzzer cannot drift apart.
#[path = "../../../fuzz/src/check_map.rs"]
mod fuzz_check;

/// `fuzz_check::check_map`, naming the corpus file when an invariant fails.
fn check_map(name: &str, raw: RawMap) {
    eprintln!("checking {name}");
    fuzz_check::check_map(raw);
}

#[test]
fn grammar_corpus() {
    let rules = crate::common::rules();
    for (name, phrase) in corpus("grammar") {
        if let Ok(cmd) = rules.grammar.parse(&phrase) {
            assert_eq!(cmd.input, phrase, "{name}");
            let d = &cmd.destination;
            assert!(
                d.span.start <= d.span.end && d.span.end <= phrase.len(),
                "{name}"
            );
            assert!(
                phrase.is_char_boundary(d.span.start) && phrase.is_char_boundary(d.span.end),
                "{name}"
            );
        }
    }
}

#[test]
fn ground_corpus() {
    let rules = crate::common::rules();
    let text = std::fs::read_to_string(format!("{ROOT}/maps/office.ron")).unwrap();
    let raw = beliefnav_engine::map::parse_ron(&text, "office.ron").unwrap();
    let e = Engine::new(Map::from_raw(raw, &rules.file.map).unwrap(), rules);
    for (name, phrase) in corpus("ground") {
        let Ok(g) = e.ground(&phrase) else { continue };
        for t in &g.top {
            assert!(
                t.p.is_finite() && (0.0..=1.0 + 1e-9).contains(&t.p),
                "{name}: p = {}",
                t.p
            );
        }
        assert!(g.margin.is_finite(), "{name}");
        if !g.belief.is_empty() {
            let sum: f64 = g.belief.iter().map(|(_, p)| p).sum();
            assert!(
                g.belief.iter().all(|(_, p)| p.is_finite() && *p >= 0.0),
                "{name}"
            );
            assert!((sum - 1.0).abs() < 1e-6, "{name}: belief sums to {sum}");
        }
        if let Some(goal) = &g.goal {
            let i = e.map.index_of(&goal.id).expect("goal is an area");
            let at = P2::new(goal.point[0], goal.point[1]);
            // A door asked for is on the area's boundary, else the point is inside it.
            let on_it = if goal.door {
                (e.map.closest_point(i, &at) - at).norm() < 1e-3
            } else {
                e.map.contains(i, &at)
            };
            assert!(on_it, "{name}");
        }
        for w in g.trace.iter().flat_map(|s| &s.words) {
            assert!(w.weight.is_finite(), "{name}");
            assert!(w.matched.iter().all(|(_, s)| s.is_finite()), "{name}");
        }
    }
}

#[test]
fn osm_corpus() {
    for (name, text) in corpus("osm") {
        if let Ok(raw) = beliefnav_engine::map::osm::parse_osm(&text, "fuzz.osm") {
            check_map(&name, raw);
        }
    }
}

#[test]
fn ron_map_corpus() {
    for (name, text) in corpus("ron_map") {
        if let Ok(raw) = beliefnav_engine::map::parse_ron(&text, "fuzz.ron") {
            check_map(&name, raw);
        }
    }
}

#[test]
fn rules_corpus() {
    for (name, text) in corpus("rules") {
        if let Ok(rules) = Rules::from_str(&text, "fuzz.ron") {
            // A file that loads is a file that parses phrases.
            assert!(rules.grammar.parse("the kitchen").is_ok(), "{name}");
        }
    }
}
