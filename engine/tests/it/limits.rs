#![allow(clippy::result_large_err)] // helpers return MapError, which carries the file text for miette
//! Hostile rule files and maps (issue 14's probe table): every one is refused with a clear
//! error at its place, or loads correctly; none hangs, panics or is silently misread.

use std::path::Path;

use beliefnav_engine::check::{check_map_file, check_raw_map, check_rules_file, known_categories};
use beliefnav_engine::map::{parse_ron, Map, MapError, RawArea, RawMap};
use beliefnav_engine::rules::{MapParams, Rules, RulesError};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn default_rules() -> String {
    std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).expect("default rules")
}

/// The default rules with `from` replaced by `to` (exactly once).
fn rules_with(from: &str, to: &str) -> String {
    let text = default_rules();
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

/// The rule error of an edited default rule file, and the text the check's finding points at.
fn refused(from: &str, to: &str) -> (String, String) {
    let text = rules_with(from, to);
    let err = match Rules::from_str(&text, "rules.ron") {
        Err(e) => e,
        Ok(_) => panic!("`{to}` was accepted"),
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rules.ron");
    std::fs::write(&path, &text).unwrap();
    let report = check_rules_file(&path);
    let f = report.errors().next().expect("check reports the error");
    let at = f.spanned_text().unwrap_or_default().to_string();
    (format!("{err} | {}", help(&err)), at)
}

fn help(e: &dyn miette::Diagnostic) -> String {
    e.help().map(|h| h.to_string()).unwrap_or_default()
}

#[test]
fn level_change_cost_must_be_finite_and_not_negative() {
    for bad in ["-1.0", "NaN", "inf"] {
        let (err, at) = refused(
            "level_change_cost: 10.0",
            &format!("level_change_cost: {bad}"),
        );
        assert!(err.contains("`map.level_change_cost`"), "{err}");
        assert_eq!(at, format!("level_change_cost: {bad}"));
    }
}

#[test]
fn a_value_error_points_into_the_file_from_every_command() {
    let text = rules_with("level_change_cost: 10.0", "level_change_cost: -1.0");
    match Rules::from_str(&text, "rules.ron") {
        Err(RulesError::Value {
            span: Some(span), ..
        }) => {
            let at = &text[span.offset()..span.offset() + span.len()];
            assert_eq!(at, "level_change_cost: -1.0");
        }
        Err(e) => panic!("expected a value error with a span, got {e:?}"),
        Ok(_) => panic!("accepted"),
    }
}

#[test]
fn a_negative_level_cost_built_by_hand_cannot_make_plans_loop() {
    // The IMDF venue has stairs on every level: with a negative cost every shortest path would
    // go up and down them forever.
    let params = MapParams {
        level_change_cost: -1.0,
        ..MapParams::default()
    };
    let path = format!("{ROOT}/maps/polymap-imdf");
    let map = Map::load(path.as_ref(), &params).expect("venue loads");
    assert!(map
        .doors
        .iter()
        .any(|d| d.a != d.b && !map.same_level(d.a, d.b)));
    assert!(map.doors.iter().all(|d| d.cost >= 0.0), "no negative door");
    let rules = crate::common::rules();
    let engine = beliefnav_engine::Engine::new(map, rules);
    let from = engine.map.areas[0].id.clone();
    let g = engine
        .ground(beliefnav_engine::Query::new("the restroom").from(&from))
        .expect("parses");
    // A plan, finite, with no level visited twice in a row (a loop through the stairs would
    // not end; a path returned means it did).
    let plan = engine
        .plan(&g, Some(&from), Default::default())
        .expect("the goal is an area")
        .expect("the restroom is reachable");
    assert!(
        plan.length.is_finite() && plan.length >= 0.0,
        "{}",
        plan.length
    );
    let mut seen = std::collections::HashSet::new();
    assert!(
        plan.areas.iter().all(|a| seen.insert(a)),
        "a plan visits no area twice: {:?}",
        plan.areas
    );
}

#[test]
fn vocabulary_numbers_are_range_checked_at_their_place() {
    let cases = [
        (
            "\"north\": 90.0",
            "\"north\": NaN",
            "vocabulary.directions[\"north\"]",
        ),
        (
            "\"north\": 90.0",
            "\"north\": inf",
            "vocabulary.directions[\"north\"]",
        ),
        (
            "\"just\": 0.6",
            "\"just\": NaN",
            "vocabulary.tighteners[\"just\"]",
        ),
        (
            "\"just\": 0.6",
            "\"just\": -1.0",
            "vocabulary.tighteners[\"just\"]",
        ),
        (
            "\"just\": 0.6",
            "\"just\": 0.0",
            "vocabulary.tighteners[\"just\"]",
        ),
        (
            "\"three\": 3.0",
            "\"three\": NaN",
            "vocabulary.amounts[\"three\"]",
        ),
        (
            "\"feet\": 0.3048",
            "\"feet\": -0.3048",
            "vocabulary.units[\"feet\"]",
        ),
        (
            "\"about\": 0.25",
            "\"about\": 2.5",
            "vocabulary.approximations[\"about\"]",
        ),
        (
            "\"a bit\": (metres: 1.5",
            "\"a bit\": (metres: inf",
            "vocabulary.vague_distances[\"a bit\"]",
        ),
        (
            "\"a tad\": (metres: 1.0, spread: 0.5)",
            "\"a tad\": (metres: 1.0, spread: NaN)",
            "vocabulary.vague_distances[\"a tad\"]",
        ),
        (
            "\"first\": 1",
            "\"first\": 1001",
            "vocabulary.ordinals[\"first\"]",
        ),
        (
            "\"first\": 1",
            "\"first\": -1001",
            "vocabulary.ordinals[\"first\"]",
        ),
        (
            "\"two doors\": 2",
            "\"two doors\": 0",
            "vocabulary.counts[\"two doors\"]",
        ),
        (
            "max_phrase_chars: 500",
            "max_phrase_chars: 0",
            "vocabulary.max_phrase_chars",
        ),
        (
            "typo_min_len: 4",
            "typo_min_len: 0",
            "matching.typo_min_len",
        ),
    ];
    for (from, to, name) in cases {
        let (err, at) = refused(from, to);
        assert!(err.contains(&format!("`{name}`")), "{to}: {err}");
        assert!(!at.is_empty(), "{to}: the finding has no span ({err})");
        // The span is the key (`"north"`) or the `key: value` pair.
        let key = to.split(':').next().unwrap();
        assert!(at.contains(key.trim()), "{to}: points at `{at}`");
    }
}

#[test]
fn huge_vocabularies_are_refused_before_the_grammar_is_built() {
    let many: Vec<String> = (0..500).map(|i| format!("\"filler{i}\"")).collect();
    let text = rules_with(
        "dummies: [\"right\",",
        &format!("dummies: [{}, \"right\",", many.join(", ")),
    );
    let err = Rules::from_str(&text, "rules.ron").err().expect("refused");
    let text = format!("{err} | {}", help(&err));
    let n = 500 + crate::common::rules().file.vocabulary.dummies.len();
    let says = format!("`vocabulary.dummies` = [{n} phrases] is too long: at most 300");
    assert!(text.contains(&says), "{text}");
    assert!(text.contains("limits.max_class_phrases"), "{text}");
    // The error points at the list in the file.
    use miette::Diagnostic;
    let at = err.labels().and_then(|mut l| l.next()).expect("a position");
    let full = rules_with(
        "dummies: [\"right\",",
        &format!("dummies: [{}, \"right\",", many.join(", ")),
    );
    assert!(full[at.offset()..].starts_with("dummies"), "{at:?}");
    // A phrase over the length limit is pointed at itself.
    let long = "x".repeat(70);
    let text = rules_with(
        "dummies: [\"right\",",
        &format!("dummies: [\"{long}\", \"right\","),
    );
    let err = Rules::from_str(&text, "rules.ron").err().expect("refused");
    assert!(
        err.to_string().contains("(70 characters) is too long"),
        "{err}"
    );
    let at = err.labels().and_then(|mut l| l.next()).expect("a position");
    assert!(
        text[at.offset()..].starts_with(&format!("\"{long}\"")),
        "{at:?}"
    );
    // ... and the limit is a setting.
    let raised = rules_with(
        "dummies: [\"right\",",
        &format!("dummies: [{}, \"right\",", many[..20].join(", ")),
    );
    let raised = format!("{raised}\n");
    assert!(Rules::from_str(&raised, "rules.ron").is_ok());
    let tight = raised.replacen(
        "    map: (",
        "    limits: (max_class_phrases: 10),\n    map: (",
        1,
    );
    let err = Rules::from_str(&tight, "rules.ron").err().expect("refused");
    assert!(err.to_string().contains("at most 10 phrases"), "{err}");
}

#[path = "../../benches/shared/scale.rs"]
mod scale;

fn with_phrases(field: &str, extra: &[String]) -> String {
    scale::with_phrases(&default_rules(), field, extra)
}

#[test]
fn every_class_of_the_table_is_limited() {
    let limit = crate::common::rules().file.limits.max_class_phrases;
    let extra: Vec<String> = (0..=limit).map(|i| format!("zzq{i}")).collect();
    for class in beliefnav_grammar::CLASSES {
        let text = with_phrases(class.field, &extra);
        let err = match Rules::from_str(&text, "rules.ron") {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{} phrases in `{}` were accepted", limit + 1, class.field),
        };
        let says = format!("`vocabulary.{}` = [", class.field);
        assert!(
            err.contains(&says) && err.contains("is too long"),
            "{}: {err}",
            class.field
        );
    }
}

#[test]
fn ten_times_the_vocabulary_loads_and_reads_the_shipped_phrases_alike() {
    // The input of the rule-load scaling bench (engine/benches/grounding.rs `rules-compile-10x`).
    let base = crate::common::rules();
    let ten = Rules::from_str(
        &scale::scaled(&default_rules(), &base.file.vocabulary, 10),
        "10x",
    )
    .expect("the scaled rules load");
    let count = |r: &Rules| -> usize {
        beliefnav_grammar::CLASSES
            .iter()
            .map(|c| (c.phrases)(&r.file.vocabulary).len())
            .sum()
    };
    assert_eq!(count(&ten), 10 * count(&base));
    for phrase in [
        "the meeting room near the north exit",
        "could you please head over to the phone booth next to whitney",
        "the second office on the south side of the corridor, counting from the east",
    ] {
        let a = serde_json::to_value(base.grammar.parse(phrase).unwrap()).unwrap();
        let b = serde_json::to_value(ten.grammar.parse(phrase).unwrap()).unwrap();
        assert_eq!(a, b, "{phrase}");
    }
    // ...and a new phrase of it is read as its class.
    let cmd = ten
        .grammar
        .parse("the kitchen next to zq3 the lobby")
        .unwrap();
    assert_eq!(cmd.destination.constraints.len(), 1, "{cmd:#?}");
}

#[test]
fn a_class_at_its_limit_loads_and_its_last_phrase_is_read() {
    // 300 articles took 9-14 s to load when the vocabulary was compiled into the grammar.
    let limit = crate::common::rules().file.limits.max_class_phrases;
    let have = crate::common::rules().file.vocabulary.articles.len();
    let extra: Vec<String> = (0..limit - have).map(|i| format!("zzq{i}")).collect();
    let rules = Rules::from_str(&with_phrases("articles", &extra), "rules.ron").expect("loads");
    assert_eq!(rules.file.vocabulary.articles.len(), limit);
    let last = extra.last().expect("one added");
    let cmd = rules
        .grammar
        .parse(&format!("{last} kitchen"))
        .expect("parses");
    let words = crate::common::head_words(&cmd);
    assert_eq!(words, ["kitchen"], "`{last}` is read as an article");
}

// ── maps ───────────────────────────────────────────────────────────────────────────────────

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<(f64, f64)> {
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
}

fn raw(areas: Vec<RawArea>) -> RawMap {
    RawMap {
        robot_frame: None,
        name: "test".into(),
        north: 90.0,
        start: None,
        areas,
        doors: Vec::new(),
        georef: None,
    }
}

/// Loader and check agree: the loader's message, and the check's first error code.
fn both(r: RawMap) -> (String, &'static str) {
    let params = MapParams::default();
    let report = check_raw_map(&r, &params, &known_categories(None));
    let code = report.errors().next().map_or("none", |f| f.code);
    let message = match Map::from_raw(r, &params) {
        Err(MapError::Invalid { message, help }) => {
            format!("{message} | {}", help.unwrap_or_default())
        }
        Err(e) => panic!("expected an invalid-map error, got {e:?}"),
        Ok(_) => "loaded".into(),
    };
    (message, code)
}

fn with_hole(outer: Vec<(f64, f64)>, hole: Vec<(f64, f64)>) -> RawMap {
    let mut a = RawArea::new("ring", "corridor", outer);
    a.holes = vec![hole];
    raw(vec![a])
}

#[test]
fn ring_corridors_around_a_courtyard_get_a_goal_inside_the_corridor() {
    for width in [2.0, 2.5, 3.0, 5.0] {
        let outer = rect(0.0, 0.0, 30.0 + 2.0 * width, 30.0 + 2.0 * width);
        let hole = rect(width, width, 30.0 + width, 30.0 + width);
        let m = Map::from_raw(with_hole(outer, hole), &MapParams::default())
            .unwrap_or_else(|e| panic!("{width} m ring: {e}"));
        let a = &m.areas[0];
        assert!(m.contains(0, &a.goal), "{width} m: goal {:?}", a.goal);
        let clearance = a.shapes[0].boundary_distance(&a.goal);
        assert!(
            clearance > 0.4 * width,
            "{width} m ring: goal {:?} only {clearance:.2} m from a wall",
            a.goal
        );
    }
}

#[test]
fn holes_outside_or_across_their_polygon_are_refused_alike() {
    let outer = rect(0.0, 0.0, 10.0, 10.0);
    let (message, code) = both(with_hole(outer.clone(), rect(20.0, 20.0, 25.0, 25.0)));
    assert!(
        message.contains("hole #0 lies outside its polygon"),
        "{message}"
    );
    assert_eq!(code, "beliefnav::check::hole_outside");
    let (message, code) = both(with_hole(outer, rect(5.0, 5.0, 15.0, 15.0)));
    assert!(message.contains("hole #0 crosses the outline"), "{message}");
    assert_eq!(code, "beliefnav::check::hole_crossing");
}

#[test]
fn holes_are_checked_in_geojson_too() {
    let ring = |r: &[(f64, f64)]| {
        let pts: Vec<String> = r
            .iter()
            .chain(r.first())
            .map(|(x, y)| format!("[{}, {}]", 10.0 + x * 1e-5, 50.0 + y * 1e-5))
            .collect();
        format!("[{}]", pts.join(", "))
    };
    let text = format!(
        r#"{{"type": "FeatureCollection", "features": [{{"type": "Feature", "properties": {{"id": "a", "category": "room"}},
        "geometry": {{"type": "Polygon", "coordinates": [{}, {}]}}}}]}}"#,
        ring(&rect(0.0, 0.0, 10.0, 10.0)),
        ring(&rect(20.0, 20.0, 25.0, 25.0))
    );
    let r = beliefnav_engine::map::geojson::parse_geojson(&text, "t.geojson").expect("parses");
    let (message, code) = both(r);
    assert!(message.contains("lies outside"), "{message}");
    assert_eq!(code, "beliefnav::check::hole_outside");
}

