//! Goal poses a robot can drive to: the grounding's goal and plan in the nav2 convention
//! (`geometry_msgs/Pose` under a `frame_id`), optionally moved into the robot's own SLAM map
//! frame by a [`Transform`], plus WGS84 longitude/latitude when the map is georeferenced.
//!
//! The goal faces into the goal area from the door the plan enters it by (yaw from that door
//! to the goal point), so the robot arrives looking into the room rather than at a wall.

use std::path::Path;

use miette::{Diagnostic, NamedSource, SourceSpan};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::map::{geometry::P2, Map};
use crate::result::{Grounding, Plan};

/// Map metres to robot-frame metres: `robot = scale · R(rotation_deg) · map + translation`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Transform {
    /// Where the map's `(0, 0)` lands in the robot frame, metres.
    #[serde(default)]
    pub translation: (f64, f64),
    /// Counter-clockwise rotation of the map's axes in the robot frame, degrees.
    #[serde(default)]
    pub rotation_deg: f64,
    /// Robot-frame metres per map metre (1 unless the map was drawn to another scale).
    #[serde(default = "one")]
    pub scale: f64,
}

/// Largest translation accepted, metres: a quarter of the Earth's circumference, far beyond
/// any SLAM map, and small enough that poses stay exact to the millimetre in f64.
pub const MAX_TRANSLATION_M: f64 = 1e7;
/// Largest rotation accepted, degrees (ten turns: a larger number is a unit mix-up).
pub const MAX_ROTATION_DEG: f64 = 3600.0;
/// Scale bounds: a map drawn in micrometres or in thousands of kilometres is a mistake, and
/// outside them a pose over- or underflows.
pub const MIN_SCALE: f64 = 1e-6;
pub const MAX_SCALE: f64 = 1e6;

fn one() -> f64 {
    1.0
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            translation: (0.0, 0.0),
            rotation_deg: 0.0,
            scale: 1.0,
        }
    }
}

/// A transform that cannot be used.
#[derive(Debug, Error, Diagnostic)]
pub enum PoseError {
    #[error("cannot read the robot frame file `{path}`: {source}")]
    #[diagnostic(
        code(beliefnav::pose::io),
        help("check the path given to --robot-frame-file")
    )]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("robot frame file `{path}` is not valid {format}: {message}")]
    #[diagnostic(
        code(beliefnav::pose::syntax),
        help("write it as (translation: (x, y), rotation_deg: 0.0, scale: 1.0) in RON, or {{\"translation\": [x, y], \"rotation_deg\": 0, \"scale\": 1}} in JSON")
    )]
    Syntax {
        path: String,
        format: &'static str,
        message: String,
        #[source_code]
        src: NamedSource<String>,
        #[label("here")]
        span: SourceSpan,
    },
    #[error("invalid robot frame `{given}`: {message}")]
    #[diagnostic(code(beliefnav::pose::invalid))]
    Invalid {
        given: String,
        message: String,
        #[help]
        help: String,
    },
}

impl Transform {
    /// Parses the `--robot-frame` flag: `TX,TY[,ROTATION_DEG[,SCALE]]`.
    pub fn parse(text: &str) -> Result<Transform, PoseError> {
        let invalid = |message: String| PoseError::Invalid {
            given: text.to_string(),
            message,
            help: "give TX,TY[,ROTATION_DEG[,SCALE]], e.g. `12.5,-3,90` or `0,0,0,0.05`".into(),
        };
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if !(2..=4).contains(&parts.len()) {
            return Err(invalid(format!(
                "expected 2 to 4 comma-separated numbers, found {}",
                parts.len()
            )));
        }
        let mut v = [0.0, 0.0, 0.0, 1.0];
        for (k, p) in parts.iter().enumerate() {
            v[k] = p
                .parse()
                .map_err(|_| invalid(format!("`{p}` is not a number")))?;
        }
        Transform {
            translation: (v[0], v[1]),
            rotation_deg: v[2],
            scale: v[3],
        }
        .checked(text)
    }

