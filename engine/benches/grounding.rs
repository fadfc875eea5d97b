//! Speed and scale of grounding: `cargo bench -p beliefnav-engine --bench grounding`.
//!
//! Groups: `parse` (grammar only), `office` (one bench per update type on maps/office.ron, full
//! `Engine::ground` and, under `office-updates`, the same phrases pre-parsed), `plan`, `load`
//! (map load and engine build at 84, 1,000 and 10,000 areas) and `campus-1000` /
//! `campus-10000` (grounding on generated campuses, engine built outside the timed loop).
//! Timings are kept short so that the whole run stays within about three minutes;
//! BENCHMARKS.md has the figures and how they were taken.

use std::hint::black_box;
use std::time::Duration;

use beliefnav_engine::map::{Map, RawMap};
use beliefnav_engine::plan::Planner;
use beliefnav_engine::rules::Rules;
use beliefnav_engine::{gen, Engine};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion, SamplingMode};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

#[path = "shared/phrases.rs"]
mod phrases;
#[path = "shared/scale.rs"]
mod scale;
use phrases::OFFICE;

fn rules_text() -> String {
    std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).expect("rules/default.ron")
}

fn rules() -> Rules {
    Rules::from_str(&rules_text(), "rules/default.ron").expect("default rules load")
}

fn office_path() -> String {
    format!("{ROOT}/maps/office.ron")
}

fn office_engine() -> Engine {
    let rules = rules();
    let map = Map::load(office_path().as_ref(), &rules.file.map).expect("office map loads");
    Engine::new(map, rules)
}

fn campus_engine(raw: RawMap) -> Engine {
    let rules = rules();
    let map = Map::from_raw(raw, &rules.file.map).expect("campus validates");
    Engine::new(map, rules)
}

/// Phrases whose words the generated campus has: its first named meeting room, kitchens, exits.
fn campus_phrases(map: &Map) -> Vec<(&'static str, String)> {
    let named = map
        .areas
        .iter()
        .find(|a| a.name.is_some() && a.category == "room")
        .expect("a named meeting room");
    let name = named.name.clone().expect("named");
    vec![
        ("precise", format!("the {name} meeting room")),
        ("room-number", format!("go to room {}", named.aliases[0])),
        (
            "proximity",
            format!("the kitchen near the {name} meeting room"),
        ),
        (
            "5-step",
            format!("the phone room near the kitchen and south of {name}"),
        ),
        ("broad", "the meeting room near the west exit".to_string()),
    ]
}

fn parse(c: &mut Criterion) {
    let rules = rules();
    let mut g = c.benchmark_group("parse");
    for &(kind, phrase) in [OFFICE[0], OFFICE[5]].iter() {
        g.bench_function(kind, |b| {
            b.iter(|| rules.grammar.parse(black_box(phrase)).expect("parses"))
        });
    }
    g.finish();
}

fn office(c: &mut Criterion) {
    let engine = office_engine();
    let mut g = c.benchmark_group("office");
    for &(kind, phrase) in OFFICE {
        g.bench_function(kind, |b| {
            b.iter(|| engine.ground(black_box(phrase)).expect("parses"))
        });
    }
    g.finish();
    // The same phrases without the parse: the updates alone.
    let mut g = c.benchmark_group("office-updates");
    for &(kind, phrase) in OFFICE {
        let cmd = engine.rules.grammar.parse(phrase).expect("parses");
        g.bench_function(kind, |b| {
            b.iter(|| engine.ground(black_box(&cmd)).expect("grounds"))
        });
    }
    g.finish();
}

