//! What every map fuzz target checks once a loader produced a raw map (`check_map.rs`: loading
//! never panics, `check` agrees with the loader, a loaded map's derived geometry is sound), and
//! the GeoJSON-like inputs of the structure-aware targets.

mod check_map;
pub use check_map::check_map;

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
            Geometry::Polygon(rings) => {
                json!({"type": "Polygon", "coordinates": rings.iter().map(|r| ring(r)).collect::<Vec<_>>()})
            }
            Geometry::MultiPolygon(ps) => {
                json!({"type": "MultiPolygon", "coordinates": ps.iter().map(|p| p.iter().map(|r| ring(r)).collect::<Vec<_>>()).collect::<Vec<_>>()})
            }
            Geometry::LineString(l) => json!({"type": "LineString", "coordinates": ring(l)}),
            Geometry::Point(x, y) => json!({"type": "Point", "coordinates": pos((*x, *y))}),
            Geometry::Null => Value::Null,
            Geometry::Far(x, y) => {
                json!({"type": "Polygon", "coordinates": [[[x, y], [x + 1, *y], [*x, y + 1]]]})
            }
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
