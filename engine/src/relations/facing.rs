//! "left of the printer (as you face it)", "to the right of X", "in front of X", "behind X": a
//! direction in the landmark's own frame. Its facing `f` is the side it opens onto: the mean
//! direction from its centre to its doors (doors onto `corridor_categories` first, then any
//! door, then the walls it shares with a corridor). Doors that disagree (a room between two
//! corridors, or on a corner with doors on two sides: `|sum of unit vectors| < 0.75 n`) give no
//! facing. Without one, someone facing it
//! stands where the robot is (`f` from the landmark towards the pose), and with no pose either
//! the frame is unknown and the part is reported.
//!
//! For each support area `i` of the landmark the side is `f_i` turned by the phrase's angle
//! (0 in front, 90 right and 270 left as seen by someone facing it, 180 behind), and the belief
//! is Eq. 13 (the directional update) from `i` towards that side, its Gaussian narrowed by
//! `landmark_frame_spread` (RON `updates`), minus the landmark itself.

use nalgebra::Vector2;

use super::Directional;
use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::Map;
use crate::result::StepKind;
use crate::rules::UpdateParams;
use crate::world::Pose;

/// How closely the directions to a landmark's doors must agree for it to face one way: two doors
/// at right angles (a lobby on a corner) do not (`|sum| = 0.71 n`); two on one wall do.
const AGREE: f64 = 0.75;

pub(crate) struct LandmarkFrame {
    /// Degrees counter-clockwise from the landmark's facing.
    pub angle: f64,
    pub tight: f64,
    pub pose: Option<Pose>,
}

/// The unit direction area `i` opens onto and the area it opens onto, if its doors agree.
pub(crate) fn facing(map: &Map, p: &UpdateParams, i: usize) -> Option<(Vector2<f64>, usize)> {
    let c = map.areas[i].centroid;
    let doors: Vec<(usize, Vector2<f64>)> = map
        .doors
        .iter()
        .filter(|d| d.cost == 0.0 && (d.a == i || d.b == i))
        .map(|d| (if d.a == i { d.b } else { d.a }, d.point - c))
        .chain(
            // The walls shared with a corridor open onto it even where no door is mapped.
            map.touching[i]
                .iter()
                .filter(|t| map.areas[t.0].is_any_of(&p.corridor_categories))
                .map(|t| (t.0, t.2 - c)),
        )
        .filter(|(k, v)| map.same_level(i, *k) && v.norm() > 1e-9)
        .collect();
    let onto_corridor: Vec<&(usize, Vector2<f64>)> = doors
        .iter()
        .filter(|(k, _)| map.areas[*k].is_any_of(&p.corridor_categories))
        .collect();
    let chosen: Vec<&(usize, Vector2<f64>)> = if onto_corridor.is_empty() {
        doors.iter().collect()
    } else {
        onto_corridor
    };
    let sum: Vector2<f64> = chosen.iter().map(|(_, v)| v / v.norm()).sum();
    if chosen.is_empty() || sum.norm() < AGREE * chosen.len() as f64 {
        return None;
    }
    let f = sum / sum.norm();
    // What it opens onto: the chosen neighbour most in line with the facing.
    let onto = chosen
        .iter()
        .max_by(|a, b| (a.1.dot(&f) / a.1.norm()).total_cmp(&(b.1.dot(&f) / b.1.norm())))
        .map(|x| x.0)?;
    Some((f, onto))
}

/// A map-frame angle (degrees counter-clockwise from +x) as the compass angle `Map::direction`
/// takes (degrees from east with north at 90, relative to the map's north).
pub(crate) fn compass(map: &Map, map_deg: f64) -> f64 {
    let north = map.north.y.atan2(map.north.x).to_degrees();
    map_deg + 90.0 - north
}

pub(crate) const RON: Declared = Declared {
    phrases: &["landmark_frame", "facing_hints"],
    params: &[
        "landmark_frame_spread",
        "corridor_categories",
        "support_cutoff",
        "max_support",
    ],
};

impl Spatial for LandmarkFrame {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let Some(l) = landmarks.first() else {
            return Err("no landmark".into());
        };
        let spread = self.tight * cx.p.landmark_frame_spread;
        let support = l.support(cx.p.support_cutoff, cx.p.max_support);
        let mut out = vec![0.0; cx.map.len()];
        let mut notes: Vec<String> = Vec::new();
        let mut unknown: Vec<String> = Vec::new();
        for &(i, li) in &support {
            let (f, frame) = match facing(cx.map, cx.p, i) {
                Some((f, onto)) => (
                    f,
                    format!("landmark: {} opens onto {}", cx.label(i), cx.label(onto)),
                ),
                None => match self.pose.map(|p| p.point() - cx.map.areas[i].centroid) {
                    Some(v) if v.norm() > 1e-9 => (
                        v / v.norm(),
                        format!(
                            "robot: {} has no one door to face it by, so it is seen from the robot",
                            cx.label(i)
                        ),
                    ),
                    _ => {
                        unknown.push(cx.label(i));
                        continue;
                    }
                },
            };
            let side = f.y.atan2(f.x).to_degrees() + self.angle;
            let mut one = vec![0.0; cx.map.len()];
            one[i] = 1.0;
            let Some(b) = Belief::from_weights(one).and_then(|one| {
                let d = Directional {
                    angle: compass(cx.map, side),
                    tight: spread,
                };
                d.apply(cx, &[&one]).ok().map(|s| s.b)
            }) else {
                continue;
            };
            for (o, x) in out.iter_mut().zip(&b.w) {
                *o += li * x;
            }
            if notes.len() < 2 {
                notes.push(format!(
                    "frame: {frame}, so this side is {:.0} deg in the map frame",
                    side.rem_euclid(360.0)
                ));
            }
        }
        if notes.is_empty() {
            return Err(if unknown.is_empty() {
                "frame: landmark; no area lies on that side of it".into()
            } else {
                format!(
                    "frame: unknown; {} has no one door or opening to face it by; give the robot's pose (--at X,Y,HEADING)",
                    unknown.join(", ")
                )
            });
        }
        // "left of X" is never X itself.
        let top = l.max();
        for (o, x) in out.iter_mut().zip(&l.w) {
            *o *= (1.0 - x / top).max(0.0);
        }
        match Belief::from_weights(out) {
            // Labels end no clause: "(H1)," reads as the id, "(H1);" would not.
            Some(b) => Spread::with(b, notes.join(", and ")),
            None => Err("frame: landmark; no area lies on that side of it".into()),
        }
    }
}
