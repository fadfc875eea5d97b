//! The command line against closed pipes, files that are not files, terminal escapes in a
//! phrase and maps that would flood `check` (issue 25).

use std::io::Read;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn beliefnav() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_beliefnav"));
    c.env("BELIEFNAV_EMBEDDER", "lexical");
    c.current_dir(ROOT).env("NO_COLOR", "1");
    c
}

/// Runs `cmd` with stdout and stderr both a pipe nobody reads (`... 2>&1 | head -0`); the exit
/// code, or `None` when a signal ended it.
fn with_closed_pipes(cmd: &mut Command) -> Option<i32> {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let status = cmd
        .stdout(writer.try_clone().expect("clone"))
        .stderr(writer)
        .status()
        .expect("runs");
    status.code()
}

/// Runs `cmd` to its end, or kills it after 30 s and fails: a blocked open is a hang.
fn bounded(cmd: &mut Command) -> Output {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > Duration::from_secs(30) {
            let _ = child.kill();
            panic!("still running after 30 s (blocked on a FIFO?)");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let mut out = Output {
        status: child.wait().expect("wait"),
        stdout: Vec::new(),
        stderr: Vec::new(),
    };
    child
        .stdout
        .take()
        .expect("stdout")
        .read_to_end(&mut out.stdout)
        .expect("stdout");
    child
        .stderr
        .take()
        .expect("stderr")
        .read_to_end(&mut out.stderr)
        .expect("stderr");
    out
}

#[test]
fn closed_pipes_end_quietly_with_the_commands_own_code() {
    // `check ... 2>&1 | head -1` aborted with 134: the diagnostics go to stderr.
    let check = with_closed_pipes(beliefnav().args(["check", "--map", "maps/polymap-imdf"]));
    assert_eq!(check, Some(0), "check on closed pipes");
    let eval = with_closed_pipes(beliefnav().args([
        "eval",
        "rules/default.ron",
        "the meeting room near the north exit",
        "--map",
        "maps/office.ron",
        "--embedder",
        "lexical",
    ]));
    assert_eq!(eval, Some(0), "eval on closed pipes");
    let parse = with_closed_pipes(beliefnav().args(["parse", "rules/default.ron", "the kitchen"]));
    assert_eq!(parse, Some(0), "parse on closed pipes");
    // An error written to a closed stderr is still exit 1, not an abort.
    let error = with_closed_pipes(beliefnav().args([
        "eval",
        "rules/default.ron",
        "the kitchen",
        "--map",
        "maps/no-such-map.ron",
    ]));
    assert_eq!(error, Some(1), "an input error on closed pipes");
}

fn mkfifo(path: &Path) {
    let ok = Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo runs");
    assert!(ok.success());
}

#[test]
fn fifos_and_devices_are_refused_without_blocking() {
    let dir = tempfile::tempdir().expect("temp dir");
    let fifo = dir.path().join("stream.ron");
    mkfifo(&fifo);
    let fifo_map = dir.path().join("stream.osm");
    mkfifo(&fifo_map);
    let runs: Vec<Vec<String>> = vec![
        // the rule file
        vec![
            "eval".into(),
            fifo.display().to_string(),
            "the kitchen".into(),
            "--map".into(),
            "maps/office.ron".into(),
        ],
        // the OSM tag table
        vec![
            "eval".into(),
            "rules/default.ron".into(),
            "the bakery".into(),
            "--map".into(),
            "maps/tud-apb.osm".into(),
            "--osm-tags".into(),
            fifo.display().to_string(),
        ],
        // a map
        vec![
            "eval".into(),
            "rules/default.ron".into(),
            "the kitchen".into(),
            "--map".into(),
            fifo_map.display().to_string(),
        ],
        // a device that never ends
        vec!["check".into(), "--rules".into(), "/dev/zero".into()],
        vec!["parse".into(), "/dev/zero".into(), "the kitchen".into()],
    ];
    for args in runs {
        let out = bounded(
            beliefnav().args(&args).args(
                ["--embedder", "lexical"]
                    .iter()
                    .filter(|_| args[0] == "eval"),
            ),
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("not a regular file"), "{args:?}: {err}");
    }
}

#[test]
fn terminal_escapes_in_a_phrase_are_not_echoed_raw() {
    let phrase = "the kitchen \u{1b}]0;owned\u{7} \u{1b}[2J near \u{9b}31m zion";
    let out = bounded(beliefnav().args([
        "eval",
        "rules/default.ron",
        phrase,
        "--map",
        "maps/office.ron",
        "--embedder",
        "lexical",
        "--explain",
    ]));
    let text = String::from_utf8_lossy(&out.stdout);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!text.is_empty(), "an answer: {err}");
    for shown in [&text, &err] {
        assert!(
            !shown.contains(['\u{1b}', '\u{7}', '\u{9b}']),
            "a raw control character in {shown:?}"
        );
    }
    assert!(
        text.contains("\\u{1b}"),
        "the escape is shown escaped: {text}"
    );
    // `parse` echoes the phrase too, in its chain or in its error.
    let out = bounded(beliefnav().args(["parse", "rules/default.ron", "the room near \u{1b}[2J"]));
    let shown = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!shown.contains('\u{1b}'), "{shown:?}");
    assert!(
        shown.contains("\\u{1b}"),
        "the escape is shown escaped: {shown}"
    );
}

