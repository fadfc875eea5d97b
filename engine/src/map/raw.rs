//! The format-neutral map description every loader produces (RON, GeoJSON, IMDF, OSM).
//!
//! It is also, verbatim, the native `maps/*.ron` schema: what a user writes by hand is what the
//! other loaders synthesise, so validation and derived geometry live in one place ([`super::Map`]).

use serde::{Deserialize, Serialize};

/// A 2-D point in metres, `(x, y)`; x grows east and y grows north unless `north` says otherwise.
pub type Pt = (f64, f64);

/// A whole map as written in `maps/*.ron`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMap {
    /// Human-readable map name.
    pub name: String,
    /// Angle of north in map coordinates, degrees counter-clockwise from +x. Default 90 (north = +y).
    #[serde(default = "default_north")]
    pub north: f64,
    /// WGS84 `(longitude, latitude)` in degrees of the map's `(0, 0)`, x east and y north in
    /// metres on the plane tangent there ([`super::project::Projector`]). The GeoJSON, IMDF and
    /// OSM loaders set it; a hand-written map may, to get lon/lat in its goal poses.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub georef: Option<(f64, f64)>,
    /// Map metres to the robot's own (SLAM) map frame, for the poses `serve` returns; the
    /// `--robot-frame` flag overrides it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot_frame: Option<crate::map::frame::Transform>,
    /// Area id the robot starts from when `--from` is not given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
    pub areas: Vec<RawArea>,
    /// Doors as pairs of area ids. When the list is empty, adjacency is inferred from shared walls.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub doors: Vec<(String, String)>,
}

/// One named area: a room, a corridor segment, an open area, an exit...
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawArea {
    /// Unique id; room numbers make good ids ("124", "305").
    pub id: String,
    /// Coarse kind: room, area, exit, corridor, stairs, elevator...
    pub category: String,
    /// Finer kind: meeting room, phone room, working area, printer, restroom, kitchen...
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub subcategory: Option<String>,
    /// Proper name ("yosemite", "golden gate").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Other names people use for this very area.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub aliases: Vec<String>,
    /// Floor label; areas on different levels are never "near" each other.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level: Option<String>,
    /// Outer ring in metres, either orientation, not closed (first point is not repeated).
    pub polygon: Vec<Pt>,
    /// Inner rings (courtyards, shafts) cut out of `polygon`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub holes: Vec<Vec<Pt>>,
    /// Further disjoint parts of the same area (a GeoJSON MultiPolygon), outer rings only.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub parts: Vec<Vec<Pt>>,
}

fn default_north() -> f64 {
    90.0
}

impl RawArea {
    /// A bare area with only the required fields, for loaders and tests.
    pub fn new(id: impl Into<String>, category: impl Into<String>, polygon: Vec<Pt>) -> Self {
        RawArea {
            id: id.into(),
            category: category.into(),
            subcategory: None,
            name: None,
            aliases: Vec::new(),
            level: None,
            polygon,
            holes: Vec::new(),
            parts: Vec::new(),
        }
    }
}
