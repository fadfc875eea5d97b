//! Load time, per-query latency and peak memory at a given map size.
//!
//! `cargo run --release -p beliefnav-engine --example scale -- --areas 10000`
//! (`--areas 0` uses maps/office.ron; `--floors F --seed S --queries Q` as well).
//! Queries cycle through a fixed phrase set; each is timed alone after one warm-up pass.
//! Peak RSS is read from /proc/self/status (VmHWM) at the end; `/usr/bin/time -v` agrees.

#[path = "../benches/shared/phrases.rs"]
mod phrases;

use std::time::{Duration, Instant};

use beliefnav_engine::{gen, map::Map, rules::Rules, Engine};

fn arg(name: &str, default: usize) -> usize {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .map(|v| v.parse().expect("a number"))
        .unwrap_or(default)
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Phrases for a generated campus, built from names the campus really has.
pub fn campus_phrases(map: &Map) -> Vec<(&'static str, String)> {
    let named = map
        .areas
        .iter()
        .find(|a| a.name.is_some() && a.category == "room")
        .expect("a named meeting room");
    let name = named.name.clone().unwrap();
    let (first, second) = name.split_once(' ').unwrap();
    let typo = format!("{first} {}", &second[..second.len() - 1]);
    vec![
        ("precise", format!("the {name} meeting room")),
        ("room number", format!("go to room {}", named.aliases[0])),
        ("typo", format!("the {typo} meeting room")),
        (
            "proximity",
            format!("the kitchen near the {name} meeting room"),
        ),
        ("directional", format!("the office to the north of {name}")),
        (
            "5-step",
            format!("the phone room near the kitchen and south of {name}"),
        ),
        ("broad", "the meeting room near the west exit".to_string()),
    ]
}

pub fn office_phrases() -> Vec<(&'static str, String)> {
    phrases::OFFICE
        .iter()
        .map(|&(k, p)| (k, p.to_string()))
        .collect()
}

fn main() {
    let areas = arg("--areas", 0);
    let floors = arg("--floors", 5);
    let seed = arg("--seed", 1) as u64;
    let queries = arg("--queries", 100);
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let rules = Rules::load(format!("{root}/rules/default.ron").as_ref()).expect("rules");

    let t = Instant::now();
    let raw = if areas == 0 {
        beliefnav_engine::map::load_raw(format!("{root}/maps/office.ron").as_ref())
            .expect("office map")
    } else {
        gen::campus(areas, floors, seed)
    };
    let t_raw = t.elapsed();
    let t = Instant::now();
    let map = Map::from_raw(raw, &rules.file.map).expect("valid map");
    let t_map = t.elapsed();
    let t = Instant::now();
    let engine = Engine::new(map, rules);
    let t_engine = t.elapsed();
    println!(
        "map: {} ({} areas, {} doors, {} terms)\nload: {} {:.1} ms, Map::from_raw {:.1} ms, Engine::new {:.1} ms",
        engine.map.name,
        engine.map.len(),
        engine.map.doors.len(),
        engine.index.len(),
        if areas == 0 { "read+parse RON" } else { "gen::campus" },
        ms(t_raw),
        ms(t_map),
        ms(t_engine)
    );

    let phrases = if areas == 0 {
        office_phrases()
    } else {
        campus_phrases(&engine.map)
    };
    // Warm-up pass, which also shows what each phrase grounds to.
    for (kind, p) in &phrases {
        let g = engine.ground(p).expect("parses");
        println!(
            "  {kind:<12} {p:?} -> {} ({:?}, {} steps)",
            g.goal.as_ref().map(|g| g.label.as_str()).unwrap_or("-"),
            g.status,
            g.steps
        );
    }
    let mut per: Vec<Vec<Duration>> = vec![Vec::new(); phrases.len()];
    let t_all = Instant::now();
    for q in 0..queries {
        let k = q % phrases.len();
        let t = Instant::now();
        let g = engine.ground(&phrases[k].1).expect("parses");
        per[k].push(t.elapsed());
        std::hint::black_box(g);
    }
    let wall = t_all.elapsed();
    let pct = |v: &mut Vec<Duration>, p: f64| {
        v.sort();
        v[((v.len() - 1) as f64 * p).round() as usize]
    };
    println!(
        "{:<12} {:>6} {:>9} {:>9} {:>9}",
        "query", "n", "p50 ms", "p90 ms", "max ms"
    );
    let mut all: Vec<Duration> = per.iter().flatten().copied().collect();
    for ((kind, _), v) in phrases.iter().zip(per.iter_mut()) {
        if v.is_empty() {
            continue;
        }
        let (p50, p90, max) = (pct(v, 0.5), pct(v, 0.9), pct(v, 1.0));
        println!(
            "{kind:<12} {:>6} {:>9.3} {:>9.3} {:>9.3}",
            v.len(),
            ms(p50),
            ms(p90),
            ms(max)
        );
    }
    let (p50, p90, max) = (pct(&mut all, 0.5), pct(&mut all, 0.9), pct(&mut all, 1.0));
    println!(
        "{:<12} {:>6} {:>9.3} {:>9.3} {:>9.3}   ({queries} queries in {:.1} ms)",
        "all",
        all.len(),
        ms(p50),
        ms(p90),
        ms(max),
        ms(wall)
    );
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    if let Some(l) = status.lines().find(|l| l.starts_with("VmHWM")) {
        println!("peak RSS: {}", l.trim_start_matches("VmHWM:").trim());
    }
}
