//! `beliefnav check` and `beliefnav gen campus` from the command line.

use crate::common;

use common::{answered, beliefnav, run};

#[test]
fn check_fails_on_a_broken_map_and_points_into_it() {
    let (code, out, err) =
        run(beliefnav().args(["check", "--map", "tests/fixtures/check/broken.ron"]));
    assert_eq!(code, 1, "errors give a non-zero exit\n{err}");
    assert!(out.contains("errors"), "{out}");
    assert!(
        err.contains("broken.ron:"),
        "diagnostics name the file with line:col\n{err}"
    );
    assert!(err.contains("did you mean `room`?"), "{err}");
}

#[test]
fn check_passes_the_shipped_map_and_rules() {
    let (code, out, err) = run(beliefnav().args([
        "check",
        "--map",
        "maps/office.ron",
        "--rules",
        "rules/default.ron",
    ]));
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.trim(), "0 errors, 0 warnings", "{err}");
}

#[test]
fn check_needs_something_to_check() {
    let (code, _, err) = run(beliefnav().args(["check"]));
    assert_ne!(code, 0);
    assert!(err.contains("nothing to check"), "{err}");
}

/// `eval "the kitchen" --format json` with the shipped rules; the map comes after.
fn kitchen() -> assert_cmd::Command {
    let mut c = beliefnav();
    c.args([
        "eval",
        "rules/default.ron",
        "the kitchen",
        "--format",
        "json",
    ]);
    c
}

#[test]
fn generated_campus_loads_and_grounds() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("campus.ron");
    let (code, _, err) = run(beliefnav()
        .args(["gen", "campus", "--areas", "300", "--floors", "2", "-o"])
        .arg(&path));
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = run(beliefnav().args(["check", "--map"]).arg(&path));
    assert_eq!(code, 0, "{out}{err}");
    let v = answered(kitchen().arg("--map").arg(&path));
    assert_ne!(v["status"], "no_match", "{v}");
}

#[test]
fn imdf_labels_follow_the_chosen_language() {
    let base = [
        "eval",
        "rules/default.ron",
        "Leto",
        "--map",
        "maps/polymap-imdf",
        "--level",
        "Academic building №3:1",
        "--format",
        "json",
    ];
    let label = |extra: &[&str]| {
        let (code, out, err) = run(beliefnav().args(base).args(extra));
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        v["goal"]["label"].as_str().unwrap().to_string()
    };
    let en = label(&[]);
    let ru = label(&["--lang", "ru"]);
    assert!(en.contains("Leto"), "{en}");
    assert!(ru.contains("Лето"), "{ru}");
}

#[test]
fn eval_writes_an_svg_heatmap() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("goal.svg");
    let (code, _, err) = run(beliefnav()
        .args([
            "eval",
            "rules/default.ron",
            "the kitchen",
            "--map",
            "maps/office.ron",
            "--svg",
        ])
        .arg(&path));
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(
        svg.contains("<title>the kitchen</title>") && svg.contains("<circle"),
        "{}",
        &svg[..200.min(svg.len())]
    );
}

/// Basements are `--level -1`: the value is taken as a level, never as a flag, in every form.
#[test]
fn negative_levels_are_accepted_by_every_subcommand() {
    const MAP: &str = "tests/fixtures/basement.ron";
    for level in [["--level", "-1"].as_slice(), ["--level=-1"].as_slice()] {
        let (code, out, err) = run(beliefnav().args(["check", "--map", MAP]).args(level));
        assert_eq!(code, 0, "{out}{err}");
        let (code, out, err) = run(beliefnav()
            .args([
                "eval",
                "rules/default.ron",
                "the storage room",
                "--format",
                "json",
            ])
            .args(["--map", MAP])
            .args(level));
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["goal"]["id"], "B01", "{out}");
    }
    let queries = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(
        queries.path(),
        "{\"qid\": \"1\", \"text\": \"the storage room\", \"target\": \"B01\"}\n",
    )
    .unwrap();
    let (code, out, err) = run(beliefnav()
        .args([
            "bench",
            "--rules",
            "rules/default.ron",
            "--map",
            MAP,
            "--level",
            "-1",
        ])
        .arg(queries.path()));
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("100.0"),
        "the one query is a Top-1 hit:\n{out}"
    );
}

/// `--level` filters maps that are not IMDF too: the kitchen upstairs is not on the basement.
#[test]
fn a_level_filter_keeps_only_that_level_and_names_the_others() {
    const MAP: &str = "tests/fixtures/basement.ron";
    let v = answered(kitchen().args(["--map", MAP, "--level", "-1"]));
    assert_ne!(v["goal"]["id"], "G01", "level 0 is filtered out: {v}");
    let (code, _, err) = run(beliefnav().args(["check", "--map", MAP, "--level", "-2"]));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("unknown level `-2`"), "{err}");
    assert!(
        err.contains("`-1`") && err.contains("`0`"),
        "lists the levels: {err}"
    );
}
