//! `beliefnav serve` from a real HTTP client: the endpoints, their errors, the limits, hot
//! reload and shutdown, against a server on 127.0.0.1 with an ephemeral port.

use crate::server;

use std::time::{Duration, Instant};

use serde_json::{json, Value};
use server::{Server, ROOT};

const OFFICE: [&str; 4] = ["--rules", "rules/default.ron", "--map", "maps/office.ron"];
const PHRASE: &str = "the meeting room near the north exit";

fn office(extra: &[&str]) -> Server {
    let mut args = OFFICE.to_vec();
    args.extend_from_slice(extra);
    Server::start(&args)
}

#[test]
fn ground_returns_eval_json_plus_pose_and_belief() {
    let s = office(&[]);
    let (status, mut got) = s.post("/v1/ground", &json!({"text": PHRASE}));
    assert_eq!(status, 200, "{got}");
    let eval = assert_cmd::cargo::cargo_bin_cmd!("beliefnav")
        .current_dir(ROOT)
        .args([
            "eval",
            "rules/default.ron",
            PHRASE,
            "--map",
            "maps/office.ron",
        ])
        .args(["--format", "json", "--embedder", "lexical"])
        .output()
        .expect("eval runs");
    let mut want: Value = serde_json::from_slice(&eval.stdout).expect("eval prints JSON");
    let o = got.as_object_mut().expect("an object");
    let pose = o.remove("pose").expect("a pose");
    // eval prints the same pose (both in the map frame here).
    let eval_pose = want
        .as_object_mut()
        .unwrap()
        .remove("pose")
        .expect("eval's pose");
    assert_eq!(pose, eval_pose, "the API's pose is eval's");
    let belief = o.remove("belief").expect("a belief");
    assert_eq!(
        Value::Object(o.clone()),
        want,
        "the API's grounding is eval's"
    );
    // The belief sums to one and its best area is the goal.
    let mass: Vec<(String, f64)> = belief
        .as_array()
        .expect("array")
        .iter()
        .map(|b| {
            (
                b["id"].as_str().expect("id").into(),
                b["p"].as_f64().expect("p"),
            )
        })
        .collect();
    let total: f64 = mass.iter().map(|m| m.1).sum();
    assert!((total - 1.0).abs() < 1e-3, "belief sums to {total}");
    let best = mass
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("mass");
    assert_eq!(best.0, want["goal"]["id"].as_str().expect("goal id"));
    // nav2 pose at the goal point, frame "map", a unit quaternion about z.
    assert_eq!(pose["pose"]["frame_id"], "map");
    assert_eq!(pose["pose"]["position"]["x"], want["goal"]["point"][0]);
    assert_eq!(pose["pose"]["position"]["y"], want["goal"]["point"][1]);
    let q = &pose["pose"]["orientation"];
    let (z, w) = (q["z"].as_f64().expect("z"), q["w"].as_f64().expect("w"));
    assert!((z * z + w * w - 1.0).abs() < 1e-6 && q["x"] == 0.0 && q["y"] == 0.0);
    // It faces from the last door of the plan to the goal point.
    let wp = want["plan"]["waypoints"].as_array().expect("waypoints");
    let door = &wp[wp.len() - 2];
    let goal = &wp[wp.len() - 1];
    let f = |v: &Value| v.as_f64().expect("number");
    let yaw = (f(&goal[1]) - f(&door[1])).atan2(f(&goal[0]) - f(&door[0]));
    assert!(
        (2.0 * z.atan2(w) - yaw).abs() < 1e-6,
        "yaw {yaw} vs {z},{w}"
    );
    assert_eq!(pose["heading"], "plan_door");
    assert_eq!(pose["waypoints"].as_array().expect("array").len(), wp.len());
    assert!(
        pose.get("wgs84").is_none(),
        "office.ron is not georeferenced"
    );
}

