//! `beliefnav eval --embedder minilm` with the real model: run `scripts/fetch-model.sh` once
//! before these tests.

use std::path::PathBuf;

use assert_cmd::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The folder fetch-model.sh fills by default (the same rule as `ModelDir::default_path`).
pub(crate) fn model_dir() -> PathBuf {
    let var = |n: &str| {
        std::env::var_os(n)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    var("BELIEFNAV_MODEL_DIR")
        .or_else(|| var("XDG_CACHE_HOME").map(|c| c.join("beliefnav/minilm")))
        .or_else(|| var("HOME").map(|h| h.join(".cache/beliefnav/minilm")))
        .expect("HOME is set")
}

fn beliefnav(cache_home: &std::path::Path) -> Command {
    let mut cmd = Command::cargo_bin("beliefnav").unwrap();
    // The map embeddings go to a fresh cache, not the user's.
    cmd.current_dir(ROOT)
        .env("XDG_CACHE_HOME", cache_home)
        .env_remove("BELIEFNAV_MODEL_DIR");
    cmd
}

#[test]
fn eval_with_minilm_matches_by_meaning() {
    let cache = tempfile::tempdir().unwrap();
    let model = model_dir();
    let out = urinal_output(
        cache.path(),
        None,
        &[
            "--embedder",
            "minilm",
            "--model-dir",
            model.to_str().unwrap(),
        ],
    );
    let g: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    assert_eq!(g["matcher"], "minilm");
    // Two restrooms match `urinal`: ok (exit 0) or ambiguous (exit 4), nothing else.
    let code = match g["status"].as_str() {
        Some("ok") => 0,
        Some("ambiguous") => 4,
        other => panic!("status {other:?}: {g:#}"),
    };
    assert_eq!(
        out.status.code(),
        Some(code),
        "{g:#} {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let goal = g["goal"]["id"].as_str().unwrap_or_default();
    assert!(goal == "wc-m" || goal == "wc-w", "{g:#}");
    let word = g["trace"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|t| t["words"].as_array().cloned().unwrap_or_default())
        .find(|w| w["word"] == "urinal")
        .expect("a word match for `urinal`");
    assert_eq!(word["matched"][0][0], "restroom", "{word}");
    // The map's embeddings were stored in the cache given through XDG_CACHE_HOME.
    let stored = std::fs::read_dir(cache.path().join("beliefnav/embeddings"))
        .unwrap()
        .count();
    assert_eq!(stored, 1);
}

#[test]
fn minilm_without_the_model_names_the_fetch_command() {
    let cache = tempfile::tempdir().unwrap();
    let missing = cache.path().join("nowhere");
    let out = beliefnav(cache.path())
        .args([
            "eval",
            "rules/default.ron",
            "the kitchen",
            "--map",
            "maps/office.ron",
            "--embedder",
            "minilm",
            "--model-dir",
        ])
        .arg(&missing)
        .assert()
        .failure()
        .get_output()
        .stderr
        .clone();
    let err = String::from_utf8_lossy(&out);
    assert!(err.contains("scripts/fetch-model.sh"), "{err}");
}

#[test]
fn bench_phrase_readings_list_every_kind_for_calibration() {
    let cache = tempfile::tempdir().unwrap();
    let queries = cache.path().join("q.jsonl");
    std::fs::write(
        &queries,
        concat!(
            r#"{"qid": "a", "text": "the machine room", "target": "116"}"#,
            "\n",
            r#"{"qid": "b", "text": "the conference room next to the xerox", "target": "210"}"#,
            "\n",
            r#"{"qid": "c", "text": "the kitchen"}"#,
            "\n"
        ),
    )
    .unwrap();
    let bench = |extra: &[&str]| {
        let out = beliefnav(cache.path())
            .args([
                "bench",
                "--rules",
                "rules/default.ron",
                "--map",
                "maps/spine.geojson",
                "--format",
                "json",
                "--embedder",
                "minilm",
                "--model-dir",
            ])
            .arg(model_dir())
            .arg(&queries)
            .args(extra)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter(|l| l.starts_with("{\"qid\""))
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        lines
    };
    // Without the flag the lines are as before.
    assert!(bench(&[]).iter().all(|l| l.get("readings").is_none()));
    let lines = bench(&["--phrase-readings"]);
    assert_eq!(lines.len(), 3);
    let (a, b, c) = (&lines[0], &lines[1], &lines[2]);
    // The destination's own head, ranked against every kind its word "room" leaves (the trace
    // shows four).
    let r = &a["readings"][0];
    assert_eq!(r["destination"], true, "{a:#}");
    // (A clause a kind's contents list holds, "with the network switches", is matched by the
    // list, not read by the model: contents.rs.)
    assert_eq!(r["text"], "machine room");
    let ranked = r["ranked"].as_array().unwrap();
    assert!(ranked.len() > 4, "{r:#}");
    assert_eq!(ranked[0][0], "server room");
    assert!(ranked
        .windows(2)
        .all(|w| w[0][1].as_f64() >= w[1][1].as_f64()));
    assert_eq!(
        (r["decided"].as_bool(), r["sure"].as_bool()),
        (Some(true), Some(true))
    );
    assert_eq!(a["target_kind"], "server room");
    // A landmark's reading is not the destination's.
    let r = &b["readings"][0];
    assert_eq!(r["text"], "xerox", "{b:#}");
    assert_eq!(r["destination"], false);
    assert_eq!(b["target_kind"], "phone booth");
    // Exact words need no reading; a query without a target has no target kind.
    assert_eq!(c["readings"], serde_json::json!([]));
    assert!(c["target_kind"].is_null());
}

/// `eval --format json` of "the urinal" on the office map with `extra` flags and
/// BELIEFNAV_EMBEDDER set to `env` (unset for `None`): the process's output.
fn urinal_output(
    cache: &std::path::Path,
    env: Option<&str>,
    extra: &[&str],
) -> std::process::Output {
    let mut cmd = beliefnav(cache);
    match env {
        Some(v) => cmd.env("BELIEFNAV_EMBEDDER", v),
        None => cmd.env_remove("BELIEFNAV_EMBEDDER"),
    };
    cmd.args([
        "eval",
        "rules/default.ron",
        "the urinal",
        "--map",
        "maps/office.ron",
        "--format",
        "json",
    ])
    .args(extra)
    .output()
    .unwrap()
}

/// [`urinal_output`]'s JSON answer and stderr.
fn urinal(
    cache: &std::path::Path,
    env: Option<&str>,
    extra: &[&str],
) -> (serde_json::Value, String) {
    let out = urinal_output(cache, env, extra);
    let g = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    (g, String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn auto_uses_the_model_when_it_is_installed_and_says_so_when_not() {
    let cache = tempfile::tempdir().unwrap();
    let model = model_dir();
    let model = model.to_str().unwrap();
    // The shipped rules default to `auto`: with the model there, minilm answers, silently.
    let (g, err) = urinal(cache.path(), None, &["--model-dir", model]);
    assert_eq!(g["matcher"], "minilm", "{err}");
    assert!(!err.contains("note:"), "{err}");
    let (g, _) = urinal(
        cache.path(),
        None,
        &["--embedder", "auto", "--model-dir", model],
    );
    assert_eq!(g["matcher"], "minilm");
    // Without it, lexical answers and stderr says once how to install the model.
    let nowhere = cache.path().join("nowhere");
    let (g, err) = urinal(
        cache.path(),
        None,
        &["--model-dir", nowhere.to_str().unwrap()],
    );
    assert_eq!(g["matcher"], "lexical", "{err}");
    assert_eq!(
        err.matches("note: matching words lexically").count(),
        1,
        "{err}"
    );
    assert!(err.contains("scripts/fetch-model.sh"), "{err}");
    // BELIEFNAV_EMBEDDER chooses as --embedder does; the flag wins over it.
    let (g, _) = urinal(cache.path(), Some("lexical"), &["--model-dir", model]);
    assert_eq!(g["matcher"], "lexical");
    let flags = ["--embedder", "minilm", "--model-dir", model];
    let (g, _) = urinal(cache.path(), Some("lexical"), &flags);
    assert_eq!(g["matcher"], "minilm");
}