#[test]
fn a_bow_tie_gets_the_same_words_from_load_and_check() {
    let bow = vec![(0.0, 0.0), (4.0, 4.0), (4.0, 0.0), (0.0, 4.0)];
    let (message, code) = both(raw(vec![RawArea::new("x", "room", bow)]));
    assert!(message.contains("polygon crosses itself"), "{message}");
    assert_eq!(code, "beliefnav::check::self_intersection");
}

/// A circle of `n` corners, radius 10 m.
fn circle(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            (10.0 * a.cos(), 10.0 * a.sin())
        })
        .collect()
}

#[test]
fn polygons_with_too_many_corners_are_refused_with_the_setting_to_raise() {
    let r = raw(vec![RawArea::new("blob", "room", circle(200_000))]);
    let (message, code) = both(r);
    assert!(
        message.contains("area `blob` has 200000 corners; at most 20000 are accepted"),
        "{message}"
    );
    assert!(message.contains("map.max_vertices"), "{message}");
    assert_eq!(code, "beliefnav::check::too_many_vertices");
    // Under the limit, a many-cornered polygon loads (the ring checks are indexed).
    let m = Map::from_raw(
        raw(vec![RawArea::new("blob", "room", circle(5_000))]),
        &MapParams::default(),
    )
    .expect("loads");
    assert!(m.contains(0, &m.areas[0].goal));
}

