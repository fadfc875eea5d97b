//! `beliefnav check`'s engine side: every map problem found at once with the right severity and a
//! span on the area's `id:`, the shipped maps and rules clean of errors, rule-file errors and
//! warnings pointing into the file.

use std::path::{Path, PathBuf};

use beliefnav_engine::check::{
    check_map_file, check_raw_map, check_rules_file, known_categories, Finding, Report, Severity,
};
use beliefnav_engine::map::RawArea;
use beliefnav_engine::rules::MapParams;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn root(rel: &str) -> PathBuf {
    Path::new(ROOT).join(rel)
}

fn check_map(rel: &str, level: Option<&str>) -> Report {
    check_map_file(
        &root(rel),
        level,
        &MapParams::default(),
        &known_categories(None),
    )
}

fn dump(report: &Report) -> String {
    report
        .findings
        .iter()
        .map(|f| {
            format!(
                "{:?} {} [{}] {:?} -> {:?}\n",
                f.severity,
                f.code,
                f.message,
                f.help,
                f.spanned_text()
            )
        })
        .collect()
}

/// The one finding with this code about this area.
fn one<'r>(report: &'r Report, code: &str, area: &str) -> &'r Finding {
    let hits: Vec<&Finding> = report
        .findings
        .iter()
        .filter(|f| f.code.ends_with(code) && f.area.as_deref() == Some(area))
        .collect();
    assert_eq!(hits.len(), 1, "{code} for `{area}`:\n{}", dump(report));
    hits[0]
}

fn spanned(f: &Finding) -> &str {
    f.spanned_text()
        .unwrap_or_else(|| panic!("no span for `{}`", f.message))
}

