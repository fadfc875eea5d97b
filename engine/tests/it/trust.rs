//! Answers a person would call wrong, and inputs that used to blow up (issue 25): a level word
//! dropped, OSM places never loaded, a question over hopeless matches, `ok` with no plan and no
//! reason, the index's own tokens shown to people, rule values that switch features off.
#![allow(clippy::result_large_err)] // helpers return RulesError/MapError, which carry the file text

use beliefnav_engine::map::osm::parse_osm_with_warnings;
use beliefnav_engine::map::{Map, RawArea, RawMap};
use beliefnav_engine::result::Status;
use beliefnav_engine::rules::{Rules, RulesError};
use beliefnav_engine::Engine;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn rules() -> std::sync::Arc<Rules> {
    crate::common::rules()
}

fn engine(map: &str) -> Engine {
    let rules = rules();
    let map = Map::load(format!("{ROOT}/maps/{map}").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

#[test]
fn a_level_with_nothing_of_the_kind_is_not_answered_ok_elsewhere() {
    let e = engine("berlin-hbf.osm");
    for phrase in ["the toilets on level 1", "McDonald's on level 1"] {
        let g = e
            .ground(beliefnav_engine::Query::new(phrase).keep_steps())
            .unwrap();
        let steps = g.step_beliefs.clone();
        assert_ne!(g.status, Status::Ok, "{phrase}: {:?}", g.goal);
        assert!(
            g.ignored
                .iter()
                .any(|i| i.text.contains("level 1") && i.reason.contains("on that level")),
            "{phrase}: {:?}",
            g.ignored
        );
        let why = beliefnav_engine::explain::explain(&e.map, &g, &steps);
        assert!(!why.contains("kept only"), "{phrase}: {why}");
        assert!(
            why.contains("found no area of the kind asked for on that level"),
            "{why}"
        );
    }
    // Where the kind is on that level, the level still decides, and the answer is ok.
    let g = e.ground("the toilets on level 0").unwrap();
    let goal = g.goal.unwrap();
    let at = &e.map.areas[e.map.index_of(&goal.id).unwrap()];
    assert_eq!((g.status, at.level.as_deref()), (Status::Ok, Some("0")));
}

#[test]
fn berlin_station_pharmacy_and_atms_are_loaded_and_skips_are_said() {
    let text = std::fs::read_to_string(format!("{ROOT}/maps/berlin-hbf.osm")).unwrap();
    let (raw, warnings) = parse_osm_with_warnings(&text, "berlin-hbf").unwrap();
    // The building the areas are in, not the neighbour listed first.
    assert_eq!(raw.name, "Berlin Hauptbahnhof");
    let by_id = |id: &str| raw.areas.iter().find(|a| a.id == id);
    let pharmacy = by_id("Apotheke im Berliner Hauptbahnhof").expect("the pharmacy is an area");
    assert_eq!(
        (pharmacy.subcategory.as_deref(), pharmacy.level.as_deref()),
        (Some("pharmacy"), Some("1"))
    );
    let atms = raw
        .areas
        .iter()
        .filter(|a| a.subcategory.as_deref() == Some("atm"))
        .count();
    assert!(atms >= 3, "{atms} ATMs");
    // A restaurant's `ref` ("Berlin 4") is its branch number, not its id.
    assert!(by_id("Vapiano").is_some() && by_id("Berlin 4").is_none());
    // What was left out is said by tag, with counts.
    assert!(
        warnings
            .iter()
            .any(|w| w.starts_with("skipped ") && w.contains("`amenity=bench`")),
        "{warnings:#?}"
    );
    let rules = rules();
    let e = Engine::new(Map::from_raw(raw, &rules.file.map).unwrap(), rules);
    let g = e.ground("the pharmacy").unwrap();
    assert_eq!(
        g.goal.map(|g| g.id).as_deref(),
        Some("Apotheke im Berliner Hauptbahnhof")
    );
}

#[test]
fn a_number_no_area_has_is_no_match_not_a_question() {
    let e = engine("office.ron");
    let g = e.ground("room 999").unwrap();
    assert_eq!(g.status, Status::NoMatch, "{:?}", g.question);
    assert!(g.goal.is_none() && g.options.is_empty());
    let q = g.question.unwrap();
    assert!(q.contains("no area matches `999`"), "{q}");
    // The numbered room is still found.
    let g = e.ground("room 124").unwrap();
    assert_eq!(g.goal.unwrap().id, "124");
}

/// Six areas alike: the question offers at most five, says how many more, and every offered
/// option is one of the tied areas (the tie is read from the whole belief, not the top k).
#[test]
fn a_wide_tie_asks_about_a_bounded_number_and_says_how_many_more() {
    let areas: Vec<RawArea> = (0..7)
        .map(|k| {
            let x = 4.0 * k as f64;
            let mut a = RawArea::new(
                format!("b{k}"),
                "shop",
                vec![(x, 0.0), (x + 4.0, 0.0), (x + 4.0, 4.0), (x, 4.0)],
            );
            a.subcategory = Some(if k < 6 { "bakery" } else { "florist" }.into());
            a
        })
        .collect();
    let raw = RawMap {
        robot_frame: None,
        name: "bakeries".into(),
        north: 90.0,
        georef: None,
        start: None,
        areas,
        doors: vec![],
    };
    let rules = rules();
    let e = Engine::new(Map::from_raw(raw, &rules.file.map).unwrap(), rules);
    let g = e.ground("the bakery").unwrap();
    assert_eq!(g.status, Status::Ambiguous);
    assert_eq!(g.options.len(), beliefnav_engine::MAX_OPTIONS);
    assert!(g.options.iter().all(|o| o != "b6"), "{:?}", g.options);
    let q = g.question.unwrap();
    assert!(
        q.contains("(6 areas fit about equally)") && q.contains("or the one other?"),
        "{q}"
    );
}

#[test]
fn ok_without_a_plan_says_why() {
    // No start area on an OSM map: the answer is ok and says why there is no plan.
    let e = engine("berlin-hbf.osm");
    let g = e.ground("the optician").unwrap();
    assert_eq!(g.status, Status::Ok);
    assert!(
        g.no_plan
            .as_deref()
            .is_some_and(|w| w.contains("no start area")),
        "{:?}",
        g.no_plan
    );
    // With a start that no door path joins to the goal: the levels are named.
    let mut a = RawArea::new(
        "a",
        "room",
        vec![(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)],
    );
    a.level = Some("0".into());
    let mut b = RawArea::new(
        "lab",
        "lab",
        vec![(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)],
    );
    b.level = Some("1".into());
    let raw = RawMap {
        robot_frame: None,
        name: "two floors".into(),
        north: 90.0,
        georef: None,
        start: Some("a".into()),
        areas: vec![a, b],
        doors: vec![],
    };
    let rules = rules();
    let e = Engine::new(Map::from_raw(raw, &rules.file.map).unwrap(), rules);
    let g = e.ground("the lab").unwrap();
    assert_eq!(g.status, Status::Ok);
    assert!(e.plan(&g, None, Default::default()).unwrap().is_none());
    let why = g.no_plan.unwrap();
    assert!(
        why.contains("no door path") && why.contains("level `1`"),
        "{why}"
    );
    // A plan that exists leaves no reason behind.
    let office = engine("office.ron");
    assert!(office.ground("room 124").unwrap().no_plan.is_none());
}

#[test]
fn questions_and_traces_show_the_words_written_not_index_tokens() {
    let e = engine("office.ron");
    let leak = |s: &str| s.contains('@') || s.contains('=');
    for phrase in [
        "the coffee shop near the north exit",
        "the break room by the north exit",
        "the cafeteria west of the north exit",
    ] {
        let g = e.ground(phrase).unwrap();
        if let Some(q) = &g.question {
            assert!(!leak(q), "{phrase}: {q}");
        }
        for w in &g.unmatched {
            assert!(!leak(w), "{phrase}: {w}");
        }
        for t in &g.trace {
            for w in &t.words {
                assert!(!leak(&w.word), "{phrase}: {}", w.word);
                for (m, _) in &w.matched {
                    assert!(!leak(m), "{phrase}: {m}");
                }
            }
        }
    }
}

fn rules_with(edit: impl Fn(&str) -> String) -> Result<Rules, RulesError> {
    let text = std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap();
    Rules::from_str(&edit(&text), "edited.ron")
}

#[test]
fn rule_values_that_switch_features_off_are_refused() {
    let cases: [(&str, &str, &str); 12] = [
        (
            "\"east west\": 0.0",
            "\"east west\": NaN",
            "vocabulary.orientations",
        ),
        (
            "\"on your left\": 90.0",
            "\"on your left\": inf",
            "vocabulary.egocentric",
        ),
        (
            "min_similarity: 0.3",
            "min_similarity: NaN",
            "kinds.min_similarity",
        ),
        (
            "min_similarity: 0.3",
            "min_similarity: 2.0",
            "kinds.min_similarity",
        ),
        (
            "min_similarity: 0.3",
            "min_similarity: inf",
            "kinds.min_similarity",
        ),
        (
            "\"upstairs\": 1",
            "\"upstairs\": 0",
            "vocabulary.level_steps",
        ),
        ("epsilon: 0.001", "epsilon: 1e308", "updates.epsilon"),
        ("epsilon: 0.001", "epsilon: 0.9", "updates.epsilon"),
        // The `ok` gates of phrase-level matching, and a model's own calibration (the error
        // points at the model's key).
        (
            "ok_similarity: 1.0",
            "ok_similarity: 1.5",
            "kinds.ok_similarity",
        ),
        (
            "ok_probability: 1.0",
            "ok_probability: -0.1",
            "kinds.ok_probability",
        ),
        (
            "\"all-MiniLM-L6-v2\": (temperature: 0.",
            "\"all-MiniLM-L6-v2\": (temperature: -0.",
            "kinds.models[\"all-MiniLM-L6-v2\"]",
        ),
        (
            // The section's is 1.0: the first `0.` is the model's.
            "ok_similarity: 0.",
            "ok_similarity: 9.",
            "kinds.models[\"all-MiniLM-L6-v2\"]",
        ),
    ];
    for (from, to, name) in cases {
        let r = rules_with(|t| {
            assert!(t.contains(from), "rules/default.ron has `{from}`");
            t.replacen(from, to, 1)
        });
        match r {
            Err(RulesError::Value {
                name: got, span, ..
            }) => {
                assert!(got.starts_with(name), "{to}: {got}");
                assert!(span.is_some(), "{to}: the error points into the file");
            }
            Err(e) => panic!("{to}: {e}"),
            Ok(_) => panic!("`{to}` loads"),
        }
    }
}

#[test]
fn a_duplicated_vocabulary_key_is_refused_with_its_place() {
    let r = rules_with(|t| {
        t.replacen(
            "\"east west\": 0.0",
            "\"east west\": 0.0, \"east west\": 45.0",
            1,
        )
    });
    let Err(RulesError::Syntax { message, .. }) = r else {
        panic!("a duplicated key loads");
    };
    assert!(message.contains("`east west` appears twice"), "{message}");
    let line = std::fs::read_to_string(format!("{ROOT}/rules/default.ron"))
        .unwrap()
        .lines()
        .position(|l| l.contains("\"east west\": 0.0"))
        .unwrap()
        + 1;
    assert!(message.contains(&format!("first at {line}:")), "{message}");
    // `check --rules` reports it, at the second key.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dup.ron");
    let text = std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap();
    std::fs::write(
        &path,
        text.replacen("\"upstairs\": 1,", "\"upstairs\": 1, \"upstairs\": 2,", 1),
    )
    .unwrap();
    let report = beliefnav_engine::check::check_rules_file(&path);
    let found: Vec<_> = report.errors().collect();
    assert!(
        found.len() == 1
            && found[0].message.contains("`upstairs` appears twice")
            && found[0].span.is_some(),
        "{found:?}"
    );
}

fn square(id: &str, category: &str, x: f64, y: f64, side: f64) -> RawArea {
    RawArea::new(
        id,
        category,
        vec![(x, y), (x + side, y), (x + side, y + side), (x, y + side)],
    )
}

fn raw_of(areas: Vec<RawArea>) -> RawMap {
    RawMap {
        robot_frame: None,
        name: "probe".into(),
        north: 90.0,
        georef: None,
        start: None,
        areas,
        doors: vec![],
    }
}

/// 2,000 copies of one square used to store every pair of them as neighbours and as a door
/// (2 GB at 5,000; `check` wrote one warning per pair, 20 MB at 2,000): now one error each.
#[test]
fn areas_drawn_on_top_of_one_another_are_refused_not_paired() {
    use beliefnav_engine::check::{check_raw_map, known_categories};
    use beliefnav_engine::rules::MapParams;
    let raw = raw_of(
        (0..2000)
            .map(|i| square(&format!("a{i}"), "room", 0.0, 0.0, 1.0))
            .collect(),
    );
    let params = MapParams::default();
    let e = Map::from_raw(raw.clone(), &params).err().expect("refused");
    assert!(e.to_string().contains("drawn on top of one another"), "{e}");
    let report = check_raw_map(&raw, &params, &known_categories(None));
    let errors: Vec<_> = report.errors().collect();
    assert_eq!(errors.len(), 1, "{}", report.summary());
    assert_eq!(errors[0].code, "beliefnav::check::stacked");
    assert!(
        report.findings.len() < 10,
        "{} findings",
        report.findings.len()
    );
    // A floor of 60 x 60 squares side by side is far from the bound and loads.
    let grid: Vec<RawArea> = (0..3600)
        .map(|k| {
            square(
                &format!("s{k}"),
                "room",
                (k % 60) as f64,
                (k / 60) as f64,
                1.0,
            )
        })
        .collect();
    assert!(Map::from_raw(raw_of(grid), &params).is_ok());
}

/// A stairwell drawn once per level joins each level to the next: one link per level, not
/// one per pair of its copies (6,000 levels took 1.6 GB), and the top is still reachable.
#[test]
fn stacked_stairs_link_each_level_to_the_next() {
    let n = 300;
    let areas: Vec<RawArea> = (0..n)
        .map(|k| {
            let mut a = square(&format!("s{k}"), "stairs", 0.0, 0.0, 3.0);
            a.level = Some(k.to_string());
            a
        })
        .collect();
    let rules = rules();
    let map = Map::from_raw(raw_of(areas), &rules.file.map).unwrap();
    assert_eq!(map.doors.len(), n - 1);
    let e = Engine::new(map, rules);
    let plan = e
        .plan_between(0, n - 1, Default::default())
        .expect("the top floor is reachable");
    assert_eq!(plan.areas.len(), n);
}

/// An area of 4,000 parts took 26 s to find its goal point (every candidate measured against
/// every part): the goal is still inside the area, and found.
#[test]
fn an_area_of_thousands_of_parts_gets_a_goal_inside_it() {
    let mut big = square("big", "room", 0.0, 0.0, 1.0);
    big.parts = (1..4000)
        .map(|i| {
            let (x, y) = ((2 * i % 200) as f64, (2 * (i / 100)) as f64);
            vec![(x, y), (x + 1.0, y), (x + 1.0, y + 1.0), (x, y + 1.0)]
        })
        .collect();
    let map = Map::from_raw(raw_of(vec![big]), &rules().file.map).unwrap();
    let a = &map.areas[0];
    assert!(map.contains(0, &a.goal), "{:?}", a.goal);
    assert_eq!(a.shapes.len(), 4000);
}

#[test]
fn names_longer_than_the_limit_are_refused() {
    use beliefnav_engine::map::MAX_NAME_CHARS;
    let params = rules().file.map.clone();
    let named = |n: usize| {
        let mut a = square("a", "room", 0.0, 0.0, 1.0);
        a.name = Some("x".repeat(n));
        Map::from_raw(raw_of(vec![a]), &params)
    };
    assert!(named(MAX_NAME_CHARS).is_ok());
    let e = named(MAX_NAME_CHARS + 1).err().expect("refused");
    assert!(e.to_string().contains("at most 1000"), "{e}");
    // The message does not repeat the name.
    assert!(e.to_string().len() < 300, "{} bytes", e.to_string().len());
}

/// A level range of huge integers panicked (capacity overflow); a list of 200 levels is cut
/// to 64 with a warning, like a range wider than 50 is read as its two ends.
#[test]
fn osm_level_ranges_and_lists_are_bounded_and_said() {
    let huge = "-9223372036854775808-9223372036854775807";
    let way = |levels: &str| {
        format!(
            r#"<osm><node id="1" lat="52" lon="13"/><node id="2" lat="52" lon="13.0001"/>
            <node id="3" lat="52.0001" lon="13.0001"/><way id="7"><nd ref="1"/><nd ref="2"/>
            <nd ref="3"/><nd ref="1"/><tag k="indoor" v="room"/>{levels}</way></osm>"#
        )
    };
    let (raw, warnings) = parse_osm_with_warnings(
        &way(&format!(
            r#"<tag k="level" v="{huge}"/><tag k="repeat_on" v="{huge}"/>"#
        )),
        "t",
    )
    .unwrap();
    assert_eq!(raw.areas.len(), 2);
    assert!(
        warnings.iter().any(|w| w.contains("two ends")),
        "{warnings:?}"
    );
    let list: Vec<String> = (0..200).map(|i| i.to_string()).collect();
    let (raw, warnings) = parse_osm_with_warnings(
        &way(&format!(r#"<tag k="level" v="{}"/>"#, list.join(";"))),
        "t",
    )
    .unwrap();
    assert_eq!(raw.areas.len(), 64);
    assert!(
        warnings.iter().any(|w| w.contains("136 more left out")),
        "{warnings:?}"
    );
}

/// Every unit on a level `level.geojson` does not have: the error says that, not that the map
/// has no coordinates to centre the projection on.
#[test]
fn imdf_units_all_on_unknown_levels_say_so() {
    let dir = tempfile::tempdir().unwrap();
    let src = std::path::Path::new(ROOT).join("maps/polymap-imdf");
    for f in std::fs::read_dir(&src).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, dir.path().join(f.file_name().unwrap())).unwrap();
    }
    let unit = dir.path().join("unit.geojson");
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&unit).unwrap()).unwrap();
    for f in doc["features"].as_array_mut().unwrap() {
        f["properties"]["level_id"] = "no-such-level".into();
    }
    std::fs::write(&unit, doc.to_string()).unwrap();
    let e = Map::load(dir.path(), &rules().file.map)
        .err()
        .expect("refused");
    let text = e.to_string();
    assert!(
        text.contains("is on a level of `level.geojson`") && text.contains("no-such-level"),
        "{text}"
    );
}
