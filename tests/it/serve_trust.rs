//! `beliefnav serve` against clients and files that misbehave (issue 25): requests that never
//! finish, errors that must still be JSON, files that are not files, reloads that would not
//! fit, hashes that must be the files' own.

use crate::server;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{json, Value};
use server::{Server, ROOT};
use sha2::{Digest, Sha256};

fn office(extra: &[&str]) -> Server {
    let mut args = vec!["--rules", "rules/default.ron", "--map", "maps/office.ron"];
    args.extend_from_slice(extra);
    Server::start(&args)
}

/// Sends `request` on a fresh connection and reads until the server closes it, at most
/// `within`; returns what came back and whether the server closed the connection in time.
fn exchange(s: &Server, request: &[u8], within: Duration) -> (String, bool) {
    let addr = s.base.strip_prefix("http://").expect("http base");
    let mut tcp = TcpStream::connect(addr).expect("connects");
    tcp.write_all(request).expect("sends");
    let start = Instant::now();
    let mut out = Vec::new();
    let mut buf = [0u8; 8192];
    loop {
        let left = within.saturating_sub(start.elapsed());
        if left.is_zero() {
            return (String::from_utf8_lossy(&out).into_owned(), false);
        }
        tcp.set_read_timeout(Some(left)).expect("timeout");
        match tcp.read(&mut buf) {
            Ok(0) => return (String::from_utf8_lossy(&out).into_owned(), true),
            Ok(n) => out.extend_from_slice(&buf[..n]),
            // A reset after the answer is a close too.
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => {
                return (String::from_utf8_lossy(&out).into_owned(), true)
            }
            Err(_) => return (String::from_utf8_lossy(&out).into_owned(), false),
        }
    }
}

/// Status code and JSON body of a raw HTTP/1.1 answer.
fn status_and_json(answer: &str) -> (u16, Value) {
    let (head, body) = answer
        .split_once("\r\n\r\n")
        .unwrap_or_else(|| panic!("no HTTP answer: {answer:?}"));
    let status = head
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no status: {head}"));
    let kind = head
        .lines()
        .find_map(|l| l.strip_prefix("content-type: "))
        .unwrap_or("");
    assert!(kind.starts_with("application/json"), "not JSON: {head}");
    (status, server::json(body))
}

#[test]
fn unfinished_headers_and_bodies_do_not_hold_the_connection() {
    let s = office(&["--header-timeout-ms", "500", "--body-timeout-ms", "500"]);
    // Headers that never end: closed well within the bound (the timeout is 500 ms; without
    // one the connection stayed open for good).
    let (_, closed) = exchange(
        &s,
        b"GET /v1/health HTTP/1.1\r\nhost: x\r\n",
        Duration::from_secs(20),
    );
    assert!(
        closed,
        "a request with unfinished headers kept its connection"
    );
    // A body that never comes: a JSON 408, then the connection closes.
    let (answer, closed) = exchange(
        &s,
        b"POST /v1/ground HTTP/1.1\r\nhost: x\r\ncontent-length: 100\r\n\r\n{\"te",
        Duration::from_secs(20),
    );
    assert!(
        closed,
        "a request whose body never came kept its connection: {answer}"
    );
    let (status, e) = status_and_json(&answer);
    assert_eq!(
        (status, e["code"].as_str()),
        (408, Some("body_timeout")),
        "{e}"
    );
    // The server still answers.
    let (status, _) = s.get("/v1/health");
    assert_eq!(status, 200);
}

#[test]
fn every_error_is_json_with_a_code_and_a_message() {
    let s = office(&[]);
    let huge_uri = format!(
        "GET /v1/map?x={} HTTP/1.1\r\nhost: x\r\n\r\n",
        "a".repeat(70_000)
    );
    let huge_header = format!(
        "GET / HTTP/1.1\r\nhost: x\r\nx-big: {}\r\n\r\n",
        "a".repeat(500_000)
    );
    let cases: Vec<(Vec<u8>, u16, &str)> = vec![
        (
            b"GET /v1/ground HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n".to_vec(),
            405,
            "method_not_allowed",
        ),
        (
            b"DELETE /v1/health HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n".to_vec(),
            405,
            "method_not_allowed",
        ),
        (
            b"GET /v1/map?frame=map&frame=wgs84 HTTP/1.1\r\nhost: x\r\nconnection: close\r\n\r\n"
                .to_vec(),
            400,
            "bad_query",
        ),
        (huge_uri.into_bytes(), 414, "uri_too_long"),
        (huge_header.into_bytes(), 431, "headers_too_large"),
        (b"GARBAGE\r\n\r\n".to_vec(), 400, "bad_request"),
        (
            b"GET / HTTP/1.1\r\nbad header\r\n\r\n".to_vec(),
            400,
            "bad_request",
        ),
        (b"GET /\x01 HTTP/1.1\r\n\r\n".to_vec(), 400, "bad_request"),
    ];
    for (request, want, code) in cases {
        let shown = String::from_utf8_lossy(&request[..request.len().min(60)]).into_owned();
        let (answer, _) = exchange(&s, &request, Duration::from_secs(20));
        let (status, e) = status_and_json(&answer);
        assert_eq!(
            (status, e["code"].as_str()),
            (want, Some(code)),
            "{shown:?} -> {e}"
        );
        let message = e["message"].as_str().expect("a message");
        assert!(!message.is_empty(), "{shown:?} -> {e}");
        assert!(
            !message.starts_with(char::is_uppercase),
            "lowercase: {message}"
        );
    }
}

