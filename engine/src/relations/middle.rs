//! "in the middle of the hallway", "halfway down X", "the corridor in the middle" (RON `middles`,
//! `middles_alone`): around the middle of the landmark.
//!
//! The middle `m` is the centre of the support's outline in its principal frame (the midpoint of
//! its extent along each principal axis, so a corridor drawn as five pieces has the middle of the
//! whole); each connected part of the support (areas sharing walls) has its own, so "the
//! corridor" on a map of several separate corridors is the middle of each. `g(p) = exp(-|p - m|^2 / (2 sigma^2))`, `sigma = max(middle_spread * half its length,
//! sigma_min)`. The areas inside the landmark get `L(i) g(c_j)`; a landmark with nothing inside
//! gets `L(i) g(c_i)` on its own areas, and each area sharing a wall with it (as for "at the west
//! end of X", inside.rs) `end_neighbour_weight * max(base) * max_i L(i)/max L g(w)`, `w` the middle
//! of that wall: "the phone room in the middle of the middle corridor" opens onto it there (a
//! corridor is read so even when its polygon holds areas, as in inside.rs). With
//! no landmark, every area of the map is the support: the middle of the whole floor.
//!
//! When the destination is the middle of X itself ("the middle of working area 303", "halfway
//! up the west hallway": `Constraint::point`), each place of the support (its pieces joined,
//! pieces.rs, so a hallway interrupted by a crossing corridor is one) gives a point: the
//! interior point of a place of one area, where its area goal stands, and the middle of the
//! outline of a place of several. The point is in one of the place's own areas (moved to the
//! nearest one when the middle falls between them), which gets the place's weight: a printer
//! nook set into the working area is not its middle.

use std::collections::HashMap;

use nalgebra::Vector2;

use super::{Context, Declared, Placed, Spatial, Spread};
use crate::belief::Belief;
use crate::map::geometry::P2;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["middles", "middles_alone"],
    params: &[
        "middle_spread",
        "corridor_categories",
        "end_neighbour_weight",
        "sigma_min",
        "support_cutoff",
        "max_support",
    ],
};

pub(crate) struct Middle {
    /// The destination is the middle of the landmark itself.
    pub point: bool,
}

/// The centre of `pts` in their principal frame and half their length along the major axis.
pub(super) fn outline_middle(pts: &[P2]) -> Option<(P2, f64)> {
    let (mean, axis) = super::principal_axis(pts)?;
    let across = Vector2::new(-axis.y, axis.x);
    let extent = |v: &Vector2<f64>| {
        pts.iter()
            .map(|p| (p.coords - mean.coords).dot(v))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            })
    };
    let ((a0, a1), (b0, b1)) = (extent(&axis), extent(&across));
    let m = mean + axis * ((a0 + a1) / 2.0) + across * ((b0 + b1) / 2.0);
    Some((m, (a1 - a0) / 2.0))
}

impl Spatial for Middle {
    fn kind(&self) -> StepKind {
        StepKind::Middle
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let n = cx.map.len();
        let Some(landmark) = landmarks.first() else {
            // No landmark: the middle of the whole map.
            let all: Vec<usize> = (0..n).collect();
            let b = bell(cx, &all).ok_or(super::NO_AREA)?;
            let base = (0..n).map(|j| b.at(&cx.map.areas[j].centroid)).collect();
            return Spread::of(base);
        };
        let support = cx.support(landmark);
        if self.point {
            return middles(cx, &support);
        }
        // Each connected part of the support has its own middle: "the corridor" on a map with
        // several is the middle of each, not of their union.
        let mut bells: HashMap<usize, Bell> = HashMap::new();
        for part in connected(cx, &support) {
            let ids: Vec<usize> = part.iter().map(|s| s.0).collect();
            if let Some(b) = bell(cx, &ids) {
                bells.extend(ids.into_iter().map(|i| (i, b)));
            }
        }
        let mut base = vec![0.0; n];
        let mut contained = false;
        for &(i, li) in &support {
            let Some(b) = bells.get(&i) else {
                continue;
            };
            let inside = cx.map.inside(i);
            contained |= !inside.is_empty();
            for j in inside {
                base[j] += li * b.at(&cx.map.areas[j].centroid);
            }
            base[i] += li * b.at(&cx.map.areas[i].centroid);
        }
        let corridor = support.first().is_some_and(|&(i, _)| cx.is_corridor(i));
        if contained && !corridor {
            // The areas inside: the landmark itself is not in its own middle.
            for &(i, _) in &support {
                base[i] = 0.0;
            }
            return Spread::of(base);
        }
        let beside = cx.bordering(&support, |i, wall| {
            bells.get(&i).map_or(0.0, |b| b.at(wall))
        });
        let top = base.iter().copied().fold(0.0, f64::max);
        for (b, x) in base.iter_mut().zip(beside) {
            *b += top * cx.p.end_neighbour_weight * x;
        }
        Spread::of(base)
    }
}

