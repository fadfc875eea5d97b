//! `beliefnav serve` with several maps (`--maps DIR`, `--map ID=PATH`): the maps listed and
//! answered by id, the single-map endpoints, maps added, removed and broken while serving, and
//! the rules compiled once for all of them. Two or three small maps in a temp folder; the
//! 100-map load test is a benchmark (BENCHMARKS.md), not a test.

use crate::server;

use std::path::Path;
use std::time::{Duration, Instant};

use serde_json::{json, Value};
use server::{Server, ROOT};
use sha2::{Digest, Sha256};

/// A folder `maps/` with `office.ron` and a generated 40-area `campus.ron`, and a copy of
/// the rules beside it.
fn fleet_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    let maps = dir.path().join("maps");
    std::fs::create_dir(&maps).expect("maps folder");
    std::fs::copy(format!("{ROOT}/maps/office.ron"), maps.join("office.ron")).expect("office");
    gen_campus(&maps.join("campus.ron"), 1);
    std::fs::copy(
        format!("{ROOT}/rules/default.ron"),
        dir.path().join("rules.ron"),
    )
    .expect("rules");
    dir
}

/// `beliefnav gen campus --areas 40 --floors 1 --seed SEED -o PATH`.
fn gen_campus(path: &Path, seed: u32) {
    let ok = std::process::Command::new(env!("CARGO_BIN_EXE_beliefnav"))
        .env("BELIEFNAV_EMBEDDER", "lexical")
        .args(["gen", "campus", "--areas", "40", "--floors", "1"])
        .args(["--seed", &seed.to_string(), "-o"])
        .arg(path)
        .status()
        .expect("gen runs");
    assert!(ok.success());
}

fn serve_dir(dir: &Path, extra: &[&str]) -> Server {
    let mut args = vec![
        "--rules",
        "rules.ron",
        "--maps",
        "maps",
        "--reload-poll-ms",
        "30",
    ];
    args.extend_from_slice(extra);
    Server::start_in(dir, &args)
}

fn sha256_of(path: &Path) -> String {
    let bytes = std::fs::read(path).expect("read");
    Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The entry of map `id` in a `maps` array.
fn entry<'a>(maps: &'a Value, id: &str) -> Option<&'a Value> {
    maps.as_array()?.iter().find(|m| m["id"] == id)
}

fn ids(maps: &Value) -> Vec<String> {
    maps.as_array()
        .expect("an array")
        .iter()
        .map(|m| m["id"].as_str().expect("an id").to_string())
        .collect()
}

/// Waits until `/v1/maps` satisfies `ok`, at most 10 s.
fn wait_maps(s: &Server, what: &str, ok: impl Fn(&Value) -> bool) -> Value {
    let start = Instant::now();
    loop {
        let (_, m) = s.get("/v1/maps");
        if ok(&m["maps"]) {
            return m;
        }
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "/v1/maps never showed {what}: {m}\n{}",
            s.log()
        );
        std::thread::sleep(Duration::from_millis(30));
    }
}

fn goal(s: &Server, path: &str, text: &str) -> (u16, Value) {
    let (status, g) = s.post(path, &json!({ "text": text }));
    (status, g["goal"]["id"].clone())
}

#[test]
fn a_folder_of_maps_is_listed_and_each_map_answers_by_its_id() {
    let dir = fleet_dir();
    let s = serve_dir(dir.path(), &[]);
    let (status, list) = s.get("/v1/maps");
    assert_eq!(status, 200);
    let maps = &list["maps"];
    assert_eq!(ids(maps), ["campus", "office"]);
    let office = entry(maps, "office").expect("office");
    assert_eq!(office["areas"], 84);
    assert_eq!(office["name"], "beliefnav demo office, floor 1");
    assert_eq!(office["generation"], 1);
    assert_eq!(office["status"], "ok");
    assert_eq!(
        office["sha256"],
        sha256_of(&dir.path().join("maps/office.ron"))
    );
    let campus = entry(maps, "campus").expect("campus");
    assert_eq!(campus["areas"], 40);
    assert!(!campus["levels"].as_array().expect("levels").is_empty());
    assert_eq!(
        list["rules"]["sha256"],
        sha256_of(&dir.path().join("rules.ron"))
    );

    // The same phrase kinds, answered from the map named.
    assert_eq!(
        goal(&s, "/v1/maps/office/ground", "room 124"),
        (200, json!("124"))
    );
    assert_eq!(
        goal(&s, "/v1/maps/campus/ground", "room 1-103"),
        (200, json!("B1-1-103"))
    );
    let (_, on_office) = goal(&s, "/v1/maps/office/ground", "room 1-103");
    assert_ne!(on_office, json!("B1-1-103"), "office has no such room");
    let (status, p) = s.post("/v1/maps/campus/plan", &json!({"to": "B1-1-103"}));
    assert_eq!(status, 200, "{p}");
    assert_eq!(p["plan"]["areas"][0], "B1-exit-w", "the campus's start");
    let (status, m) = s.get("/v1/maps/campus?frame=map");
    assert_eq!(
        (status, m["features"].as_array().map(Vec::len)),
        (200, Some(40))
    );
    let (status, svg) = s.post_raw(
        "/v1/maps/office/svg",
        &json!({"text": "room 124"}).to_string(),
    );
    assert!(status == 200 && svg.starts_with("<svg"), "{status} {svg}");
    // Request errors are today's, on any map.
    let (status, e) = s.post("/v1/maps/office/plan", &json!({"to": "12"}));
    assert_eq!((status, e["code"].as_str()), (422, Some("unknown_area")));
}

