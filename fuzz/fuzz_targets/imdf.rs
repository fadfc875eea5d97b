//! The IMDF loader on structure-aware folders: levels, units and openings written to a
//! scratch folder, loaded, then checked like every map.
#![no_main]

use std::sync::OnceLock;

use arbitrary::Arbitrary;
use beliefnav_engine::map::imdf::{load_imdf_with_warnings, ImdfOptions};
use beliefnav_fuzz::gj::{self, Geometry, Id};
use libfuzzer_sys::fuzz_target;
use serde_json::json;

#[derive(Debug, Arbitrary)]
struct Level {
    id: u8,
    short_name: Option<String>,
    ordinal: Option<i8>,
    building: Option<u8>,
}

#[derive(Debug, Arbitrary)]
struct Unit {
    id: Id,
    level: u8,
    category: Option<String>,
    name: Option<String>,
    alt_name: Option<String>,
    geometry: Geometry,
}

#[derive(Debug, Arbitrary)]
struct Opening {
    level: u8,
    geometry: Geometry,
}

#[derive(Debug, Arbitrary)]
struct Folder {
    levels: Vec<Level>,
    units: Vec<Unit>,
    openings: Vec<Opening>,
    /// Select one level by its short name.
    select: Option<String>,
}

fn collection(features: Vec<serde_json::Value>) -> String {
    json!({"type": "FeatureCollection", "features": features}).to_string()
}

fuzz_target!(|f: Folder| {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    let dir = DIR.get_or_init(|| tempfile::tempdir().expect("scratch folder")).path();
    let levels = f.levels.iter().map(|l| json!({"type": "Feature", "id": format!("L{}", l.id), "geometry": null,
        "properties": {"short_name": {"en": l.short_name}, "ordinal": l.ordinal,
        "building_ids": l.building.map(|b| vec![format!("B{b}")])}})).collect();
    let units = f.units.iter().map(|u| json!({"type": "Feature", "id": gj::id(&u.id), "geometry": gj::geometry(&u.geometry),
        "properties": {"level_id": format!("L{}", u.level), "category": u.category,
        "name": u.name.as_ref().map(|n| json!({"en": n})), "alt_name": u.alt_name.as_ref().map(|n| json!({"en": n}))}})).collect();
    let openings = f.openings.iter().map(|o| json!({"type": "Feature", "id": "o", "geometry": gj::geometry(&o.geometry),
        "properties": {"level_id": format!("L{}", o.level)}})).collect();
    for (name, text) in [("level", collection(levels)), ("unit", collection(units)), ("opening", collection(openings))] {
        std::fs::write(dir.join(format!("{name}.geojson")), text).expect("scratch write");
    }
    let opts = ImdfOptions { level: f.select, ..ImdfOptions::default() };
    if let Ok((raw, _)) = load_imdf_with_warnings(dir, &opts) {
        beliefnav_fuzz::check_map(raw);
    }
});