#[test]
fn too_many_areas_are_refused_by_load_and_check() {
    let params = MapParams {
        max_areas: 3,
        ..MapParams::default()
    };
    let areas: Vec<RawArea> = (0..4)
        .map(|i| {
            RawArea::new(
                format!("r{i}"),
                "room",
                rect(i as f64, 0.0, i as f64 + 1.0, 1.0),
            )
        })
        .collect();
    let e = Map::from_raw(raw(areas.clone()), &params)
        .err()
        .expect("refused");
    assert!(e.to_string().contains("has 4 areas; at most 3"), "{e}");
    let report = check_raw_map(&raw(areas), &params, &known_categories(None));
    let f = report.errors().next().expect("an error");
    assert_eq!(f.code, "beliefnav::check::too_many_areas");
}

#[test]
fn map_files_over_the_size_limit_are_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.ron");
    std::fs::write(
        &path,
        format!("(name: \"x\", areas: []) // {}", "x".repeat(2000)),
    )
    .unwrap();
    let params = MapParams {
        max_file_bytes: 1000,
        ..MapParams::default()
    };
    let e = Map::load(&path, &params).err().expect("refused");
    assert!(e.to_string().contains("at most 1000 bytes"), "{e}");
    assert!(help(&e).contains("map.max_file_bytes"), "{}", help(&e));
    let report = check_map_file(&path, None, &params, &known_categories(None));
    let f = report.errors().next().expect("an error");
    assert!(f.message.contains("at most 1000 bytes"), "{}", f.message);
    // Not a file at all: refused instead of read forever.
    let e = Map::load(Path::new("/dev/zero"), &MapParams::default())
        .err()
        .expect("refused");
    assert!(e.to_string().contains("not a regular file"), "{e}");
}

