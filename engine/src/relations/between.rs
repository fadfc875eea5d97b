//! "between 113 and 115", "in between X and Y" (RON `between`): for each pair `(i, k)` of the two
//! landmarks' supports on one level, the areas `j` within `2 sigma` of the segment `c_i c_k`
//! whose centre projects strictly inside it get `exp(-(d_seg(j)^2 + cw perp_j^2) / (2 sigma^2))`
//! with `d_seg` the gap from the segment to `j`'s polygon, `perp` its centre's offset from the segment and
//! `sigma = max(between_width |c_i c_k|, between_sigma_min)`. Each pair spreads its mass
//! `L1(i) L2(k) / (|c_i c_k|^2 + between_sigma_min^2)` over its band, so a tight pair ("the
//! office between 113 and 115") concentrates while a far pair spreads thin, and of an ambiguous
//! landmark ("between 108 and the stairs") the pair closest together weighs most. Two places
//! that face each other along a stretch (a hall and the corridor beside it) also have between
//! them every area mostly inside the convex hull of their outlines with the two on opposite
//! sides ([`hull_band`]), each as if on the segment: "the three little rooms between the
//! open-plan office and the east corridor" are all three, not the one the segment crosses.
//!
//! When the destination is the point between them ("halfway between A and B", "the spot
//! between A and B", "stop between A and B": `Constraint::point`), each pair gives instead the
//! middle of the gap between them: of the closest pairs of points of the two outlines (each
//! corner of one with its nearest point of the other, those within [`BAND_TIE`] of the least
//! gap), the middle of the band their midpoints form (walls facing each other across a
//! corridor: the middle of the stretch where they face), in the area holding it (or moved to the
//! nearest walkable one, as offset.rs does). The belief is over the areas holding those points,
//! each with its pair's mass: the areas the band of `c_i c_k` crosses are not other answers (a
//! corridor and the room it passes both lie between two rooms facing each other).

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::{geometry, TIE_METRES};
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["between", "conjunctions"],
    params: &[
        "between_width",
        "between_sigma_min",
        "centroid_weight",
        "support_cutoff",
        "max_support",
    ],
};

pub(crate) struct Between {
    /// The destination is the middle of the gap, not an area between.
    pub point: bool,
}

/// Closest pairs of points this close to the least gap (metres) are one band.
const BAND_TIE: f64 = 0.01;

impl Spatial for Between {
    fn kind(&self) -> StepKind {
        StepKind::Between
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let [first, second] = landmarks else {
            return Err(super::NO_AREA.into());
        };
        let mut out = vec![0.0; cx.map.len()];
        let mut points = Vec::new();
        let (s1, s2) = (cx.support(first), cx.support(second));
        for &(i, li) in &s1 {
            for &(k, lk) in &s2 {
                if i == k || !cx.map.same_level(i, k) {
                    continue;
                }
                let (a, b) = (cx.map.areas[i].centroid, cx.map.areas[k].centroid);
                let seg = b - a;
                let len = seg.norm();
                if len < 1e-6 {
                    continue;
                }
                let pair = li * lk / (len * len + cx.p.between_sigma_min * cx.p.between_sigma_min);
                if self.point {
                    if let Some(m) = midpoint(cx, i, k, pair) {
                        out[m.area] += pair;
                        points.push(m);
                    }
                    continue;
                }
                let sigma = (cx.p.between_width * len).max(cx.p.between_sigma_min);
                // The band is the areas within `2 sigma` of the segment: a distance, so the same
                // areas whichever way the map is turned (the box query only narrows the search).
                let band_width = 2.0 * sigma;
                let mut band: Vec<(usize, f64)> = Vec::new();
                for j in cx.map.within_box(a.inf(&b), a.sup(&b), band_width) {
                    if j == i || j == k || !cx.map.same_level(i, j) {
                        continue;
                    }
                    let c = cx.map.areas[j].centroid;
                    let t = (c - a).dot(&seg) / (len * len);
                    // Strictly between the ends: a centre level with an end (a door below the
                    // lobby's middle) is out, also when rounding puts it a hair inside.
                    if t * len <= TIE_METRES || t * len >= len - TIE_METRES {
                        continue;
                    }
                    let perp = ((c - a) - seg * t).norm();
                    let d = geometry::segment_gap(&a, &b, &cx.map.areas[j].shapes);
                    if d > band_width + TIE_METRES {
                        continue;
                    }
                    let d2 = d * d + cx.p.centroid_weight * perp * perp;
                    band.push((j, (-d2 / (2.0 * sigma * sigma)).exp()));
                }
                for (j, f) in hull_band(cx, i, k) {
                    match band.iter_mut().find(|x| x.0 == j) {
                        Some(x) => x.1 = x.1.max(f),
                        None => band.push((j, f)),
                    }
                }
                let total: f64 = band.iter().map(|x| x.1).sum();
                if total > 0.0 {
                    for (j, v) in band {
                        out[j] += pair * v / total;
                    }
                }
            }
        }
        let mut s = Spread::of(out)?;
        s.points = points;
        Ok(s)
    }
}