fn plan(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan");
    let engine = office_engine();
    let goal = engine.ground(OFFICE[5].1).expect("parses");
    for planner in [Planner::Shortest, Planner::Dfs] {
        g.bench_function(format!("office-{}", planner.name()), |b| {
            b.iter(|| {
                engine
                    .plan(black_box(&goal), Some("lobby"), planner)
                    .expect("ids exist")
            })
        });
    }
    // Across the 10,000-area campus: from the first building's west exit to a room of the last.
    let engine = campus_engine(gen::campus(10_000, 5, 1));
    let last = engine
        .map
        .areas
        .iter()
        .rev()
        .find(|a| a.category == "room")
        .expect("a room");
    let goal = engine
        .ground(&format!("go to room {}", last.aliases[0]))
        .expect("parses");
    assert_eq!(
        goal.goal.as_ref().map(|g| g.id.as_str()),
        Some(last.id.as_str())
    );
    g.bench_function("campus-10000-shortest", |b| {
        b.iter(|| {
            engine
                .plan(black_box(&goal), None, Planner::Shortest)
                .expect("ids exist")
        })
    });
    g.finish();
}

fn load(c: &mut Criterion) {
    let text = rules_text();
    let params = rules().file.map;
    let mut g = c.benchmark_group("load");
    g.bench_function("rules-compile", |b| {
        b.iter(|| Rules::from_str(black_box(&text), "rules/default.ron").expect("rules"))
    });
    // Ten times the phrases of every class: loading must grow at most linearly with them.
    let ten = scale::scaled(&text, &rules().file.vocabulary, 10);
    g.bench_function("rules-compile-10x", |b| {
        b.iter(|| Rules::from_str(black_box(&ten), "rules-10x.ron").expect("rules"))
    });
    g.bench_function("office-map", |b| {
        b.iter(|| Map::load(black_box(office_path().as_ref()), &params).expect("loads"))
    });
    for n in [1000, 10_000] {
        g.bench_function(format!("gen-{n}"), |b| {
            b.iter(|| gen::campus(black_box(n), 5, 1))
        });
    }
    // `*-map` is Map::from_raw alone; `*-engine` adds Engine::new, with rules compiled once
    // and shared (Engine::new takes an `Arc<Rules>`).
    let shared = std::sync::Arc::new(rules());
    let fresh = || shared.clone();
    let office = beliefnav_engine::map::load_raw(office_path().as_ref()).expect("office map");
    for (name, raw) in [
        ("office-84".to_string(), office),
        ("campus-1000".into(), gen::campus(1000, 5, 1)),
        ("campus-10000".into(), gen::campus(10_000, 5, 1)),
    ] {
        if raw.areas.len() >= 10_000 {
            g.sampling_mode(SamplingMode::Flat)
                .measurement_time(Duration::from_secs(4));
        }
        g.sample_size(if raw.areas.len() >= 10_000 { 10 } else { 20 });
        g.bench_function(format!("{name}-map"), |b| {
            b.iter_batched(
                || raw.clone(),
                |raw| Map::from_raw(raw, &params).expect("valid"),
                BatchSize::LargeInput,
            )
        });
        // The wings ("the west wing"), read from the floor's shape the first time a command
        // names one (map/wings.rs): computed afresh each iteration, not from the map's cache.
        let map = Map::from_raw(raw.clone(), &params).expect("valid");
        g.bench_function(format!("{name}-wings"), |b| {
            b.iter(|| beliefnav_engine::map::wings::Wings::of_map(black_box(&map)))
        });
        g.bench_function(format!("{name}-engine"), |b| {
            b.iter_batched(
                || (raw.clone(), fresh()),
                |(raw, rules)| Engine::new(Map::from_raw(raw, &params).expect("valid"), rules),
                BatchSize::PerIteration,
            )
        });
    }
    g.finish();
}

fn campus(c: &mut Criterion) {
    for n in [1000, 10_000] {
        let engine = campus_engine(gen::campus(n, 5, 1));
        let mut g = c.benchmark_group(format!("campus-{n}"));
        g.sample_size(30);
        for (kind, phrase) in campus_phrases(&engine.map) {
            g.bench_function(kind, |b| {
                b.iter(|| engine.ground(black_box(&phrase)).expect("parses"))
            });
        }
        g.finish();
    }
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_millis(1500))
        .sample_size(50)
}

criterion_group! { name = benches; config = config(); targets = parse, office, plan, load, campus }
criterion_main!(benches);
