//! The served map as a GeoJSON FeatureCollection (`GET /v1/map`): one feature per area with
//! its id, label and kind, in WGS84 when the map is georeferenced (RFC 7946 wants lon/lat),
//! else in map metres, or in map metres on request (`?frame=map`, what the page draws in).

use beliefnav_engine::map::geometry::P2;
use beliefnav_engine::map::Map;
use serde_json::{json, Value};

/// Which coordinates to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coords {
    Wgs84,
    Metres,
}

/// The map as GeoJSON; `Wgs84` falls back to metres on a map without georeference.
pub fn feature_collection(map: &Map, wanted: Coords) -> Value {
    let coords = match (wanted, map.georef) {
        (Coords::Wgs84, Some(_)) => Coords::Wgs84,
        _ => Coords::Metres,
    };
    let pt = |p: &P2| -> Value {
        match (coords, map.georef) {
            (Coords::Wgs84, Some(g)) => {
                let (lon, lat) = g.unproject(p.x, p.y);
                json!([r(lon, 1e7), r(lat, 1e7)])
            }
            _ => json!([r(p.x, 1e3), r(p.y, 1e3)]),
        }
    };
    // GeoJSON rings are closed and outer rings counter-clockwise, as the map keeps them.
    let ring = |ring: &[P2]| -> Value {
        let mut v: Vec<Value> = ring.iter().map(pt).collect();
        if let Some(first) = ring.first() {
            v.push(pt(first));
        }
        Value::Array(v)
    };
    let features: Vec<Value> = map
        .areas
        .iter()
        .map(|a| {
            let polygons: Vec<Value> = a
                .shapes
                .iter()
                .map(|s| {
                    let mut rings = vec![ring(&s.outer)];
                    rings.extend(s.holes.iter().map(|h| ring(h)));
                    Value::Array(rings)
                })
                .collect();
            let geometry = if polygons.len() == 1 {
                json!({"type": "Polygon", "coordinates": polygons[0]})
            } else {
                json!({"type": "MultiPolygon", "coordinates": polygons})
            };
            json!({
                "type": "Feature",
                "id": a.id,
                "geometry": geometry,
                "properties": {
                    "id": a.id,
                    "label": a.label(),
                    "category": a.category,
                    "subcategory": a.subcategory,
                    "name": a.name,
                    "level": a.level,
                    "goal": pt(&a.goal),
                    "centroid": pt(&a.centroid),
                },
            })
        })
        .collect();
    let doors: Vec<Value> = map
        .doors
        .iter()
        .map(|d| json!({"a": map.areas[d.a].id, "b": map.areas[d.b].id, "point": pt(&d.point)}))
        .collect();
    json!({
        "type": "FeatureCollection",
        "name": map.name,
        "coordinates": match coords { Coords::Wgs84 => "wgs84", Coords::Metres => "map_metres" },
        "georeferenced": map.georef.is_some(),
        "start": map.start.map(|s| map.areas[s].id.clone()),
        "bbox": match coords {
            Coords::Wgs84 => {
                let (lo, hi) = (pt(&map.lo), pt(&map.hi));
                json!([lo[0], lo[1], hi[0], hi[1]])
            }
            Coords::Metres => json!([r(map.lo.x, 1e3), r(map.lo.y, 1e3), r(map.hi.x, 1e3), r(map.hi.y, 1e3)]),
        },
        "doors": doors,
        "features": features,
    })
}

fn r(x: f64, per: f64) -> f64 {
    (x * per).round() / per
}