#[test]
fn from_takes_a_label_or_a_name_as_well_as_an_id() {
    let plan_from = |from: &str| {
        let out = bounded(beliefnav().args([
            "eval",
            "rules/default.ron",
            "the kitchen",
            "--map",
            "maps/office.ron",
            "--embedder",
            "lexical",
            "--format",
            "json",
            "--from",
            from,
        ]));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout)
            .unwrap_or_else(|e| panic!("{from}: {e}: {}", String::from_utf8_lossy(&out.stderr)));
        v["plan"]["from"].as_str().unwrap_or_default().to_string()
    };
    assert_eq!(plan_from("124"), "124");
    assert_eq!(plan_from("yosemite"), "124");
    assert_eq!(plan_from("Meeting room  Yosemite (124)"), "124");
    let out = bounded(beliefnav().args([
        "eval",
        "rules/default.ron",
        "the kitchen",
        "--map",
        "maps/office.ron",
        "--from",
        "yosemitee",
    ]));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("unknown area `yosemitee`"), "{err}");
}

/// A RON map of `n` squares of 1 m; `apart` puts them 2 m from each other, else all on one spot.
fn squares(n: usize, apart: bool) -> String {
    let areas: Vec<String> = (0..n)
        .map(|i| {
            let (x, y) = if apart { ((i % 50) as f64 * 2.0, (i / 50) as f64 * 2.0) } else { (0.0, 0.0) };
            format!(
                r#"(id: "s{i}", category: "room", polygon: [({x}, {y}), ({}, {y}), ({}, {}), ({x}, {})])"#,
                x + 1.0,
                x + 1.0,
                y + 1.0,
                y + 1.0
            )
        })
        .collect();
    format!("(name: \"squares\", areas: [{}])", areas.join(", "))
}

#[test]
fn check_says_each_kind_once_with_a_count() {
    let dir = tempfile::tempdir().expect("temp dir");
    // 2,000 squares that touch nothing: one unreachable warning each, before.
    let apart = dir.path().join("apart.ron");
    std::fs::write(&apart, squares(2000, true)).expect("map");
    let out = bounded(beliefnav().arg("check").arg("--map").arg(&apart));
    let (text, err) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert_eq!(
        text.trim(),
        "0 errors, 1999 warnings",
        "every problem is still counted"
    );
    assert_eq!(
        err.matches("beliefnav::check::unreachable").count(),
        1,
        "{err}"
    );
    assert!(err.contains("1998 more like it: `s2`, `s3`"), "{err}");
    // 60 copies of one square: 1,770 overlapping pairs, one overlap diagnostic.
    let copies = dir.path().join("copies.ron");
    std::fs::write(&copies, squares(60, false)).expect("map");
    let out = bounded(beliefnav().arg("check").arg("--map").arg(&copies));
    let err = String::from_utf8_lossy(&out.stderr);
    // Only a few findings are kept per kind, the rest counted: the total is every pair.
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        "0 errors, 1770 warnings"
    );
    let kinds = ["beliefnav::check::overlap", "beliefnav::check::nested"];
    for k in kinds {
        assert!(
            err.matches(k).count() <= 1,
            "{k} more than once: {} bytes",
            err.len()
        );
    }
    assert!(
        err.len() < 20_000,
        "{} bytes of diagnostics for 60 squares",
        err.len()
    );
}

#[test]
fn the_repl_does_not_echo_terminal_escapes_either() {
    use std::io::Write;
    let mut child = beliefnav()
        .args(["repl", "--map", "maps/office.ron", "--embedder", "lexical"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let mut stdin = child.stdin.take().expect("stdin");
    // An unclear phrase, so that the question (which quotes its words) is asked; no reply.
    stdin
        .write_all("the room \u{1b}[2J\u{1b}]0;owned\u{7}\n\n\n".as_bytes())
        .expect("phrase");
    drop(stdin);
    let out = child.wait_with_output().expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("where to?"), "{text}");
    assert!(
        !text.contains(['\u{1b}', '\u{7}']),
        "a raw control character in {text:?}"
    );
}

#[test]
fn the_repl_on_a_closed_stdout_ends_quietly() {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let (err_r, err_w) = std::io::pipe().expect("a pipe");
    let mut child = beliefnav()
        .args(["repl", "--map", "maps/office.ron", "--embedder", "lexical"])
        .stdin(Stdio::piped())
        .stdout(writer)
        .stderr(err_w)
        .spawn()
        .expect("starts");
    drop(child.stdin.take());
    let status = child.wait().expect("runs");
    drop(child);
    let mut err = String::new();
    let mut err_r = err_r;
    err_r.read_to_string(&mut err).expect("stderr");
    assert_eq!(status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "nothing to say on a closed pipe: {err}");
}