/// Grid points per side sampled over an area's box to measure how much of it a hull holds.
const HULL_SAMPLES: u32 = 6;

/// An area lies between two others along a stretch when at least this share of it is inside
/// the convex hull of their outlines.
const HULL_MIN: f64 = 0.5;

/// The cosine under which the ways from an area to the two landmarks point apart: it lies
/// between them, not beside both.
const APART: f64 = -0.5;

/// The areas mostly inside the convex hull of the outlines of `i` and `k` that have the two on
/// opposite sides, each with the share of it the hull holds: what lies between two places that
/// face each other along a stretch ("the three little rooms between the open-plan office and
/// the east corridor"), where the segment between their centres crosses only one of them.
fn hull_band(cx: &Context, i: usize, k: usize) -> Vec<(usize, f64)> {
    let map = cx.map;
    let pts: Vec<geometry::P2> = [i, k]
        .iter()
        .flat_map(|&a| map.areas[a].shapes.iter())
        .flat_map(|s| s.outer.iter().copied())
        .collect();
    let hull = parry2d_f64::transformation::convex_hull(&pts);
    if hull.len() < 3 {
        return Vec::new();
    }
    let (lo, hi) = geometry::bounds(&hull);
    // A grid over each area's box in the map's own north: the same points however the map is
    // turned.
    let (east, north) = (map.direction(0.0), map.direction(90.0));
    let t = |n: u32| (f64::from(n) + 0.5) / f64::from(HULL_SAMPLES);
    let mut out = Vec::new();
    for j in map.within_box(lo, hi, 0.0) {
        if j == i || j == k || !map.same_level(i, j) {
            continue;
        }
        let area = &map.areas[j];
        let extent = |v: &nalgebra::Vector2<f64>| {
            area.shapes
                .iter()
                .flat_map(|s| s.outer.iter())
                .map(|p| p.coords.dot(v))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x), hi.max(x))
                })
        };
        let ((e0, e1), (n0, n1)) = (extent(&east), extent(&north));
        let (mut whole, mut held) = (0u32, 0u32);
        for a in 0..HULL_SAMPLES {
            for b in 0..HULL_SAMPLES {
                let p = geometry::P2::from(
                    east * (e0 + (e1 - e0) * t(a)) + north * (n0 + (n1 - n0) * t(b)),
                );
                if map.contains(j, &p) {
                    whole += 1;
                    held += u32::from(in_hull(&p, &hull));
                }
            }
        }
        if whole == 0 {
            continue;
        }
        let f = f64::from(held) / f64::from(whole);
        let (gi, ui) = map.offset_from(i, &area.centroid);
        let (gk, uk) = map.offset_from(k, &area.centroid);
        if f < HULL_MIN - TIE_METRES
            || gi <= 0.0
            || gk <= 0.0
            || ui.dot(&uk) / (ui.norm() * uk.norm()) > APART
        {
            continue;
        }
        out.push((j, f));
    }
    out
}

/// Whether `p` lies in the convex polygon `hull`, or within [`TIE_METRES`] of it: a point on its
/// edge is in whichever way rounding falls after the map is turned.
fn in_hull(p: &geometry::P2, hull: &[geometry::P2]) -> bool {
    let sign = geometry::signed_area(hull).signum();
    hull.iter().zip(hull.iter().cycle().skip(1)).all(|(a, b)| {
        let edge = b - a;
        sign * edge.perp(&(p - a)) >= -TIE_METRES * edge.norm()
    })
}

/// The middle of the gap between areas `i` and `k`, where a robot can stand.
fn midpoint(cx: &Context, i: usize, k: usize, weight: f64) -> Option<super::Placed> {
    let mid = gap_middle(cx.map, i, k)?;
    Some(super::Placed {
        second: Some(k),
        ..super::Placed::walkable(cx, i, mid, mid, weight)?
    })
}

/// The middle of the band of closest points between areas `i` and `k`: each corner of one
/// outline with its nearest point of the other, those within [`BAND_TIE`] of the least gap, and
/// the middle of their midpoints' extent along the band (their own principal axis).
fn gap_middle(map: &crate::map::Map, i: usize, k: usize) -> Option<geometry::P2> {
    let mut pairs: Vec<(f64, geometry::P2)> = Vec::new();
    for (a, b) in [(i, k), (k, i)] {
        for s in &map.areas[a].shapes {
            for &v in &s.outer {
                let (gap, off) = map.offset_from(b, &v);
                pairs.push((gap, v - off / 2.0));
            }
        }
    }
    let least = pairs.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    if !least.is_finite() {
        return None;
    }
    let band: Vec<geometry::P2> = pairs
        .into_iter()
        .filter(|p| p.0 <= least + BAND_TIE)
        .map(|p| p.1)
        .collect();
    match band.as_slice() {
        [one] => Some(*one),
        _ => super::middle::outline_middle(&band).map(|m| m.0),
    }
}
