//! "three metres east of the kitchen", "half a metre north of the printer" (grammar `offset`;
//! RON `amounts`, `units`): a point, not an area. For each area `i` of X's support, the ray from
//! its centroid in the direction named leaves `i` at its wall on that side (the last crossing
//! of its outline); the point is `metres` further along the ray: "2 m north of the kitchen" is
//! 2 m beyond its north wall, as people mean it, not 2 m from its middle.
//!
//! A point must be walkable: the area of the landmark's level that contains it (the smallest, as
//! for a pose), else the nearest such area, at its closest point moved `SNAP_INSIDE` metres
//! towards its interior point, and the trace says it was moved. The belief is over the areas
//! holding the points, each with its landmark area's weight, so an ambiguous landmark stays
//! ambiguous; the points go to the goal ([`Placed`]), which stands at the point of its area.

use super::{first, Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::geometry::P2;
use crate::result::{RelationStep, StepKind};
use nalgebra::Vector2;

pub(crate) static STEP: RelationStep = RelationStep {
    name: "offset",
    did: "put the point at that distance from {}",
};

/// What the trace says of a point that fell in no area.
const SNAPPED: &str = "in no area: moved to the nearest walkable point";

/// How far into an area a point outside every area is moved when it is snapped to it (metres):
/// off its wall, where a robot can stand.
const SNAP_INSIDE: f64 = 0.3;

/// How far from a point the nearest walkable area is looked for (metres).
const SNAP_SEARCH: f64 = 50.0;

pub(crate) struct Offset {
    pub metres: f64,
    /// "about three metres": the distance's spread, a fraction of it. The belief then holds the
    /// points at `metres + k s`, `s = spread metres`, `k` in -2..=2, weighted `exp(-k^2 / 2)`:
    /// a belief over points along the way, of which the goal takes the best in its area.
    pub spread: f64,
    /// Degrees counter-clockwise from east, in the map's frame (its `north` honoured); with
    /// `framed`, degrees from the side the landmark faces, as facing.rs turns them.
    pub angle: f64,
    /// "a metre in front of the printer": the direction is the landmark's own (facing.rs).
    pub framed: bool,
    /// The robot's pose: who faces a landmark with no one door to face it by.
    pub pose: Option<crate::world::Pose>,
}

/// "two metres to your left", "a few steps ahead": the point that far from the robot's pose in
/// its own frame (`angle` counter-clockwise from its heading).
pub(crate) struct FromRobot {
    pub pose: crate::world::Pose,
    pub angle: f64,
    pub metres: f64,
}

impl Spatial for FromRobot {
    fn kind(&self) -> StepKind {
        StepKind::Relation(&STEP)
    }

    fn declared(&self) -> Declared {
        Declared {
            phrases: &["amounts", "units", "vague_distances", "egocentric"],
            params: &[],
        }
    }

    fn apply(&self, cx: &Context, _: &[&Belief]) -> Result<Spread, String> {
        let at = self.pose.point();
        let here = crate::map::area_at(cx.map, at)
            .ok_or_else(|| "the robot's pose is in no area of the map".to_string())?;
        let a = (self.pose.heading_deg + self.angle).to_radians();
        let p = at + Vector2::new(a.cos(), a.sin()) * self.metres;
        let placed = Placed::walkable(cx, here, p, at, 1.0)
            .ok_or_else(|| "no walkable point lies that way from the robot".to_string())?;
        let (area, point) = (placed.area, placed.point);
        let mut w = vec![0.0; cx.map.len()];
        w[area] = 1.0;
        let moved = placed.moved(SNAPPED);
        let note = format!(
            "frame: robot; {:.1} m from the robot at ({:.2}, {:.2}) facing {:.0} deg: the point ({:.2}, {:.2}) in {}{moved}",
            self.metres,
            at.x,
            at.y,
            self.pose.heading_deg,
            point.x,
            point.y,
            cx.label(area)
        );
        let mut s = Spread::noted(w, note)?;
        s.points = vec![placed];
        Ok(s)
    }
}

/// A point goal: where it is, the area that holds it, and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Placed {
    /// The area holding the point (after snapping).
    pub area: usize,
    pub point: P2,
    /// The landmark area it was measured from, and where the ray left it.
    pub landmark: usize,
    pub edge: P2,
    /// The landmark area's weight.
    pub weight: f64,
    /// The point fell in no area and was moved to the nearest one.
    pub snapped: bool,
    /// For a midpoint ("halfway between A and B", between.rs): the second landmark area;
    /// `edge` is then the midpoint before snapping.
    pub second: Option<usize>,
}