    /// Reads a transform from a `.ron` or `.json` file.
    pub fn load(path: &Path) -> Result<Transform, PoseError> {
        let name = path.display().to_string();
        // A transform is a few numbers: 1 MiB is plenty, and a stream is refused.
        let text =
            crate::limits::read_regular_text(path, 1 << 20).map_err(|source| PoseError::Io {
                path: name.clone(),
                source,
            })?;
        let json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let t: Transform = if json {
            serde_json::from_str(&text).map_err(|e| {
                let offset = crate::rules::offset_of(&text, e.line(), e.column());
                syntax(&name, "JSON", e.to_string(), &text, offset)
            })?
        } else {
            ron::from_str(&text).map_err(|e| {
                let offset = crate::rules::offset_of(&text, e.span.start.line, e.span.start.col);
                let message = format!("{} (at {}:{})", e.code, e.span.start.line, e.span.start.col);
                syntax(&name, "RON", message, &text, offset)
            })?
        };
        t.checked(&name)
    }

    /// The transform, when its numbers are finite and of sane size: a translation within
    /// [`MAX_TRANSLATION_M`], a rotation within [`MAX_ROTATION_DEG`], a scale within
    /// [`MIN_SCALE`]..=[`MAX_SCALE`]. Finite is not enough: `1e308` as a translation or `1e-320`
    /// as a scale overflows to infinity in the first pose, which JSON then writes as `null`.
    pub fn checked(self, given: &str) -> Result<Transform, PoseError> {
        let (tx, ty) = self.translation;
        let problem = if ![tx, ty, self.rotation_deg, self.scale]
            .iter()
            .all(|x| x.is_finite())
        {
            "every number must be finite".to_string()
        } else if tx.abs() > MAX_TRANSLATION_M || ty.abs() > MAX_TRANSLATION_M {
            format!(
                "the translation ({tx}, {ty}) is more than {MAX_TRANSLATION_M:e} m from the origin"
            )
        } else if self.rotation_deg.abs() > MAX_ROTATION_DEG {
            format!(
                "the rotation {} is more than {MAX_ROTATION_DEG} degrees",
                self.rotation_deg
            )
        } else if self.scale <= 0.0 {
            "the scale must be greater than 0".to_string()
        } else if !(MIN_SCALE..=MAX_SCALE).contains(&self.scale) {
            format!(
                "the scale {} is outside {MIN_SCALE:e} to {MAX_SCALE:e}",
                self.scale
            )
        } else {
            return Ok(self);
        };
        Err(PoseError::Invalid {
            given: given.to_string(),
            message: problem,
            help: format!(
                "translation in metres (at most {MAX_TRANSLATION_M:e}), rotation in degrees (at most {MAX_ROTATION_DEG}), scale from {MIN_SCALE:e} to {MAX_SCALE:e} (1 for the same metres)"
            ),
        })
    }

    /// A map point in the robot frame.
    pub fn apply(&self, p: P2) -> P2 {
        let (s, c) = self.rotation_deg.to_radians().sin_cos();
        P2::new(
            self.scale * (c * p.x - s * p.y) + self.translation.0,
            self.scale * (s * p.x + c * p.y) + self.translation.1,
        )
    }

    /// A robot-frame point back in map metres.
    pub fn invert(&self, p: P2) -> P2 {
        let (s, c) = self.rotation_deg.to_radians().sin_cos();
        let (x, y) = (
            (p.x - self.translation.0) / self.scale,
            (p.y - self.translation.1) / self.scale,
        );
        P2::new(c * x + s * y, -s * x + c * y)
    }
}

fn syntax(name: &str, format: &'static str, message: String, text: &str, at: usize) -> PoseError {
    PoseError::Syntax {
        path: name.to_string(),
        format,
        message,
        src: NamedSource::new(name, text.to_string()),
        span: (at, 1).into(),
    }
}

/// The frame poses are given in: the robot's map frame name and how map metres land in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// nav2's global frame, `map` by default.
    pub frame_id: String,
    pub transform: Transform,
}