/// The middle of each place of `support` as a point in one of its areas, each with the place's
/// weight.
fn middles(cx: &Context, support: &[(usize, f64)]) -> Result<Spread, String> {
    let mut w = vec![0.0; cx.map.len()];
    let mut points: Vec<Placed> = Vec::new();
    for part in super::pieces::parts(cx, support) {
        let ids: Vec<usize> = part.iter().map(|s| s.0).collect();
        let weight = part.iter().map(|s| s.1).fold(0.0, f64::max);
        let middle = match ids.as_slice() {
            // Its centre, where the robot can stand there; else the interior point it is sent to.
            [i] => Some(centre(cx, *i)),
            _ => outline_middle(&super::pieces::corners(cx.map, &ids)).map(|m| m.0),
        };
        let Some(m) = middle else { continue };
        if let Some(p) = Placed::within(cx, &ids, m, (ids[0], m, weight)) {
            w[p.area] += weight;
            points.push(p);
        }
    }
    let best = Placed::best(&points).ok_or(super::NO_AREA)?;
    let moved = best.moved("between its pieces: moved into the nearest");
    let note = format!(
        "the middle of {} itself: ({:.2}, {:.2}) in {}{moved}",
        cx.label(best.landmark),
        best.point.x,
        best.point.y,
        cx.label(best.area)
    );
    let mut s = Spread::noted(w, note)?;
    s.points = points;
    Ok(s)
}

/// How far from every wall the centre of an area must be for the robot to be sent there
/// (metres): half a robot's width and a margin. Closer, it goes to the area's interior point.
const CENTRE_CLEARANCE: f64 = 0.5;

/// The middle of one area as a person means it, its centroid, when it lies inside the area and
/// clear of its walls; else the area's interior point (where its goal is).
fn centre(cx: &Context, i: usize) -> P2 {
    let a = &cx.map.areas[i];
    let c = a.centroid;
    let inside = a.shapes.iter().any(|s| s.contains(&c));
    let clear = a
        .shapes
        .iter()
        .map(|s| s.boundary_distance(&c))
        .fold(f64::INFINITY, f64::min);
    if inside && clear >= CENTRE_CLEARANCE {
        c
    } else {
        a.goal
    }
}

/// `g(p) = exp(-|p - m|^2 / (2 sigma^2))` around the middle `m` of an outline.
#[derive(Clone, Copy)]
struct Bell {
    m: P2,
    sigma: f64,
}

impl Bell {
    fn at(&self, p: &P2) -> f64 {
        (-(p - self.m).norm_squared() / (2.0 * self.sigma * self.sigma)).exp()
    }
}

/// The bell around the middle of the outline of `areas`.
fn bell(cx: &Context, areas: &[usize]) -> Option<Bell> {
    let pts: Vec<P2> = areas
        .iter()
        .flat_map(|&i| cx.map.areas[i].shapes.iter())
        .flat_map(|s| s.outer.iter().copied())
        .collect();
    let (m, half) = outline_middle(&pts)?;
    let sigma = (cx.p.middle_spread * half).max(cx.p.sigma_min);
    Some(Bell { m, sigma })
}

/// The support split into parts whose areas share walls (in support order within each part).
fn connected(cx: &Context, support: &[(usize, f64)]) -> Vec<Vec<(usize, f64)>> {
    let mut part = vec![usize::MAX; support.len()];
    let mut parts = Vec::new();
    for start in 0..support.len() {
        if part[start] != usize::MAX {
            continue;
        }
        let id = parts.len();
        part[start] = id;
        let mut stack = vec![start];
        let mut members = Vec::new();
        while let Some(k) = stack.pop() {
            members.push(k);
            for (m, s) in support.iter().enumerate() {
                let touches = cx.map.touching[support[k].0].iter().any(|t| t.0 == s.0);
                if part[m] == usize::MAX && touches {
                    part[m] = id;
                    stack.push(m);
                }
            }
        }
        members.sort_unstable();
        parts.push(members.into_iter().map(|k| support[k]).collect());
    }
    parts
}