#[test]
fn broken_map_reports_every_problem_at_its_area() {
    let report = check_map("tests/fixtures/check/broken.ron", None);
    let text = std::fs::read_to_string(root("tests/fixtures/check/broken.ron")).unwrap();
    let all = dump(&report);

    let dup = one(&report, "duplicate_id", "101");
    assert_eq!(dup.severity, Severity::Error);
    assert_eq!(spanned(dup), r#"id: "101""#);
    assert!(
        dup.span.unwrap().offset() > text.find(r#"id: "101""#).unwrap(),
        "the second `101`"
    );

    let bow = one(&report, "self_intersection", "102");
    assert_eq!(bow.severity, Severity::Error);
    assert!(
        spanned(bow).contains("102") && bow.message.contains("crosses itself"),
        "{all}"
    );

    let overlap = report
        .findings
        .iter()
        .find(|f| f.code.ends_with("::overlap"))
        .expect(&all);
    assert_eq!(overlap.severity, Severity::Warning);
    assert!(
        overlap.message.contains("`103`")
            && overlap.message.contains("`104`")
            && overlap.message.contains("10.0 m²"),
        "{all}"
    );
    assert!(spanned(overlap).contains(overlap.area.as_deref().unwrap()));
    assert_eq!(
        report
            .findings
            .iter()
            .filter(|f| f.code.ends_with("::overlap"))
            .count(),
        1,
        "touching rooms do not overlap: {all}"
    );

    let loby = one(&report, "unknown_door_area", "hall");
    assert_eq!(loby.severity, Severity::Error);
    assert!(loby.message.contains("`loby`"), "{all}");
    assert!(
        loby.help
            .as_deref()
            .unwrap()
            .contains("did you mean `lobby`?"),
        "{all}"
    );
    assert!(spanned(loby).contains("loby"));

    let far = one(&report, "distant_door", "201");
    assert_eq!(far.severity, Severity::Warning);
    assert!(
        far.message.contains("m apart") && spanned(far).contains("201"),
        "{all}"
    );

    let lone = one(&report, "unreachable", "202");
    assert_eq!(lone.severity, Severity::Warning);
    assert!(
        lone.message.contains("`202`") && lone.message.contains("start `lobby`"),
        "{all}"
    );
    assert_eq!(spanned(lone), r#"id: "202""#);
    assert_eq!(
        report
            .findings
            .iter()
            .filter(|f| f.code.ends_with("unreachable"))
            .count(),
        1,
        "{all}"
    );

    let typo = one(&report, "unknown_category", "105");
    assert_eq!(typo.severity, Severity::Warning);
    assert!(
        typo.message.contains("`rooom`")
            && typo
                .help
                .as_deref()
                .unwrap()
                .contains("did you mean `room`?"),
        "{all}"
    );
    assert_eq!(spanned(typo), r#"id: "105""#);

    let uuid = "6f1c2a9e-0d4b-4c55-9a0e-2b7f5d3c8e11";
    let mute = one(&report, "no_words", uuid);
    assert!(
        mute.severity == Severity::Warning && spanned(mute).contains(uuid),
        "{all}"
    );
    assert!(
        !report
            .findings
            .iter()
            .any(|f| f.code.ends_with("no_words") && f.area.as_deref() != Some(uuid)),
        "room numbers are words: {all}"
    );

    assert!(report.has_errors());
    assert_eq!(report.errors().count(), 3, "{all}");
    assert_eq!(
        report.summary(),
        format!("3 errors, {} warnings", report.warnings().count())
    );
}

#[test]
fn findings_render_with_their_source() {
    let report = check_map("tests/fixtures/check/broken.ron", None);
    let dup = one(&report, "duplicate_id", "101");
    let mut out = String::new();
    miette::NarratableReportHandler::new()
        .render_report(&mut out, dup)
        .unwrap();
    assert!(
        out.contains("duplicate area id `101`")
            && out.contains("used again here")
            && out.contains("rename one"),
        "{out}"
    );
    assert!(out.contains("beliefnav::check::duplicate_id"), "{out}");
}

#[test]
fn messages_are_lowercase() {
    let report = check_map("tests/fixtures/check/broken.ron", None);
    for f in &report.findings {
        let first = f.message.chars().next().unwrap();
        assert!(!first.is_uppercase(), "{}", f.message);
        assert!(
            f.help.is_some(),
            "every finding says how to fix it: {}",
            f.message
        );
    }
}

#[test]
fn shipped_maps_have_no_errors() {
    for (rel, level) in [("maps/office.ron", None), ("maps/spine.geojson", None)] {
        let report = check_map(rel, level);
        assert!(!report.has_errors(), "{rel}:\n{}", dump(&report));
        eprintln!("{rel}: {}\n{}", report.summary(), dump(&report));
    }
}

#[test]
fn polymap_imdf_level_checks() {
    let report = check_map("maps/polymap-imdf", Some("Academic building №3:1"));
    eprintln!("imdf: {}\n{}", report.summary(), dump(&report));
    assert!(!report.has_errors(), "{}", dump(&report));
    let bad_level = check_map("maps/polymap-imdf", Some("no such level"));
    assert!(
        bad_level.has_errors() && bad_level.findings.len() == 1,
        "{}",
        dump(&bad_level)
    );
}

#[test]
fn load_errors_become_one_finding_with_a_span() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.ron");
    std::fs::write(
        &path,
        "(name: \"x\", areas: [(id: \"a\", category: \"room\", polygon: [(0.0, 0.0)], colour: 3)])",
    )
    .unwrap();
    let report = check_map_file(&path, None, &MapParams::default(), &known_categories(None));
    assert_eq!(report.findings.len(), 1, "{}", dump(&report));
    let f = &report.findings[0];
    assert!(
        f.is_error() && f.code == "beliefnav::map::syntax",
        "{}",
        dump(&report)
    );
    assert!(spanned(f).contains("colour"), "{}", dump(&report));
    let missing = check_map_file(
        &dir.path().join("nope.ron"),
        None,
        &MapParams::default(),
        &[],
    );
    assert!(missing.has_errors() && missing.findings[0].span.is_none());
}

#[test]
fn raw_maps_without_doors_use_shared_walls() {
    let rect = |x0: f64, x1: f64| vec![(x0, 0.0), (x1, 0.0), (x1, 4.0), (x0, 4.0)];
    let mut raw = beliefnav_engine::map::RawMap {
        robot_frame: None,
        name: "t".into(),
        north: 90.0,
        georef: None,
        start: None,
        areas: vec![],
        doors: vec![],
    };
    raw.areas = vec![
        RawArea::new("1", "room", rect(0.0, 4.0)),
        RawArea::new("2", "room", rect(4.0, 8.0)),
        RawArea::new("3", "room", rect(9.0, 12.0)),
    ];
    raw.areas.push(RawArea::new(
        "4",
        "room",
        vec![(0.0, 0.0), (f64::NAN, 1.0), (1.0, 1.0)],
    ));
    raw.areas.push(RawArea::new(
        "5",
        "room",
        vec![(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)],
    ));
    let report = check_raw_map(&raw, &MapParams::default(), &known_categories(None));
    let all = dump(&report);
    assert!(
        one(&report, "non_finite", "4").is_error() && one(&report, "degenerate", "5").is_error(),
        "{all}"
    );
    let lone = one(&report, "unreachable", "3");
    assert!(
        lone.message.contains("largest connected group")
            && lone
                .help
                .as_deref()
                .unwrap()
                .contains("no doors are listed"),
        "{all}"
    );
    assert!(lone.span.is_none());
}

#[test]
fn an_area_inside_another_is_nested_not_overlapping() {
    let rect = |x0: f64, y0: f64, x1: f64, y1: f64| vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
    let mut wing = RawArea::new("wing", "area", rect(0.0, 0.0, 20.0, 10.0));
    wing.name = Some("east wing".into());
    let room = RawArea::new("7", "room", rect(2.0, 2.0, 6.0, 6.0));
    let raw = beliefnav_engine::map::RawMap {
        robot_frame: None,
        name: "t".into(),
        north: 90.0,
        georef: None,
        start: None,
        areas: vec![wing, room],
        doors: vec![],
    };
    let report = check_raw_map(&raw, &MapParams::default(), &known_categories(None));
    let nested = one(&report, "nested", "7");
    assert!(
        nested.message.contains("inside area `wing`") && nested.message.contains("16.0 m²"),
        "{}",
        dump(&report)
    );
    assert!(
        !report
            .findings
            .iter()
            .any(|f| f.code.ends_with("::overlap")),
        "{}",
        dump(&report)
    );
}

#[test]
fn a_zone_holding_many_areas_is_one_finding() {
    let rect = |x0: f64, y0: f64, x1: f64, y1: f64| vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
    let mut areas = vec![RawArea::new(
        "concourse",
        "area",
        rect(0.0, 0.0, 40.0, 10.0),
    )];
    for k in 0..3 {
        let x = 2.0 + 10.0 * k as f64;
        areas.push(RawArea::new(
            format!("shop{k}"),
            "room",
            rect(x, 2.0, x + 4.0, 6.0),
        ));
    }
    let raw = beliefnav_engine::map::RawMap {
        robot_frame: None,
        name: "t".into(),
        north: 90.0,
        start: None,
        areas,
        doors: vec![],
        georef: None,
    };
    let report = check_raw_map(&raw, &MapParams::default(), &known_categories(None));
    let nested: Vec<_> = report
        .findings
        .iter()
        .filter(|f| f.code.ends_with("::nested"))
        .collect();
    assert_eq!(nested.len(), 1, "{}", dump(&report));
    let m = &nested[0].message;
    assert!(
        m.contains("3 areas") && m.contains("`shop2`") && m.contains("`concourse`"),
        "{m}"
    );
}

/// rules/default.ron with `edit` applied, written to a temporary file.
fn edited_rules(edit: impl Fn(String) -> String) -> (tempfile::TempDir, PathBuf) {
    let text = std::fs::read_to_string(root("rules/default.ron")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rules.ron");
    std::fs::write(&path, edit(text)).unwrap();
    (dir, path)
}

#[test]
fn default_rules_have_no_errors() {
    let report = check_rules_file(&root("rules/default.ron"));
    eprintln!("rules/default.ron: {}\n{}", report.summary(), dump(&report));
    assert!(!report.has_errors(), "{}", dump(&report));
}

#[test]
fn unknown_rule_key_suggests_the_right_one() {
    let (_dir, path) = edited_rules(|t| t.replacen("temperature:", "tempratur:", 1));
    let report = check_rules_file(&path);
    assert_eq!(report.findings.len(), 1, "{}", dump(&report));
    let f = &report.findings[0];
    assert!(
        f.is_error()
            && f.help
                .as_deref()
                .unwrap()
                .contains("did you mean `temperature`?"),
        "{}",
        dump(&report)
    );
    assert!(spanned(f).contains("tempratur"), "{}", dump(&report));
    assert!(
        f.message.contains(": unexpected field named `tempratur`"),
        "{}",
        f.message
    );
}

#[test]
fn bad_rule_values_point_at_the_key() {
    let (_dir, path) = edited_rules(|t| t.replacen("rho: 0.15", "rho: -0.15", 1));
    let report = check_rules_file(&path);
    let f = &report.findings[0];
    assert!(
        f.is_error() && f.code == "beliefnav::rules::value" && f.message.contains("updates.rho"),
        "{}",
        dump(&report)
    );
    assert_eq!(spanned(f), "rho: -0.15");
    let (_dir, path) = edited_rules(|t| t.replacen("\"near\": 1.0", "\"near\": 0.0", 1));
    let report = check_rules_file(&path);
    assert_eq!(
        spanned(&report.findings[0]),
        "\"near\"",
        "{}",
        dump(&report)
    );
    let (_dir, path) = edited_rules(|t| {
        t.replacen(
            "default_matcher: \"auto\"",
            "default_matcher: \"lexcal\"",
            1,
        )
    });
    let report = check_rules_file(&path);
    assert_eq!(
        spanned(&report.findings[0]),
        "default_matcher: \"lexcal\"",
        "{}",
        dump(&report)
    );
}

#[test]
fn phrase_in_two_relation_classes_is_a_conflict() {
    let (_dir, path) = edited_rules(|t| {
        t.replacen("\"near\": 1.0,", "\"hard by\": 0.7, \"near\": 1.0,", 1)
            .replacen("across: [", "across: [\"Hard by\", ", 1)
    });
    let report = check_rules_file(&path);
    let text = std::fs::read_to_string(&path).unwrap();
    let hits: Vec<&Finding> = report
        .findings
        .iter()
        .filter(|f| f.code.ends_with("phrase_conflict") && f.message.contains("hard by"))
        .collect();
    assert_eq!(hits.len(), 1, "{}", dump(&report));
    let f = hits[0];
    assert!(f.severity == Severity::Warning && !report.has_errors());
    assert!(
        f.message.contains("`hard by`")
            && f.message.contains("proximity")
            && f.message.contains("across"),
        "{}",
        f.message
    );
    assert_eq!(spanned(f), "\"Hard by\"");
    assert!(
        f.span.unwrap().offset() > text.find("across: [").unwrap(),
        "the later occurrence"
    );
}

#[test]
fn synonym_in_two_groups_is_a_warning() {
    let (_dir, path) = edited_rules(|t| {
        t.replacen(
            "[\"elevator\", \"lift\"]",
            "[\"elevator\", \"lift\", \"Stairwells\"]",
            1,
        )
    });
    let report = check_rules_file(&path);
    let f = report
        .findings
        .iter()
        .find(|f| f.code.ends_with("synonym_twice"))
        .unwrap_or_else(|| panic!("{}", dump(&report)));
    assert!(
        f.message.contains("`Stairwells`")
            && f.message.contains("`stairs`")
            && f.message.contains("`elevator`"),
        "{}",
        f.message
    );
    assert_eq!(spanned(f), "\"Stairwells\"");
}

#[test]
fn unreadable_rules_file_is_an_error() {
    let report = check_rules_file(Path::new("/nonexistent/rules.ron"));
    assert!(report.has_errors() && report.findings[0].message.contains("cannot read"));
}

#[test]
fn truncated_and_garbage_files_never_panic() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = [
        ("tests/fixtures/check/broken.ron", "ron"),
        ("maps/spine.geojson", "geojson"),
        ("rules/default.ron", "rules"),
    ];
    for (rel, kind) in inputs {
        // A missing fixture is a broken test, not a passing one.
        let bytes = std::fs::read(root(rel)).unwrap_or_else(|e| panic!("fixture {rel}: {e}"));
        let step = (bytes.len() / 60).max(1);
        for cut in (0..bytes.len()).step_by(step) {
            let ext = if kind == "rules" { "ron" } else { kind };
            let path = dir.path().join(format!("cut.{ext}"));
            std::fs::write(&path, &bytes[..cut]).unwrap();
            let report = match kind {
                "rules" => check_rules_file(&path),
                _ => check_map_file(&path, None, &MapParams::default(), &known_categories(None)),
            };
            // A truncated rule file never loads; a truncated map may (doors cut off).
            assert!(kind != "rules" || report.has_errors(), "{rel} cut at {cut}");
            for f in &report.findings {
                // A finding says something and, when it points into the file, points inside it.
                assert!(!f.message.is_empty(), "{rel} cut at {cut}: {f:?}");
                if let Some(span) = f.span {
                    assert!(
                        span.offset() + span.len() <= cut.max(1) + 1,
                        "{rel} cut at {cut}: {f:?}"
                    );
                }
            }
        }
    }
    let weird = [
        "(name: \"w\", north: inf, areas: [])",
        "(name: \"w\", areas: [(id: \"\", category: \"\", polygon: [])], doors: [(\"\", \"\")])",
        "(name: \"w\", start: Some(\"x\"), areas: [(id: \"a\", category: \"room\", polygon: [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)], holes: [[(-1.0, -1.0), (2.0, -1.0), (2.0, 2.0), (-1.0, 2.0)]])], doors: [(\"a\", \"a\"), (\"a\", \"b\"), (\"a\", \"a\")])",
    ];
    for text in weird {
        let path = dir.path().join("weird.ron");
        std::fs::write(&path, text).unwrap();
        let report = check_map_file(&path, None, &MapParams::default(), &known_categories(None));
        assert!(report.has_errors(), "{text}: {}", dump(&report));
    }
}

#[test]
fn a_misspelt_relation_of_the_rule_file_suggests_the_right_one() {
    let (_dir, path) = edited_rules(|t| {
        t.replacen(
            "relations: {",
            "relations: { \"on the doorstep of\": Outsid,",
            1,
        )
    });
    let report = check_rules_file(&path);
    assert_eq!(report.findings.len(), 1, "{}", dump(&report));
    let f = &report.findings[0];
    assert!(
        f.is_error()
            && f.help
                .as_deref()
                .unwrap()
                .contains("did you mean `Outside`?"),
        "{}",
        dump(&report)
    );
    assert!(spanned(f).contains("Outsid"), "{}", dump(&report));
}
