//! `beliefnav bench synth` and output to a closed pipe.

use crate::common;

use common::{beliefnav, run};
use serde_json::Value;

#[test]
fn bench_synth_reports_the_paper_measures() {
    let (code, out, err) = run(beliefnav().args([
        "bench",
        "synth",
        "--map",
        "maps/office.ron",
        "--k",
        "1",
        "--format",
        "json",
    ]));
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(out.trim()).expect("one JSON line");
    let s = &v["summary"];
    for key in [
        "samples",
        "type_accuracy",
        "direction_within_pi_8",
        "precise_area_accuracy",
        "skipped",
        "by_type",
    ] {
        assert!(!s[key].is_null(), "summary has {key}: {s}");
    }
    assert!(
        s["samples"].as_u64().unwrap() > 84 * 3,
        "one sample per area and type at least"
    );
    assert_eq!(s["type_accuracy"].as_f64().unwrap(), 100.0);
}

#[test]
fn closed_stdout_is_not_a_panic() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    let bin = assert_cmd::cargo::cargo_bin!("beliefnav");
    let mut child = Command::new(bin)
        .current_dir(common::ROOT)
        .env("BELIEFNAV_EMBEDDER", "lexical")
        .args(["bench", "synth", "--map", "maps/office.ron", "--k", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away at once, like `| head -0`
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(!err.contains("panicked"), "{err}");
    assert!(status.success(), "exit {status:?}: {err}");
}

#[test]
fn bench_timing_reports_latency_cold_and_warm() {
    let (code, out, err) = run(beliefnav()
        .args(common::SPINE_BENCH)
        .args(["--timing", "--format", "json"]));
    assert_eq!(code, 0, "{err}");
    let last: Value = serde_json::from_str(out.lines().last().unwrap()).unwrap();
    for pass in ["cold", "warm"] {
        let t = &last["summary"]["timing"][pass];
        assert!(t["p50_ms"].as_f64().unwrap() > 0.0, "{t}");
        assert!(
            t["p99_ms"].as_f64().unwrap() >= t["p50_ms"].as_f64().unwrap(),
            "{t}"
        );
        assert!(t["runs"].as_u64().unwrap() >= 50, "{t}");
    }
}