#[test]
fn many_touching_squares_check_like_they_load() {
    // 60 x 60 squares: all-pairs work is 6.5 million box tests, the index a few thousand.
    let n = 60;
    let mut areas = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (i as f64, j as f64);
            areas.push(RawArea::new(
                format!("s{i}-{j}"),
                "room",
                rect(x, y, x + 1.0, y + 1.0),
            ));
        }
    }
    let r = raw(areas);
    let report = check_raw_map(&r, &MapParams::default(), &known_categories(None));
    assert!(!report.has_errors(), "{}", report.summary());
    // Every square shares 1 m of wall with its neighbours: one connected map, no warnings about
    // reachability or overlap.
    assert!(
        report
            .findings
            .iter()
            .all(|f| f.code != "beliefnav::check::unreachable"
                && f.code != "beliefnav::check::overlap"),
        "{:?}",
        report
            .findings
            .iter()
            .map(|f| &f.message)
            .collect::<Vec<_>>()
    );
    let m = Map::from_raw(r, &MapParams::default()).expect("loads");
    assert_eq!(m.doors.len(), 2 * n * (n - 1));
}

#[test]
fn features_that_are_not_a_list_say_so() {
    let e = beliefnav_engine::map::geojson::parse_geojson(
        r#"{"type": "FeatureCollection", "features": {}}"#,
        "t.geojson",
    )
    .expect_err("refused");
    let text = e.to_string();
    assert!(
        text.contains("the `features` of a FeatureCollection must be a list, found an object"),
        "{text}"
    );
    assert!(!text.contains("its `type` is"), "{text}");
}