#[test]
fn an_unknown_map_id_is_a_404_with_a_did_you_mean() {
    let dir = fleet_dir();
    let s = serve_dir(dir.path(), &[]);
    let (status, e) = s.post("/v1/maps/ofice/ground", &json!({"text": "room 124"}));
    assert_eq!(
        (status, e["code"].as_str()),
        (404, Some("unknown_map")),
        "{e}"
    );
    assert!(e["message"].as_str().unwrap().contains("`ofice`"), "{e}");
    let help = e["help"].as_str().unwrap();
    assert!(help.contains("did you mean `office`?"), "{help}");
    assert!(help.contains("`campus`, `office`"), "{help}");
    let (status, e) = s.get("/v1/maps/warehouse");
    assert_eq!((status, e["code"].as_str()), (404, Some("unknown_map")));
    assert!(!e["help"].as_str().unwrap().contains("did you mean"), "{e}");
}

#[test]
fn the_endpoints_without_an_id_serve_one_map_and_name_the_ids_when_there_are_several() {
    let dir = fleet_dir();
    let s = serve_dir(dir.path(), &[]);
    for (path, body) in [
        ("/v1/ground", json!({"text": "room 124"})),
        ("/v1/plan", json!({"to": "124"})),
        ("/v1/svg", json!({"text": "room 124"})),
    ] {
        let (status, e) = s.post(path, &body);
        assert_eq!(
            (status, e["code"].as_str()),
            (400, Some("map_required")),
            "{path}: {e}"
        );
        let help = e["help"].as_str().unwrap();
        let last = path.rsplit('/').next().unwrap();
        assert!(
            help.contains(&format!("/v1/maps/{{id}}/{last}"))
                && help.contains("`campus`, `office`"),
            "{path}: {help}"
        );
    }
    let (status, e) = s.get("/v1/map");
    assert_eq!((status, e["code"].as_str()), (400, Some("map_required")));

    // One map under an id of its own: both forms answer.
    let one = Server::start(&[
        "--rules",
        "rules/default.ron",
        "--map",
        "hq=maps/office.ron",
    ]);
    assert_eq!(goal(&one, "/v1/ground", "room 124"), (200, json!("124")));
    assert_eq!(
        goal(&one, "/v1/maps/hq/ground", "room 124"),
        (200, json!("124"))
    );
    let (_, list) = one.get("/v1/maps");
    assert_eq!(ids(&list["maps"]), ["hq"]);
    let (status, m) = one.get("/v1/map");
    assert_eq!(
        (status, m["type"].as_str()),
        (200, Some("FeatureCollection"))
    );
    let (_, h) = one.get("/v1/health");
    assert_eq!(
        (h["generation"].as_u64(), h["map"]["areas"].as_u64()),
        (Some(1), Some(84))
    );
}

