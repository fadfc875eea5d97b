//! Helpers shared by the tests of the relations in `engine/src/relations/` (frames, floors,
//! outline, walls): the shipped rules and maps, small hand-built maps, and trace lookups.
#![allow(dead_code)]

use beliefnav_engine::map::{Map, RawArea, RawMap};
use beliefnav_engine::result::Grounding;
use beliefnav_engine::{rules::Rules, Engine};

pub const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// The shipped rules, loaded once per test binary and shared by every engine.
pub fn rules() -> std::sync::Arc<Rules> {
    static RULES: std::sync::OnceLock<std::sync::Arc<Rules>> = std::sync::OnceLock::new();
    RULES
        .get_or_init(|| {
            Rules::load(format!("{ROOT}/rules/default.ron").as_ref())
                .unwrap()
                .into()
        })
        .clone()
}

/// An engine on a map of the repository (`maps/spine.geojson`).
pub fn engine(map: &str) -> Engine {
    let rules = rules();
    let map = Map::load(format!("{ROOT}/{map}").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

/// One level of the real PolyMap IMDF folder (maps/polymap-imdf, Apache-2.0).
pub fn imdf_level(level: &str) -> Engine {
    let rules = rules();
    let opts = beliefnav_engine::map::LoadOptions {
        level: Some(level),
        ..Default::default()
    };
    let path = format!("{ROOT}/maps/polymap-imdf");
    let map = Map::load_with(path.as_ref(), &opts, &rules.file.map).unwrap();
    Engine::new(map, rules)
}

/// The words of a parsed command's head, as read.
pub fn head_words(c: &beliefnav_grammar::Command) -> Vec<&str> {
    let head = &c.destination.head;
    head.words.iter().map(|w| w.text.as_str()).collect()
}

pub fn engine_of(raw: RawMap) -> Engine {
    let rules = rules();
    let map = Map::from_raw(raw, &rules.file.map).unwrap();
    Engine::new(map, rules)
}

/// A map of the given areas, doors inferred from shared walls.
pub fn raw_map(name: &str, areas: Vec<RawArea>) -> RawMap {
    RawMap {
        robot_frame: None,
        name: name.into(),
        north: 90.0,
        georef: None,
        start: None,
        areas,
        doors: vec![],
    }
}

/// An axis-aligned rectangle area.
pub fn rect(id: &str, category: &str, x0: f64, y0: f64, x1: f64, y1: f64) -> RawArea {
    RawArea::new(id, category, vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
}

pub fn goal(g: &Grounding) -> String {
    g.goal.as_ref().map(|g| g.id.clone()).unwrap_or_default()
}

/// The note of the first trace step whose rule starts with `rule`.
pub fn note(g: &Grounding, rule: &str) -> String {
    g.trace
        .iter()
        .find(|t| t.chain.rule.starts_with(rule))
        .and_then(|t| t.note.clone())
        .unwrap_or_default()
}