#[test]
fn map_params_take_the_new_limits_from_ron() {
    let text = rules_with(
        "level_change_cost: 10.0",
        "level_change_cost: 10.0, max_areas: 7, max_vertices: 99, max_file_bytes: 5000",
    );
    let r = Rules::from_str(&text, "rules.ron").expect("loads");
    assert_eq!(
        (
            r.file.map.max_areas,
            r.file.map.max_vertices,
            r.file.map.max_file_bytes
        ),
        (7, 99, 5000)
    );
    let e = parse_ron("(name: \"x\", areas: [])", "x.ron").map(|r| r.areas.len());
    assert_eq!(e.ok(), Some(0));
}

#[test]
fn nested_plural_betweens_ground_each_landmark_once() {
    // Each "between" of "between between ... the kitchen" grounds its one plural landmark once:
    // the trace grows by a constant per level, not doubling.
    let e = beliefnav_engine::Engine::new(
        beliefnav_engine::map::Map::load(
            concat!(env!("CARGO_MANIFEST_DIR"), "/../maps/spine.geojson").as_ref(),
            &crate::common::rules().file.map,
        )
        .unwrap(),
        crate::common::rules(),
    );
    let steps = |n: usize| {
        let phrase = format!("{}the kitchen", "between ".repeat(n));
        e.ground(&phrase).unwrap().trace.len()
    };
    let (a, b, c) = (steps(2), steps(6), steps(11));
    assert_eq!(b - a, (c - b) * 4 / 5, "{a} {b} {c}");
    assert!(c <= 3 * 11 + 2, "{c} steps for 11 nested betweens");
}