#[test]
fn robot_frame_moves_the_pose_and_at_picks_the_start() {
    // robot = R(90°)·map + (10, 5)
    let s = office(&["--robot-frame", "10,5,90", "--frame-id", "slam_map"]);
    let (status, g) = s.post("/v1/ground", &json!({"text": "room 124"}));
    assert_eq!(status, 200, "{g}");
    let p = &g["pose"]["pose"];
    let (mx, my) = (
        g["goal"]["point"][0].as_f64().unwrap(),
        g["goal"]["point"][1].as_f64().unwrap(),
    );
    assert_eq!(p["frame_id"], "slam_map");
    assert!(
        (p["position"]["x"].as_f64().unwrap() - (10.0 - my)).abs() < 1e-3,
        "{p}"
    );
    assert!(
        (p["position"]["y"].as_f64().unwrap() - (5.0 + mx)).abs() < 1e-3,
        "{p}"
    );
    // `at` is in the robot frame: the map point (45, 45) (inside 124) is robot (-35, 50).
    let (status, g) = s.post(
        "/v1/ground",
        &json!({"text": "the kitchen", "at": {"x": -35.0, "y": 50.0, "heading_deg": 30.0}}),
    );
    assert_eq!(status, 200, "{g}");
    assert_eq!(g["at"]["area"], "124", "{}", g["at"]);
    assert_eq!(g["at"]["heading_deg"], 30.0);
    assert_eq!(g["plan"]["from"], "124");
    // The heading is the robot frame's too: 90° there is 0° (east) on the map, rotated by 90°.
    let (status, g) = s.post(
        "/v1/ground",
        &json!({"text": "the room on your left", "at": {"x": -35.0, "y": 50.0, "heading_deg": 90.0}}),
    );
    assert_eq!(status, 200, "{g}");
    let notes: Vec<&str> = g["trace"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|t| t["note"].as_str())
        .collect();
    assert!(
        notes
            .iter()
            .any(|n| n.starts_with("frame: robot, in 124 facing 0 deg")),
        "{notes:?}"
    );
    // Without a heading `at` is still the start, resolved by the query as everywhere.
    let (status, g) = s.post(
        "/v1/ground",
        &json!({"text": "the kitchen", "at": {"x": -35.0, "y": 50.0}, "planner": "shortest"}),
    );
    assert_eq!(status, 200, "{g}");
    assert_eq!(g["at"]["area"], "124", "{}", g["at"]);
    assert_eq!(g["plan"]["from"], "124", "{}", g["plan"]);
    let (status, e) = s.post(
        "/v1/ground",
        &json!({"text": "the kitchen", "at": {"x": 5000.0, "y": 0.0}}),
    );
    assert_eq!(
        (status, e["code"].as_str()),
        (422, Some("at_outside_map")),
        "{e}"
    );
}

#[test]
fn the_map_file_can_carry_the_robot_frame_and_the_flag_overrides_it() {
    let dir = tempfile::tempdir().expect("temp dir");
    let office = std::fs::read_to_string(format!("{ROOT}/maps/office.ron")).expect("map");
    let with_frame = office.replacen(
        "(\n    name:",
        "(\n    robot_frame: Some((translation: (10.0, 5.0), rotation_deg: 90.0)),\n    name:",
        1,
    );
    assert_ne!(with_frame, office);
    std::fs::write(dir.path().join("office.ron"), &with_frame).expect("write map");
    std::fs::copy(
        format!("{ROOT}/rules/default.ron"),
        dir.path().join("rules.ron"),
    )
    .expect("copy rules");
    let args = ["--rules", "rules.ron", "--map", "office.ron"];
    let pose_of = |s: &Server| {
        let (status, g) = s.post("/v1/ground", &json!({"text": "room 124"}));
        assert_eq!(status, 200, "{g}");
        let m = (
            g["goal"]["point"][0].as_f64().unwrap(),
            g["goal"]["point"][1].as_f64().unwrap(),
        );
        let p = &g["pose"]["pose"]["position"];
        (m, (p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap()))
    };
    // robot = R(90°)·map + (10, 5), from the map file alone.
    let s = Server::start_in(dir.path(), &args);
    let ((mx, my), (rx, ry)) = pose_of(&s);
    assert!((rx - (10.0 - my)).abs() < 1e-3 && (ry - (5.0 + mx)).abs() < 1e-3);
    drop(s);
    // The flag wins over the map.
    let mut flagged = args.to_vec();
    flagged.extend(["--robot-frame", "0,0,0,2"]);
    let s = Server::start_in(dir.path(), &flagged);
    let ((mx, my), (rx, ry)) = pose_of(&s);
    assert!((rx - 2.0 * mx).abs() < 1e-3 && (ry - 2.0 * my).abs() < 1e-3);
    drop(s);
    // A bad transform in the map is a load error that names it.
    let bad = office.replacen(
        "(\n    name:",
        "(\n    robot_frame: Some((scale: 0.0)),\n    name:",
        1,
    );
    std::fs::write(dir.path().join("bad.ron"), bad).expect("write map");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_beliefnav"))
        .env("BELIEFNAV_EMBEDDER", "lexical")
        .args(["eval", "rules/default.ron", "the kitchen", "--map"])
        .arg(dir.path().join("bad.ron"))
        .current_dir(ROOT)
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("robot_frame") && err.contains("scale"),
        "{err}"
    );
}