impl Default for Frame {
    fn default() -> Self {
        Frame {
            frame_id: "map".into(),
            transform: Transform::default(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Position {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// A unit quaternion; poses here only turn about z.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Orientation {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

/// nav2's `geometry_msgs/PoseStamped` without the stamp.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pose {
    pub frame_id: String,
    pub position: Position,
    pub orientation: Orientation,
}

impl Pose {
    fn new(frame: &Frame, p: P2, yaw: f64) -> Pose {
        let q = frame.transform.apply(p);
        let (s, c) = (yaw / 2.0).sin_cos();
        Pose {
            frame_id: frame.frame_id.clone(),
            position: Position {
                x: round(q.x, 1e3),
                y: round(q.y, 1e3),
                z: 0.0,
            },
            orientation: Orientation {
                x: 0.0,
                y: 0.0,
                z: round(s, 1e9),
                w: round(c, 1e9),
            },
        }
    }
}

/// What the goal's heading was taken from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Heading {
    /// From the door the plan enters the goal area by.
    PlanDoor,
    /// No plan (no start area, or already there): from the goal area's door nearest the goal.
    NearestDoor,
    /// The goal area has no door: facing the robot frame's +x.
    None,
    /// The goal is a door ("the kitchen door"): on its doorway, facing into the area.
    IntoArea,
}

/// One point to drive through.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Waypoint {
    pub pose: Pose,
    /// The point in map metres.
    pub map: [f64; 2],
    /// `[longitude, latitude]` when the map is georeferenced.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wgs84: Option<[f64; 2]>,
}

/// The goal as a robot drives to it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoalPose {
    pub pose: Pose,
    /// Heading in the robot frame, degrees counter-clockwise from its +x.
    pub yaw_deg: f64,
    pub heading: Heading,
    /// The goal point in map metres.
    pub map: [f64; 2],
    /// `[longitude, latitude]` when the map is georeferenced.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wgs84: Option<[f64; 2]>,
    /// The goal area's level, for multi-floor maps.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub level: Option<String>,
    /// The plan's waypoints (start, each door, goal), each facing the next; empty without a plan.
    pub waypoints: Vec<Waypoint>,
}

/// The pose of `g`'s goal in `frame`; `None` when the grounding has no goal.
pub fn goal_pose(map: &Map, g: &Grounding, frame: &Frame) -> Option<GoalPose> {
    let goal = g.goal.as_ref()?;
    let area = map.index_of(&goal.id)?;
    if goal.door {
        return Some(door_pose(map, area, goal.point, g.plan.as_ref(), frame));
    }
    Some(area_pose(map, area, g.plan.as_ref(), frame))
}

/// The pose on the doorway `door` of area `area` ("the kitchen door"), facing into the area;
/// the plan (already ending at that door) gives the waypoints.
fn door_pose(
    map: &Map,
    area: usize,
    door: [f64; 2],
    plan: Option<&Plan>,
    frame: &Frame,
) -> GoalPose {
    let mut p = area_pose(map, area, plan, frame);
    let at = P2::new(door[0], door[1]);
    let inside = map.areas[area].goal;
    let yaw_map = if (inside - at).norm() > 1e-6 {
        (inside - at).y.atan2((inside - at).x)
    } else {
        -frame.transform.rotation_deg.to_radians()
    };
    let yaw = wrap(yaw_map + frame.transform.rotation_deg.to_radians());
    p.pose = Pose::new(frame, at, yaw);
    p.yaw_deg = round(yaw.to_degrees(), 1e3);
    p.heading = Heading::IntoArea;
    p.map = door;
    p.wgs84 = map.georef.map(|geo| {
        let (lon, lat) = geo.unproject(at.x, at.y);
        [round(lon, 1e7), round(lat, 1e7)]
    });
    if let Some(last) = p.waypoints.last_mut() {
        last.pose = Pose::new(frame, at, yaw);
    }
    p
}

/// The pose at area `area`'s goal point, arriving by `plan` when there is one.
pub fn area_pose(map: &Map, area: usize, plan: Option<&Plan>, frame: &Frame) -> GoalPose {
    let goal = &map.areas[area].goal;
    let point = [crate::plan::round(goal.x), crate::plan::round(goal.y)];
    let at = P2::new(point[0], point[1]);
    let points: Vec<P2> = plan
        .map(|p| p.waypoints.iter().map(|w| P2::new(w[0], w[1])).collect())
        .unwrap_or_default();
    // The plan ends at the goal point; the point before it is the door into the goal area.
    let entry = match points.as_slice() {
        [.., door, _] => Some((*door, Heading::PlanDoor)),
        _ => None,
    };
    let entry = entry.or_else(|| {
        map.nearest_door(area, &at)
            .map(|p| (p, Heading::NearestDoor))
    });
    let (yaw_map, heading) = match entry {
        Some((door, h)) if (at - door).norm() > 1e-6 => ((at - door).y.atan2((at - door).x), h),
        _ => (-frame.transform.rotation_deg.to_radians(), Heading::None),
    };
    let to_robot = |yaw_map: f64| wrap(yaw_map + frame.transform.rotation_deg.to_radians());
    let wgs84 = |p: P2| {
        map.georef.map(|geo| {
            let (lon, lat) = geo.unproject(p.x, p.y);
            [round(lon, 1e7), round(lat, 1e7)]
        })
    };
    let mut waypoints = Vec::with_capacity(points.len());
    let mut yaw = yaw_map;
    for (k, &p) in points.iter().enumerate() {
        // Each waypoint faces the next; the last keeps the heading it arrived with.
        if let Some(next) = points[k + 1..].iter().find(|q| (*q - p).norm() > 1e-6) {
            yaw = (next - p).y.atan2((next - p).x);
        }
        waypoints.push(Waypoint {
            pose: Pose::new(frame, p, to_robot(yaw)),
            map: [p.x, p.y],
            wgs84: wgs84(p),
        });
    }
    if let Some(last) = waypoints.last_mut() {
        last.pose = Pose::new(frame, at, to_robot(yaw_map));
    }
    let yaw = to_robot(yaw_map);
    GoalPose {
        pose: Pose::new(frame, at, yaw),
        yaw_deg: round(yaw.to_degrees(), 1e3),
        heading,
        map: point,
        wgs84: wgs84(at),
        level: map.areas[area].level.clone(),
        waypoints,
    }
}

/// The area a robot standing at `p` (map metres) is in: the smallest containing it.
pub fn area_at(map: &Map, p: P2) -> Option<usize> {
    map.within_box(p, p, 0.0)
        .into_iter()
        .filter(|&i| map.contains(i, &p))
        .min_by(|&a, &b| map.areas[a].size.total_cmp(&map.areas[b].size))
}

/// Brings an angle into (-π, π].
fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI {
        r - t
    } else {
        r
    }
}

fn round(x: f64, per: f64) -> f64 {
    (x * per).round() / per
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transform_round_trips_and_rotates_counter_clockwise() {
        let t = Transform::parse("10, -2, 90, 2").expect("valid");
        let q = t.apply(P2::new(1.0, 0.0));
        assert!(
            (q.x - 10.0).abs() < 1e-12 && (q.y - 0.0).abs() < 1e-12,
            "{q}"
        );
        let back = t.invert(q);
        assert!(
            (back.x - 1.0).abs() < 1e-12 && back.y.abs() < 1e-12,
            "{back}"
        );
    }

    #[test]
    fn transform_flag_errors_say_what_is_wrong() {
        for (text, says) in [
            ("1", "found 1"),
            ("1,x", "`x` is not a number"),
            ("1,2,3,0", "greater than 0"),
            ("1,2,inf", "finite"),
        ] {
            let e = Transform::parse(text).expect_err(text).to_string();
            assert!(e.contains(says) && e.contains(&format!("`{text}`")), "{e}");
        }
    }

    #[test]
    fn wrap_stays_in_half_open_range() {
        assert!((wrap(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap(-0.5) + 0.5).abs() < 1e-12);
    }
}
