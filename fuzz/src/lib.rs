//! What every map fuzz target checks once a loader produced a raw map: loading never panics,
//! `check` agrees with the loader, and a loaded map's derived geometry is sound.

use beliefnav_engine::check::{check_raw_map, known_categories};
use beliefnav_engine::map::{Map, RawMap};
use beliefnav_engine::rules::MapParams;

/// Loads `raw` and checks it; panics (a fuzz finding) when an invariant fails.
pub fn check_map(raw: RawMap) {
    let params = MapParams::default();
    let report = check_raw_map(&raw, &params, &known_categories(None));
    let loaded = Map::from_raw(raw, &params);
    assert_eq!(
        loaded.is_ok(),
        !report.has_errors(),
        "load and check disagree: load {:?}, check {}",
        loaded.as_ref().err(),
        report.summary()
    );
    let Ok(map) = loaded else { return };
    for (i, a) in map.areas.iter().enumerate() {
        assert!(a.size.is_finite() && a.size > 0.0, "{}: size {}", a.id, a.size);
        assert!(a.centroid.x.is_finite() && a.centroid.y.is_finite());
        assert!(
            map.contains(i, &a.goal),
            "{}: goal {:?} is outside the area",
            a.id,
            a.goal
        );
    }
    for d in &map.doors {
        assert!(d.a < map.len() && d.b < map.len() && d.a != d.b);
        assert!(d.point.x.is_finite() && d.point.y.is_finite());
        assert!(d.cost.is_finite() && d.cost >= 0.0);
    }
}

/// GeoJSON-like inputs for the structure-aware targets: small integer offsets around a fixed
/// origin (so polygons are rooms, not continents), ids that collide, doors by index.
pub mod gj {
    use arbitrary::Arbitrary;
    use serde_json::{json, Value};

    #[derive(Debug, Arbitrary)]
    pub enum Id {
        Num(u8),
        Text(String),
        Missing,
    }

    #[derive(Debug, Arbitrary)]
    pub enum Geometry {
        Polygon(Vec<Vec<(i16, i16)>>),
        MultiPolygon(Vec<Vec<Vec<(i16, i16)>>>),
        LineString(Vec<(i16, i16)>),
        Point(i16, i16),
        Null,
        /// A raw (possibly absurd) coordinate: NaN-free JSON numbers only.
        Far(i32, i32),
    }

    #[derive(Debug, Arbitrary)]
    pub struct Feature {
        pub id: Id,
        pub category: Option<String>,
        pub name: Option<String>,
        pub level: Option<u8>,
        pub doors: Vec<u8>,
        pub geometry: Geometry,
    }

    /// 1e-6 degree steps: about 0.1 m.
    fn pos((x, y): (i16, i16)) -> Value {
        json!([10.0 + f64::from(x) * 1e-6, 50.0 + f64::from(y) * 1e-6])
    }

    fn ring(r: &[(i16, i16)]) -> Value {
        Value::Array(r.iter().copied().map(pos).collect())
    }

    pub fn geometry(g: &Geometry) -> Value {
        match g {
            Geometry::Polygon(rings) => json!({"type": "Polygon", "coordinates": rings.iter().map(|r| ring(r)).collect::<Vec<_>>()}),
            Geometry::MultiPolygon(ps) => json!({"type": "MultiPolygon", "coordinates": ps.iter().map(|p| p.iter().map(|r| ring(r)).collect::<Vec<_>>()).collect::<Vec<_>>()}),
            Geometry::LineString(l) => json!({"type": "LineString", "coordinates": ring(l)}),
            Geometry::Point(x, y) => json!({"type": "Point", "coordinates": pos((*x, *y))}),
            Geometry::Null => Value::Null,
            Geometry::Far(x, y) => json!({"type": "Polygon", "coordinates": [[[x, y], [x + 1, *y], [*x, y + 1]]]}),
        }
    }

    pub fn id(i: &Id) -> Value {
        match i {
            Id::Num(n) => json!(n),
            Id::Text(s) => json!(s),
            Id::Missing => Value::Null,
        }
    }
}