impl Spatial for Offset {
    fn kind(&self) -> StepKind {
        StepKind::Relation(&STEP)
    }

    fn declared(&self) -> Declared {
        Declared {
            phrases: &[
                "amounts",
                "units",
                "approximations",
                "vague_distances",
                "directions",
            ],
            params: &["support_cutoff", "max_support"],
        }
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = first(landmarks)?;
        let mut w = vec![0.0; cx.map.len()];
        let mut placed = Vec::new();
        for (i, li) in cx.support(landmark) {
            let Some(d) = self.direction(cx, i) else {
                continue;
            };
            let Some(edge) = exit(cx, i, &d) else {
                continue;
            };
            let s = self.spread * self.metres;
            let samples: &[f64] = if s > 0.0 {
                &[0.0, -1.0, 1.0, -2.0, 2.0]
            } else {
                &[0.0]
            };
            for &k in samples {
                let along = (self.metres + k * s).max(0.0);
                let weight = li * (-(k * k) / 2.0).exp();
                let Some(p) = Placed::walkable(cx, i, edge + d * along, edge, weight) else {
                    continue;
                };
                w[p.area] += weight;
                placed.push(p);
            }
        }
        let best = Placed::best(&placed)
            .ok_or_else(|| "no walkable point lies that way from the landmark (or it has no side to face it by)".to_string())?;
        let moved = best.moved(SNAPPED);
        let frame = if self.framed { "landmark" } else { "map" };
        let spread = self.spread * self.metres;
        let vague = if spread > 0.0 {
            format!(" (give or take {spread:.1} m)")
        } else {
            String::new()
        };
        let note = format!(
            "frame: {frame}; {:.1} m{vague} from {}'s wall at ({:.2}, {:.2}): the point ({:.2}, {:.2}) in {}{moved}",
            self.metres,
            cx.label(best.landmark),
            best.edge.x,
            best.edge.y,
            best.point.x,
            best.point.y,
            cx.label(best.area),
        );
        let mut s = Spread::noted(w, note)?;
        s.points = placed;
        Ok(s)
    }
}

impl Offset {
    /// The unit direction of the offset from landmark area `i`: the map's compass direction, or
    /// in the landmark's frame its facing turned by the angle (facing.rs; seen from the robot
    /// when its doors do not agree); `None` when it has no frame.
    fn direction(&self, cx: &Context, i: usize) -> Option<Vector2<f64>> {
        if !self.framed {
            return Some(cx.map.direction(self.angle));
        }
        let f = match super::facing::facing(cx.map, cx.p, i) {
            Some((f, _)) => f,
            None => {
                let v = self.pose?.point() - cx.map.areas[i].centroid;
                v.try_normalize(1e-9)?
            }
        };
        let side = (f.y.atan2(f.x).to_degrees() + self.angle).to_radians();
        Some(Vector2::new(side.cos(), side.sin()))
    }
}

impl Placed {
    /// The likeliest of several placed points (the last of equals, as written).
    pub(crate) fn best(points: &[Placed]) -> Option<&Placed> {
        points.iter().max_by(|a, b| a.weight.total_cmp(&b.weight))
    }

    /// What the trace adds to the point when it was moved (` (how)`), else nothing.
    pub(crate) fn moved(&self, how: &str) -> String {
        match self.snapped {
            true => format!(" ({how})"),
            false => String::new(),
        }
    }

    /// The walkable point for `p` ([`walkable`]), measured from landmark area `landmark` at
    /// `edge`, with `weight`; `None` when no area of the landmark's level is near.
    pub(crate) fn walkable(
        cx: &Context,
        landmark: usize,
        p: P2,
        edge: P2,
        weight: f64,
    ) -> Option<Placed> {
        let (area, point, snapped) = walkable(cx, landmark, p)?;
        Some(Placed::at(area, point, snapped, landmark, edge, weight))
    }

