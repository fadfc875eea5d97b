//! The GeoJSON loader: structure-aware feature collections, or raw text.
#![no_main]

use arbitrary::Arbitrary;
use beliefnav_fuzz::gj::{self, Feature};
use libfuzzer_sys::fuzz_target;
use serde_json::json;

#[derive(Debug, Arbitrary)]
enum Input {
    Features(Vec<Feature>),
    Text(String),
}

fuzz_target!(|input: Input| {
    let text = match input {
        Input::Text(t) => t,
        Input::Features(fs) => {
            let features: Vec<_> = fs
                .iter()
                .map(|f| {
                    let doors: Vec<_> = f.doors.iter().map(|d| json!(d.to_string())).collect();
                    json!({"type": "Feature", "geometry": gj::geometry(&f.geometry), "properties": {
                        "id": gj::id(&f.id), "category": f.category, "name": f.name,
                        "level": f.level.map(|l| l.to_string()), "doors": doors}})
                })
                .collect();
            json!({"type": "FeatureCollection", "features": features}).to_string()
        }
    };
    if let Ok(raw) = beliefnav_engine::map::geojson::parse_geojson(&text, "fuzz.geojson") {
        beliefnav_fuzz::check_map(raw);
    }
});