#[test]
fn maps_come_go_and_break_while_serving_without_touching_the_others() {
    let dir = fleet_dir();
    let maps = dir.path().join("maps");
    // A map broken from the start: reported, the others serve.
    std::fs::write(maps.join("annex.ron"), "(name: \"annex\", areas: [").expect("annex");
    let s = serve_dir(dir.path(), &[]);
    let h = s.wait_health("the broken annex", |h| h["status"] == "degraded");
    assert_eq!(h["broken"], json!(["annex"]), "{h}");
    let annex = entry(&h["maps"], "annex").expect("annex listed");
    assert_eq!(annex["status"], "unavailable");
    let msg = annex["error"]["message"].as_str().expect("a message");
    assert!(msg.contains("annex.ron"), "{msg}");
    let (status, e) = s.post("/v1/maps/annex/ground", &json!({"text": "room 124"}));
    assert_eq!(
        (status, e["code"].as_str()),
        (503, Some("map_unavailable")),
        "{e}"
    );
    assert_eq!(
        goal(&s, "/v1/maps/office/ground", "room 124"),
        (200, json!("124"))
    );

    // Added: served without a restart.
    gen_campus(&maps.join("campus-b.ron"), 2);
    wait_maps(&s, "campus-b", |m| entry(m, "campus-b").is_some());
    let (status, g) = s.post("/v1/maps/campus-b/ground", &json!({"text": "room 1-103"}));
    assert_eq!(
        (status, g["goal"]["id"].as_str()),
        (200, Some("B1-1-103")),
        "{g}"
    );

    // The annex fixed: it loads; an edit that breaks the office keeps its last good engine.
    std::fs::copy(format!("{ROOT}/maps/office.ron"), maps.join("annex.ron")).expect("fix");
    wait_maps(&s, "the annex loaded", |m| {
        entry(m, "annex").is_some_and(|a| a["status"] == "ok")
    });
    std::fs::write(maps.join("office.ron"), "(areas: [[").expect("break office");
    let h = s.wait_health("the broken office", |h| h["broken"] == json!(["office"]));
    let office = entry(&h["maps"], "office").expect("office");
    assert_eq!(
        (office["status"].as_str(), office["generation"].as_u64()),
        (Some("degraded"), Some(1))
    );
    assert_eq!(
        goal(&s, "/v1/maps/office/ground", "room 124"),
        (200, json!("124"))
    );
    let campus = entry(&h["maps"], "campus").expect("campus");
    assert_eq!(
        (campus["status"].as_str(), campus["generation"].as_u64()),
        (Some("ok"), Some(1))
    );

    // Removed: gone, and a 404 with the others suggested.
    std::fs::remove_file(maps.join("campus-b.ron")).expect("remove");
    wait_maps(&s, "campus-b gone", |m| entry(m, "campus-b").is_none());
    let (status, e) = s.post("/v1/maps/campus-b/ground", &json!({"text": "room 1-103"}));
    assert_eq!(status, 404, "{e}");
    assert!(
        e["help"]
            .as_str()
            .unwrap()
            .contains("did you mean `campus`?"),
        "{e}"
    );
}

#[test]
fn a_map_edit_keeps_the_compiled_rules_and_a_rules_edit_rebuilds_every_map_once() {
    let dir = fleet_dir();
    let s = serve_dir(dir.path(), &[]);
    let (office_map, rules) = (
        dir.path().join("maps/office.ron"),
        dir.path().join("rules.ron"),
    );
    let (_, h) = s.get("/v1/health");
    assert_eq!(
        (
            h["rules"]["compiles"].as_u64(),
            h["rules"]["generation"].as_u64()
        ),
        (Some(1), Some(1))
    );

    // A map edit: that map only is rebuilt, on the rules compiled at start.
    let text = std::fs::read_to_string(&office_map).expect("office");
    let renamed = text.replace(r#"name: Some("yosemite")"#, r#"name: Some("everest")"#);
    std::fs::write(&office_map, renamed).expect("edit");
    let m = wait_maps(&s, "the office rebuilt", |m| {
        entry(m, "office").is_some_and(|o| o["generation"] == 2)
    });
    assert_eq!(
        goal(&s, "/v1/maps/office/ground", "the everest meeting room"),
        (200, json!("124"))
    );
    assert_eq!(entry(&m["maps"], "campus").unwrap()["generation"], 1, "{m}");
    assert_eq!(entry(&m["maps"], "office").unwrap()["rules_generation"], 1);
    assert_eq!(
        (
            m["rules"]["compiles"].as_u64(),
            m["rules"]["generation"].as_u64()
        ),
        (Some(1), Some(1)),
        "a map reload compiles no rules: {m}"
    );
    let (_, _, metrics) = s.get_raw("/metrics");
    assert!(
        metrics.contains("beliefnav_rules_compiles_total 1\n"),
        "{metrics}"
    );
    assert!(
        metrics.contains("beliefnav_map_generation{map=\"office\"} 2\n"),
        "{metrics}"
    );

    // A rules edit: compiled once, every map rebuilt on it.
    let text = std::fs::read_to_string(&rules).expect("rules");
    std::fs::write(&rules, text.replacen("top_k: 5", "top_k: 3", 1)).expect("edit rules");
    let m = wait_maps(&s, "every map on the new rules", |m| {
        m.as_array()
            .is_some_and(|a| a.iter().all(|e| e["rules_generation"] == 2))
    });
    assert_eq!(
        (
            m["rules"]["compiles"].as_u64(),
            m["rules"]["generation"].as_u64()
        ),
        (Some(2), Some(2))
    );
    assert_eq!(entry(&m["maps"], "office").unwrap()["generation"], 3);
    assert_eq!(entry(&m["maps"], "campus").unwrap()["generation"], 2);
    let (_, g) = s.post("/v1/maps/campus/ground", &json!({"text": "the office"}));
    assert_eq!(g["top"].as_array().map(Vec::len), Some(3), "{g}");
}