/// Runs `beliefnav serve ARGS` that must refuse to start; its exit code and stderr. A server
/// that starts anyway (and would answer every request 503) is killed after 30 s and fails.
fn refused_start(args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_beliefnav"))
        .env("BELIEFNAV_EMBEDDER", "lexical")
        .current_dir(ROOT)
        .args([
            "serve",
            "--rules",
            "rules/default.ron",
            "--map",
            "maps/office.ron",
        ])
        .args(["--addr", "127.0.0.1:0"])
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if start.elapsed() > Duration::from_secs(30) {
            let _ = child.kill();
            panic!("{args:?}: the server started (or blocked) instead of refusing");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut err = String::new();
    child
        .stderr
        .take()
        .expect("stderr")
        .read_to_string(&mut err)
        .expect("stderr");
    (status.code(), err)
}

#[test]
fn a_zero_timeout_is_refused() {
    let (code, err) = refused_start(&["--timeout-ms", "0"]);
    assert_eq!(code, Some(2), "a usage error: {err}");
    assert!(err.contains("--timeout-ms"), "{err}");
}

#[test]
fn a_long_request_id_is_replaced_not_echoed() {
    let s = office(&[]);
    let long = "a".repeat(60_000);
    let request = format!(
        "GET /v1/health HTTP/1.1\r\nhost: x\r\nx-request-id: {long}\r\nconnection: close\r\n\r\n"
    );
    let (answer, _) = exchange(&s, request.as_bytes(), Duration::from_secs(20));
    let id = answer
        .lines()
        .find_map(|l| l.strip_prefix("x-request-id: "))
        .expect("an x-request-id");
    assert!(
        id.len() <= 128 && !id.contains(&long[..200]),
        "echoed: {} bytes",
        id.len()
    );
    // A short one is kept: it ties the client's logs to the server's.
    let request =
        "GET /v1/health HTTP/1.1\r\nhost: x\r\nx-request-id: robot-7\r\nconnection: close\r\n\r\n";
    let (answer, _) = exchange(&s, request.as_bytes(), Duration::from_secs(20));
    assert!(answer.contains("x-request-id: robot-7\r\n"), "{answer}");
}

fn sha256_of(path: &Path) -> String {
    let bytes = std::fs::read(path).expect("read");
    Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// A folder holding a copy of the shipped rules and office map, served with fast polls.
fn served_copy(extra: &[&str]) -> (tempfile::TempDir, Server) {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::copy(
        format!("{ROOT}/rules/default.ron"),
        dir.path().join("rules.ron"),
    )
    .expect("rules");
    std::fs::copy(
        format!("{ROOT}/maps/office.ron"),
        dir.path().join("office.ron"),
    )
    .expect("map");
    let mut args = vec![
        "--rules",
        "rules.ron",
        "--map",
        "office.ron",
        "--reload-poll-ms",
        "30",
    ];
    args.extend_from_slice(extra);
    let s = Server::start_in(dir.path(), &args);
    (dir, s)
}

#[test]
fn health_reports_the_files_real_sha256_and_sees_an_edit_with_its_old_mtime() {
    let (dir, s) = served_copy(&[]);
    let (rules, map) = (dir.path().join("rules.ron"), dir.path().join("office.ron"));
    let h = s.wait_health("the first engine", |h| h["generation"] == 1);
    assert_eq!(h["rules"]["sha256"], sha256_of(&rules), "{h}");
    assert_eq!(h["map"]["sha256"], sha256_of(&map), "{h}");

    // Same size, other bytes, and the modification time put back as it was.
    let text = std::fs::read_to_string(&map).expect("map");
    let edited = text.replacen(r#"name: Some("yosemite")"#, r#"name: Some("yosemitf")"#, 1);
    assert_ne!(edited, text);
    assert_eq!(edited.len(), text.len());
    let mtime = std::fs::metadata(&map)
        .and_then(|m| m.modified())
        .expect("mtime");
    std::fs::write(&map, &edited).expect("edit");
    std::fs::File::options()
        .write(true)
        .open(&map)
        .and_then(|f| f.set_modified(mtime))
        .expect("restore mtime");
    assert_eq!(
        std::fs::metadata(&map).and_then(|m| m.modified()).ok(),
        Some(mtime)
    );
    let h = s.wait_health("the reload of the same-size edit", |h| h["generation"] == 2);
    assert_eq!(h["map"]["sha256"], sha256_of(&map), "{h}");
    let (_, g) = s.post("/v1/ground", &json!({"text": "the yosemitf meeting room"}));
    assert_eq!(g["goal"]["id"], "124", "{g}");
}

/// Makes a FIFO at `path` (replacing what is there).
fn mkfifo(path: &Path) {
    let _ = std::fs::remove_file(path);
    let ok = Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo runs");
    assert!(ok.success());
}

#[test]
fn a_rule_file_turned_fifo_is_refused_and_later_edits_still_load() {
    let (dir, mut s) = served_copy(&[]);
    let rules = dir.path().join("rules.ron");
    let good = std::fs::read_to_string(&rules).expect("rules");
    s.wait_health("the first engine", |h| h["generation"] == 1);
    mkfifo(&rules);
    let h = s.wait_health("the refused FIFO", |h| h["status"] == "degraded");
    let msg = h["last_reload_error"]["message"].as_str().expect("message");
    assert!(
        msg.contains("not a regular file") && msg.contains("rules.ron"),
        "{msg}"
    );
    assert_eq!(h["generation"], 1);
    let (status, _) = s.post("/v1/ground", &json!({"text": "room 124"}));
    assert_eq!(status, 200, "the last good engine serves");
    // A valid file again: loaded (the reloader was not stuck on the FIFO).
    std::fs::remove_file(&rules).expect("remove FIFO");
    std::fs::write(&rules, good.replacen("top_k: 5", "top_k: 6", 1)).expect("rules");
    let h = s.wait_health("the recovery", |h| {
        h["status"] == "ok" && h["generation"] == 2
    });
    assert!(h["last_reload_error"].is_null());
    // And SIGTERM still stops it.
    mkfifo(&rules);
    s.wait_health("the second FIFO", |h| h["status"] == "degraded");
    let pid = s.child.id().to_string();
    assert!(Command::new("kill")
        .args(["-TERM", &pid])
        .status()
        .expect("kill")
        .success());
    let start = Instant::now();
    while s.child.try_wait().expect("wait").is_none() {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "still running after SIGTERM"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn a_reload_that_would_not_fit_keeps_the_last_good_engine() {
    let (dir, s) = served_copy(&[]);
    let map = dir.path().join("office.ron");
    s.wait_health("the first engine", |h| h["generation"] == 1);
    // 3,000 copies of one square: 4.5 million pairs of areas that meet, over the default
    // --max-area-pairs (10,000 of them took the server to 2.85 GB and an abort).
    let areas: Vec<String> = (0..3000)
        .map(|i| format!(r#"(id: "s{i}", category: "room", polygon: [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)])"#))
        .collect();
    std::fs::write(
        &map,
        format!("(name: \"copies\", areas: [{}])", areas.join(", ")),
    )
    .expect("map");
    let h = s.wait_health("the refused reload", |h| h["status"] == "degraded");
    let msg = h["last_reload_error"]["message"].as_str().expect("message");
    assert!(
        msg.contains("pairs of areas") && msg.contains("(3000 areas)"),
        "{msg}"
    );
    assert_eq!(
        (h["generation"].as_u64(), h["map"]["areas"].as_u64()),
        (Some(1), Some(84))
    );
    let (status, g) = s.post("/v1/ground", &json!({"text": "room 124"}));
    assert_eq!((status, g["goal"]["id"].as_str()), (200, Some("124")));
}

#[test]
fn a_robot_frame_that_overflows_is_refused_at_start() {
    let dir = tempfile::tempdir().expect("temp dir");
    let fifo = dir.path().join("frame.ron");
    mkfifo(&fifo);
    let fifo = fifo.display().to_string();
    let cases: [(&[&str], &str); 4] = [
        (&["--robot-frame", "1e308,0"], "translation"),
        (&["--robot-frame", "0,0,0,1e-320"], "scale"),
        (&["--robot-frame", "0,0,1e300"], "rotation"),
        (&["--robot-frame-file", &fifo], "not a regular file"),
    ];
    for (flags, says) in cases {
        let (code, err) = refused_start(flags);
        assert_eq!(code, Some(1), "{flags:?}: {err}");
        assert!(err.contains(says), "{flags:?}: {err}");
    }
}

#[test]
fn from_and_to_take_labels_too() {
    let s = office(&[]);
    let (status, g) = s.post(
        "/v1/ground",
        &json!({"text": "the kitchen", "from": "yosemite"}),
    );
    assert_eq!(
        (status, g["plan"]["from"].as_str()),
        (200, Some("124")),
        "{g}"
    );
    let (status, p) = s.post(
        "/v1/plan",
        &json!({"from": "meeting room yosemite (124)", "to": "kitchen"}),
    );
    assert_eq!(status, 200, "{p}");
    assert_eq!(p["plan"]["areas"][0], "124");
}