#[test]
fn plan_map_health_and_metrics() {
    let s = office(&[]);
    let (status, p) = s.post("/v1/plan", &json!({"from": "lobby", "to": "252"}));
    assert_eq!(status, 200, "{p}");
    assert_eq!(p["plan"]["areas"][0], "lobby");
    assert_eq!(
        p["plan"]["areas"].as_array().unwrap().last().unwrap(),
        "252"
    );
    assert_eq!(p["pose"]["heading"], "plan_door");
    let (status, e) = s.post("/v1/plan", &json!({"from": "lobby", "to": "12"}));
    assert_eq!((status, e["code"].as_str()), (422, Some("unknown_area")));
    assert!(e["help"].as_str().unwrap().contains("did you mean"), "{e}");

    let (status, m) = s.get("/v1/map");
    assert_eq!(status, 200);
    assert_eq!(m["type"], "FeatureCollection");
    assert_eq!(
        m["coordinates"], "map_metres",
        "office.ron has no georeference"
    );
    let f = m["features"].as_array().unwrap();
    assert_eq!(f.len(), 84);
    let room = f.iter().find(|f| f["id"] == "124").expect("124");
    assert_eq!(room["properties"]["label"], "meeting room yosemite (124)");
    let ring = room["geometry"]["coordinates"][0].as_array().unwrap();
    assert_eq!(ring.first(), ring.last(), "rings are closed");

    let (status, h) = s.get("/v1/health");
    assert_eq!(status, 200);
    assert_eq!(h["status"], "ok");
    assert_eq!(h["map"]["areas"], 84);
    assert_eq!(h["rules"]["sha256"].as_str().unwrap().len(), 64);
    assert!(h["last_reload_error"].is_null());

    let (_, kind, text) = s.get_raw("/metrics");
    assert!(kind.starts_with("text/plain"), "{kind}");
    assert!(
        text.contains(
            r#"beliefnav_http_requests_total{route="/v1/plan",method="POST",status="422"} 1"#
        ),
        "{text}"
    );
    assert!(text.contains(r#"beliefnav_http_request_duration_seconds_count{route="/v1/plan"} 2"#));
    assert!(text.contains("beliefnav_engine_generation 1"));
}

#[test]
fn georeferenced_map_answers_in_wgs84() {
    let s = Server::start(&[
        "--rules",
        "rules/default.ron",
        "--map",
        "maps/spine.geojson",
    ]);
    let (_, m) = s.get("/v1/map");
    assert_eq!(m["coordinates"], "wgs84");
    let corner = &m["features"][0]["geometry"]["coordinates"][0][0];
    let (lon, lat) = (corner[0].as_f64().unwrap(), corner[1].as_f64().unwrap());
    assert!(
        (lon + 71.09).abs() < 0.01 && (lat - 42.36).abs() < 0.01,
        "{corner}"
    );
    let (_, metres) = s.get("/v1/map?frame=map");
    assert_eq!(metres["coordinates"], "map_metres");
    let (status, e) = s.get("/v1/map?frame=utm");
    assert_eq!((status, e["code"].as_str()), (422, Some("bad_frame")));
    let first = m["features"][0]["properties"]["id"]
        .as_str()
        .unwrap()
        .to_string();
    let (status, p) = s.post("/v1/plan", &json!({"from": first, "to": first}));
    assert_eq!(status, 200, "{p}");
    let ll = &p["pose"]["wgs84"];
    assert!((ll[0].as_f64().unwrap() + 71.09).abs() < 0.01, "{ll}");
    assert!((ll[1].as_f64().unwrap() - 42.36).abs() < 0.01, "{ll}");
}

#[test]
fn bad_input_is_a_json_4xx_with_the_place() {
    let s = office(&[]);
    let tangled = json!({"text": format!("{}the kitchen", "between ".repeat(40))}).to_string();
    let cases: [(&str, u16, &str); 6] = [
        (tangled.as_str(), 422, "parse_error"),
        (r#"{"txt": "room 124"}"#, 422, "bad_json"),
        (r#"{"text": "room 124", "#, 422, "bad_json"),
        (
            r#"{"text": "room 124", "from": "lobbby"}"#,
            422,
            "unknown_area",
        ),
        (r#"{"text": "room 124", "top": -1}"#, 422, "bad_json"),
        (r#"[1, 2]"#, 422, "bad_json"),
    ];
    for (body, status, code) in cases {
        let (got, text) = s.post_raw("/v1/ground", body);
        let e = server::json(&text);
        assert_eq!(
            (got, e["code"].as_str()),
            (status, Some(code)),
            "{body} -> {e}"
        );
        assert!(!e["message"].as_str().unwrap().is_empty());
    }
    let (_, e) = s.post("/v1/ground", &json!({"text": ", ,"}));
    assert_eq!(e["span"], json!([0, 3]), "points at what was sent: {e}");
    let (_, text) = s.post_raw("/v1/ground", r#"{"txt": 1}"#);
    assert_eq!(server::json(&text)["span"], json!([5, 6]));
    let (_, e) = s.post("/v1/ground", &json!({"text": "room 124", "from": "lobbby"}));
    assert_eq!(e["help"], "did you mean `lobby`?");
    let (status, e) = s.get("/v1/nothing");
    assert_eq!((status, e["code"].as_str()), (404, Some("not_found")));
}

#[test]
fn each_limit_is_enforced_with_its_own_error() {
    let s = office(&[
        "--max-body-bytes",
        "200",
        "--max-phrase-chars",
        "40",
        "--max-top",
        "10",
    ]);
    let big = json!({"text": "x".repeat(300)}).to_string();
    let (status, text) = s.post_raw("/v1/ground", &big);
    assert_eq!(
        (status, server::json(&text)["code"].as_str()),
        (413, Some("body_too_large"))
    );
    let (status, e) = s.post(
        "/v1/ground",
        &json!({"text": "the meeting room near the north exit please"}),
    );
    assert_eq!(
        (status, e["code"].as_str()),
        (422, Some("phrase_too_long")),
        "{e}"
    );
    assert_eq!(e["span"], json!([40, 43]));
    let (status, e) = s.post("/v1/ground", &json!({"text": "room 124", "top": 11}));
    assert_eq!((status, e["code"].as_str()), (422, Some("top_too_large")));
    let (status, e) = s.post("/v1/ground", &json!({"text": "room 124", "top": 10}));
    assert_eq!(status, 200);
    assert_eq!(e["top"].as_array().unwrap().len(), 10);
}

#[test]
fn slow_work_times_out_and_keeps_its_slot_until_done() {
    // One slot, 300 ms, and work that takes 5 s whatever the machine (the hidden test delay):
    // the first request times out, and its grounding still holds the slot, so the next one
    // waits its 300 ms for the slot in vain, long before the 5 s are over.
    let s = office(&[
        "--timeout-ms",
        "300",
        "--max-concurrent",
        "1",
        "--debug-work-delay-ms",
        "5000",
    ]);
    let slow = json!({"text": PHRASE});
    let (status, e) = s.post("/v1/ground", &slow);
    assert_eq!((status, e["code"].as_str()), (503, Some("timeout")), "{e}");
    let (status, e) = s.post("/v1/ground", &slow);
    assert_eq!(
        (status, e["code"].as_str()),
        (503, Some("overloaded")),
        "{e}"
    );
    // Once the work is done the slot is free again (the answer is again a timeout, not busy).
    let start = Instant::now();
    loop {
        let (_, _, m) = s.get_raw("/metrics");
        if m.contains("beliefnav_work_available 1") {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "the slot never came back:\n{m}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let (_, _, m) = s.get_raw("/metrics");
    assert!(
        m.contains(r#"route="/v1/ground",method="POST",status="503"} 2"#),
        "{m}"
    );
}

#[test]
fn sigterm_stops_gracefully() {
    let mut s = office(&[]);
    let (status, _) = s.get("/v1/health");
    assert_eq!(status, 200);
    let pid = s.child.id().to_string();
    let killed = std::process::Command::new("kill")
        .args(["-TERM", &pid])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let start = Instant::now();
    let code = loop {
        if let Some(code) = s.child.try_wait().expect("wait") {
            break code;
        }
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "still running after SIGTERM"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(code.success(), "exit {code:?}");
    std::thread::sleep(Duration::from_millis(100));
    let log = s.log();
    assert!(
        log.contains("shutting down") && log.contains("stopped"),
        "{log}"
    );
    // Request logs carry the request id.
    assert!(
        log.contains("request{id=1 method=GET path=/v1/health}"),
        "{log}"
    );
}

/// The handlers are in place once the port is printed: a signal sent at once (no request
/// first) still stops the server gracefully, for SIGTERM and for Ctrl-C's SIGINT alike.
#[test]
fn a_signal_right_after_the_port_is_printed_stops_gracefully() {
    for signal in ["-TERM", "-INT"] {
        let mut s = office(&[]);
        let pid = s.child.id().to_string();
        let killed = std::process::Command::new("kill")
            .args([signal, &pid])
            .status()
            .expect("kill runs");
        assert!(killed.success());
        let start = Instant::now();
        let code = loop {
            if let Some(code) = s.child.try_wait().expect("wait") {
                break code;
            }
            assert!(
                start.elapsed() < Duration::from_secs(10),
                "{signal}: still running"
            );
            std::thread::sleep(Duration::from_millis(20));
        };
        assert!(code.success(), "{signal}: exit {code:?}");
        std::thread::sleep(Duration::from_millis(100));
        let log = s.log();
        assert!(log.contains("shutting down"), "{signal}: {log}");
    }
}

#[test]
fn edited_files_reload_and_broken_edits_keep_the_last_good_engine() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (rules, map) = (dir.path().join("rules.ron"), dir.path().join("office.ron"));
    std::fs::copy(format!("{ROOT}/rules/default.ron"), &rules).expect("copy rules");
    let good = std::fs::read_to_string(format!("{ROOT}/maps/office.ron")).expect("map");
    std::fs::write(&map, &good).expect("write map");
    let s = Server::start_in(
        dir.path(),
        &[
            "--rules",
            "rules.ron",
            "--map",
            "office.ron",
            "--reload-poll-ms",
            "30",
        ],
    );
    let h0 = s.wait_health("the first engine", |h| h["generation"] == 1);
    let (_, g) = s.post("/v1/ground", &json!({"text": "the everest meeting room"}));
    assert_ne!(g["goal"]["id"], "124", "no everest yet: {g}");

    // A good edit: room 124 is renamed; the next request after the reload sees it.
    let renamed = good.replace(r#"name: Some("yosemite")"#, r#"name: Some("everest")"#);
    assert_ne!(renamed, good);
    std::fs::write(&map, &renamed).expect("edit map");
    let h1 = s.wait_health("the reload", |h| h["generation"] == 2);
    assert_ne!(h1["map"]["sha256"], h0["map"]["sha256"]);
    assert_eq!(h1["rules"]["sha256"], h0["rules"]["sha256"]);
    let (_, g) = s.post("/v1/ground", &json!({"text": "the everest meeting room"}));
    assert_eq!(g["goal"]["id"], "124", "{g}");

    // A broken edit: the diagnostic shows in health and the log, the last good map serves.
    std::fs::write(&map, renamed.replacen("areas: [", "areas: [[", 1)).expect("break map");
    let h2 = s.wait_health("the failed reload", |h| h["status"] == "degraded");
    let msg = h2["last_reload_error"]["message"]
        .as_str()
        .expect("message");
    assert!(msg.contains("office.ron") && msg.contains("RON"), "{msg}");
    assert_eq!(h2["generation"], 2);
    let (status, g) = s.post("/v1/ground", &json!({"text": "the everest meeting room"}));
    assert_eq!((status, g["goal"]["id"].as_str()), (200, Some("124")));
    assert!(s
        .log()
        .contains("reload failed, still serving the last good rules and map"));

    // A broken rule file likewise; fixing both files recovers.
    // (Rules first: between the two writes both files are broken, never both good.)
    let rules_text = std::fs::read_to_string(&rules).expect("rules");
    std::fs::write(&rules, rules_text.replacen("top_k: 5", "top_k: 0", 1)).expect("break rules");
    std::fs::write(&map, &renamed).expect("fix map");
    let h3 = s.wait_health("the rules error", |h| {
        h["last_reload_error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("top_k"))
    });
    assert_eq!(h3["generation"], 2);
    std::fs::write(&rules, &rules_text).expect("fix rules");
    let h4 = s.wait_health("the recovery", |h| h["status"] == "ok");
    assert_eq!(h4["generation"], 3);
    assert!(h4["last_reload_error"].is_null());
}

#[test]
fn the_page_and_its_files_are_served() {
    let s = office(&[]);
    let (status, kind, html) = s.get_raw("/");
    assert_eq!(status, 200);
    assert!(kind.starts_with("text/html"), "{kind}");
    assert!(html.contains(r#"<script src="/app.js">"#) && html.contains(r#"id="phrase""#));
    let (status, kind, js) = s.get_raw("/app.js");
    assert_eq!(status, 200);
    assert!(kind.starts_with("text/javascript"));
    assert!(js.contains("/v1/ground") && js.contains("/v1/map?frame=map"));
    let (status, text) = s.post_raw("/v1/svg", &json!({"text": PHRASE}).to_string());
    assert_eq!(status, 200);
    assert!(text.starts_with("<svg") && text.contains("goal meeting room yosemite (124)"));
}