    /// The point for `p` in one of `areas` (the place a point was asked in: "the middle of
    /// the west hallway" is in the hallway, not in the corridor crossing it): the smallest of
    /// them holding it, else the nearest, at its closest point moved inside as [`walkable`]
    /// does; `None` when `areas` is empty.
    pub(crate) fn within(
        cx: &Context,
        areas: &[usize],
        p: P2,
        (landmark, edge, weight): (usize, P2, f64),
    ) -> Option<Placed> {
        let map = cx.map;
        let holding = areas
            .iter()
            .copied()
            .filter(|&j| map.contains(j, &p))
            .min_by(|&a, &b| {
                map.areas[a]
                    .size
                    .total_cmp(&map.areas[b].size)
                    .then(a.cmp(&b))
            });
        if let Some(j) = holding {
            return Some(Placed::at(j, p, false, landmark, edge, weight));
        }
        let (j, (_, v)) = areas
            .iter()
            .map(|&j| (j, map.offset_from(j, &p)))
            .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0).then(a.0.cmp(&b.0)))?;
        Some(Placed::at(
            j,
            inside(map, j, p - v),
            true,
            landmark,
            edge,
            weight,
        ))
    }

    fn at(area: usize, point: P2, snapped: bool, landmark: usize, edge: P2, weight: f64) -> Self {
        Placed {
            area,
            point,
            landmark,
            edge,
            weight,
            snapped,
            second: None,
        }
    }
}

/// Where the ray from area `i`'s centroid along `d` last crosses `i`'s outline; `None` for a
/// degenerate area.
fn exit(cx: &Context, i: usize, d: &Vector2<f64>) -> Option<P2> {
    let a = &cx.map.areas[i];
    let c = a.centroid;
    let cross = |u: &Vector2<f64>, v: &Vector2<f64>| u.x * v.y - u.y * v.x;
    let mut far: Option<f64> = None;
    for s in &a.shapes {
        let ring = &s.outer;
        for k in 0..ring.len() {
            let (p, q) = (ring[k], ring[(k + 1) % ring.len()]);
            let e = q - p;
            let den = cross(d, &e);
            if den.abs() < 1e-12 {
                continue;
            }
            // c + t d = p + s e
            let t = cross(&(p - c), &e) / den;
            let s_ = cross(&(p - c), d) / den;
            if t >= 0.0 && (0.0..=1.0).contains(&s_) {
                far = Some(far.map_or(t, |f: f64| f.max(t)));
            }
        }
    }
    far.map(|t| c + d * t)
}

/// The area of `i`'s level holding `p` and `p`; else the nearest such area, its closest point
/// moved inside, and `true`. `None` when no area of that level is within [`SNAP_SEARCH`].
fn walkable(cx: &Context, i: usize, p: P2) -> Option<(usize, P2, bool)> {
    let map = cx.map;
    let near = map.within_box(p, p, 0.0);
    let holding = near
        .into_iter()
        .filter(|&j| map.same_level(i, j) && map.contains(j, &p))
        .min_by(|&a, &b| map.areas[a].size.total_cmp(&map.areas[b].size));
    if let Some(j) = holding {
        return Some((j, p, false));
    }
    let r = Vector2::new(SNAP_SEARCH, SNAP_SEARCH);
    let (j, (gap, v)) = map
        .within_box(p - r, p + r, 0.0)
        .into_iter()
        .filter(|&j| map.same_level(i, j))
        .map(|j| (j, map.offset_from(j, &p)))
        .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0).then(a.0.cmp(&b.0)))?;
    if !gap.is_finite() {
        return None;
    }
    Some((j, inside(map, j, p - v), true))
}

/// A point on area `j`'s wall moved [`SNAP_INSIDE`] towards its interior point: where a robot
/// can stand.
fn inside(map: &crate::map::Map, j: usize, on_wall: P2) -> P2 {
    let to_inside = map.areas[j].goal - on_wall;
    let step = to_inside.norm().min(SNAP_INSIDE);
    if to_inside.norm() > 1e-9 {
        on_wall + to_inside.normalize() * step
    } else {
        on_wall
    }
}
