//! `eval`'s exit code says its status (README's table): 0 ok, 3 no match, 4 ambiguous,
//! 5 partial, 1 bad input, 2 usage; the answer is printed in full before the exit. Also the
//! `--explain` text and the `--svg` step panels as the command line writes them.

use crate::common;

use common::*;

const BY_STATUS: [(&str, &str, i32); 4] = [
    ("the meeting room near the north exit", "ok", 0),
    ("the zorblax", "no_match", 3),
    ("the meeting room", "ambiguous", 4),
    ("room 124 toward the lobby", "partial", 5),
];

#[test]
fn each_status_has_its_exit_code_after_the_full_answer() {
    for (phrase, status, code) in BY_STATUS {
        let v = eval_json_checked(&mut eval(phrase, &["--format", "json"]));
        assert_eq!(v["status"], status, "{phrase}");
        assert_eq!(status_code(status), code);
        let text = exits_with(&mut eval(phrase, &[]), code);
        assert!(
            text.starts_with("phrase: ") && text.contains("status: "),
            "{text}"
        );
    }
}

#[test]
fn bad_input_is_1_and_bad_usage_is_2() {
    let (code, _, err) = run(beliefnav().args([
        "eval",
        "rules/default.ron",
        "the kitchen",
        "--map",
        "maps/nowhere.ron",
    ]));
    assert_eq!(code, 1, "{err}");
    let (code, _, err) = run(&mut eval("the kitchen", &["--format", "yaml"]));
    assert_eq!(code, 2, "{err}");
}

#[test]
fn explain_follows_the_trace_in_text_and_json() {
    let out = ok(&mut eval(
        "the meeting room near the north exit",
        &["--explain"],
    ));
    let why = out.split("why:\n").nth(1).expect("a why: section");
    assert!(
        why.contains("'near' spread the belief around exit-n"),
        "{why}"
    );
    assert!(
        why.trim_end().ends_with('.') && why.contains("so: ok"),
        "{why}"
    );
    let v = eval_json_checked(&mut eval(
        "the room betwen the kitchen and the lobby",
        &["--format", "json", "--explain"],
    ));
    let text = v["explanation"].as_str().expect("an explanation");
    assert!(text.starts_with("read `betwen` as `between`."), "{text}");
    assert!(text.contains("so: ambiguous"), "{text}");
    let plain = eval_json_checked(&mut eval("the kitchen", &["--format", "json"]));
    assert!(
        plain.get("explanation").is_none(),
        "only when asked: {plain}"
    );
}

#[test]
fn svg_has_a_panel_per_update_and_the_result() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("steps.svg");
    let v = eval_json_checked(&mut eval(
        "the meeting room near the north exit",
        &["--format", "json", "--svg", path.to_str().unwrap()],
    ));
    let svg = std::fs::read_to_string(&path).unwrap();
    let trace = v["trace"].as_array().unwrap();
    // Every step of this phrase changes the belief, so each has a panel.
    assert!(trace
        .iter()
        .all(|t| !t["top"].as_array().unwrap().is_empty()));
    assert_eq!(svg.matches(r#"class="panel step""#).count(), trace.len());
    assert_eq!(svg.matches(r#"class="panel final""#).count(), 1);
    for t in trace {
        let caption = format!(
            "#{} {} \u{201c}{}\u{201d}",
            t["step"],
            t["type"].as_str().unwrap(),
            t["text"].as_str().unwrap()
        );
        assert!(svg.contains(&caption), "no caption {caption:?}");
    }
    assert!(svg.contains("result: ok, goal meeting room yosemite (124)"));
}
