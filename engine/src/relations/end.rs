//! "at the end of the corridor", "at the far end of X" (RON `ends`; `true` for the far end):
//! the two ends of X's support outline along its principal axis (PCA of the outline points,
//! so a corridor drawn as several segments has the ends of the whole), each the middle of the
//! outline's extreme edge; areas within `3 sigma_min` of an end get `exp(-d^2 / (2 sigma_min^2))`
//! of their distance `d` to it. "The far end" keeps only the end farther from the robot; with
//! the robot's position unknown, the end away from the middle of the level, which is where a
//! wing of a building has its far end, whatever its own long axis.
//!
//! Each end also gives a point, for "the far end of the north corridor" with no head of its own:
//! the end moved `END_INSIDE` metres (or a quarter of the way) towards the middle of X's
//! support, in the area holding it (as offset.rs finds it). When the destination is that point
//! (`Constraint::point`), it stands in one of X's own areas and the belief is over the areas
//! holding the points: what lies near the end is not the end of X.

use nalgebra::Vector2;

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::geometry::P2;
use crate::map::TIE_METRES;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["ends"],
    params: &["sigma_min", "support_cutoff", "max_support"],
};

/// How far in from its end the point at an end of a place stands, at most (metres).
const END_INSIDE: f64 = 1.0;

pub(crate) struct End {
    /// "The far end": the robot's position, whose end is not meant.
    pub away_from: Option<P2>,
    /// "The far end" said with the robot's position unknown: the end away from the middle of
    /// the level, when the landmark has one ("the far end of the west wing"); else both ends.
    pub far: bool,
    /// The destination is the point at the end of the landmark itself.
    pub point: bool,
}

/// The far end of a landmark from the middle of its level (the mean of its areas' centres):
/// the middle of the outline points farthest from it (within `width`). `None` when that point
/// is not clearly off the middle (a corridor through the middle has no far end from there).
fn away_from_the_middle(cx: &Context, i: usize, pts: &[P2], width: f64) -> Option<P2> {
    let map = cx.map;
    let level: Vec<usize> = (0..map.len()).filter(|&k| map.same_level(i, k)).collect();
    let middle = level
        .iter()
        .fold(Vector2::zeros(), |m, &k| m + map.areas[k].centroid.coords)
        / level.len().max(1) as f64;
    let middle = P2::from(middle);
    let far = pts.iter().map(|p| (p - middle).norm()).reduce(f64::max)?;
    let near: Vec<&P2> = pts
        .iter()
        .filter(|p| (*p - middle).norm() >= far - width - TIE_METRES)
        .collect();
    let end = P2::from(near.iter().fold(Vector2::zeros(), |m, p| m + p.coords) / near.len() as f64);
    ((end - middle).norm() >= 0.5 * far).then_some(end)
}

impl Spatial for End {
    fn kind(&self) -> StepKind {
        StepKind::End
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let support = cx.support(landmark);
        let pts: Vec<P2> = support
            .iter()
            .flat_map(|&(i, _)| {
                cx.map.areas[i]
                    .shapes
                    .iter()
                    .flat_map(|s| s.outer.iter().copied())
            })
            .collect();
        let (mean, axis) = super::principal_axis(&pts).ok_or(super::NO_AREA)?;
        let proj = |p: &P2| (p - mean).dot(&axis);
        let lo = pts
            .iter()
            .copied()
            .min_by(|a, b| proj(a).total_cmp(&proj(b)))
            .ok_or(super::NO_AREA)?;
        let hi = pts
            .iter()
            .copied()
            .max_by(|a, b| proj(a).total_cmp(&proj(b)))
            .ok_or(super::NO_AREA)?;
        // The end point is the middle of the outline's extreme edge, not one corner of it.
        let width = (cx.p.sigma_min).max(1.0);
        let end_at = |extreme: P2| {
            let near: Vec<&P2> = pts
                .iter()
                // A corner exactly `width` in is in, whatever rounding says after a turn.
                .filter(|p| (proj(p) - proj(&extreme)).abs() <= width + TIE_METRES)
                .collect();
            P2::from(near.iter().fold(Vector2::zeros(), |m, p| m + p.coords) / near.len() as f64)
        };
        let mut ends = vec![end_at(lo), end_at(hi)];
        if let Some(from) = self.away_from {
            ends.sort_by(|a, b| (b - from).norm().total_cmp(&(a - from).norm()));
            ends.truncate(1);
        } else if self.far {
            if let Some(end) = away_from_the_middle(cx, support[0].0, &pts, width) {
                ends = vec![end];
            }
        }
        let sigma = cx.p.sigma_min;
        let mut out = vec![0.0; cx.map.len()];
        let mut points = Vec::new();
        let own: Vec<usize> = support.iter().map(|s| s.0).collect();
        for e in &ends {
            let inward = mean - e;
            let step = (inward.norm() / 4.0).min(END_INSIDE);
            let at = inward.try_normalize(1e-9).map(|dir| *e + dir * step);
            if self.point {
                let placed =
                    at.and_then(|at| super::Placed::within(cx, &own, at, (support[0].0, *e, 1.0)));
                if let Some(p) = placed {
                    out[p.area] += 1.0;
                    points.push(p);
                }
                continue;
            }
            if let Some(at) = at {
                points.extend(super::Placed::walkable(cx, support[0].0, at, *e, 1.0));
            }
            let level = cx.map.areas[support[0].0].level.clone();
            // Areas within `3 sigma` of the end point (a radius, not the box the query uses).
            let radius = 3.0 * sigma;
            for j in cx.map.within_box(*e, *e, radius) {
                if cx.map.areas[j].level != level {
                    continue;
                }
                let d = (cx.map.closest_point(j, e) - e).norm();
                if d > radius + TIE_METRES {
                    continue;
                }
                out[j] += (-(d * d) / (2.0 * sigma * sigma)).exp();
            }
        }
        let mut s = Spread::of(out)?;
        s.points = points;
        Ok(s)
    }
}
