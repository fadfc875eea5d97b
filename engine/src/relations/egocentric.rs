//! "the room on your left", "the door in front of you", "behind you": in the robot's frame, from
//! the robot's *point*, not from the whole area it stands in (in a long corridor "on your left"
//! is the room beside the robot, not the whole side).
//!
//! With the pose `p` and the direction `e` (the heading turned by the phrase's angle), every
//! area `j` on the robot's level other than the one it stands in, on that side of the line
//! through `p` (`v . e > 0`), weighs
//!
//! `w(j) = cos(v, e)^sharpness * exp(-d^2 / (2 sigma^2)) + far_weight * exp(-d^2 / (2 far_sigma^2))`
//!
//! where `v = q - p` runs from the robot to `q`, the point of `j` closest to it, `d = |v|`,
//! `sigma = egocentric_sigma * tight` and `far_sigma = egocentric_far_sigma` (RON `updates`).
//! The first term is the area right there ("the room on your left" is the one beside the
//! robot); the second keeps the rest of that side in play, nearest first, for a head of a kind
//! that is not right there ("the conference room on your left").

use nalgebra::Vector2;

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;
use crate::world::Pose;

pub(crate) struct Egocentric {
    pub pose: Pose,
    /// Degrees counter-clockwise from the robot's heading.
    pub angle: f64,
    /// Tighteners before the phrase ("right behind you").
    pub tight: f64,
}

pub(crate) const RON: Declared = Declared {
    phrases: &["egocentric"],
    params: &[
        "egocentric_sigma",
        "egocentric_sharpness",
        "egocentric_far_sigma",
        "egocentric_far_weight",
    ],
};

impl Spatial for Egocentric {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, _: &[&Belief]) -> Result<Spread, String> {
        let map = cx.map;
        let p = self.pose.point();
        let Some(here) = crate::map::area_at(map, p) else {
            return Err(
                "frame: robot; the robot's position is outside every area of the map".into(),
            );
        };
        let side = (self.pose.heading_deg + self.angle).rem_euclid(360.0);
        let e = Vector2::new(side.to_radians().cos(), side.to_radians().sin());
        let sigma = cx.p.egocentric_sigma * self.tight;
        let far = cx.p.egocentric_far_sigma.max(sigma);
        let radius = 4.0 * far;
        let mut w = vec![0.0; map.len()];
        for j in map.within_box(p, p, radius) {
            if j == here || !map.same_level(here, j) || map.contains(j, &p) {
                continue;
            }
            let v = map.closest_point(j, &p) - p;
            let d = v.norm();
            if d > radius {
                continue;
            }
            // Touching the wall: its direction is that of the area's centre.
            let v = if d < 1e-6 {
                map.areas[j].centroid - p
            } else {
                v
            };
            let cos = v.dot(&e) / v.norm().max(1e-12);
            if cos <= 1e-9 {
                continue;
            }
            let near = cos.powf(cx.p.egocentric_sharpness) * (-d * d / (2.0 * sigma * sigma)).exp();
            w[j] = near + cx.p.egocentric_far_weight * (-d * d / (2.0 * far * far)).exp();
        }
        let frame = format!(
            "frame: robot, in {} facing {:.0} deg at ({:.1}, {:.1}); this side is {side:.0} deg in the map frame",
            map.areas[here].id, self.pose.heading_deg, p.x, p.y,
        );
        match Belief::from_weights(w) {
            Some(b) => Spread::with(b,
                format!("{frame}, measured from the robot's position (sigma {sigma:.1} m, that side to {far:.0} m)"),
            ),
            None => Err(format!(
                "{frame}; no area on that side within {radius:.0} m of the robot"
            )),
        }
    }
}
