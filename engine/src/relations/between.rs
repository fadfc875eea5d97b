//! "between 113 and 115", "in between X and Y" (RON `between`): for each pair `(i, k)` of the two
//! landmarks' supports on one level, the areas `j` within `2 sigma` of the segment `c_i c_k`
//! whose centre projects strictly inside it get `exp(-(d_seg(j)^2 + cw perp_j^2) / (2 sigma^2))`
//! with `d_seg` the gap from the segment to `j`'s polygon, `perp` its centre's offset from the segment and
//! `sigma = max(between_width |c_i c_k|, between_sigma_min)`. Each pair spreads its mass
//! `L1(i) L2(k) / (|c_i c_k|^2 + between_sigma_min^2)` over its band, so a tight pair ("the
//! office between 113 and 115") concentrates while a far pair spreads thin, and of an ambiguous
//! landmark ("between 108 and the stairs") the pair closest together weighs most.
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
