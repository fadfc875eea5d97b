//! "at the north end of the west wing", "in the south part of X", and "on the west side of X"
//! when X contains areas (RON `direction_prefixes` / `direction_nouns`: `Inside`, or `Auto` with
//! a container): the areas inside X (or, for a spread-out X such as "the south side", X's own
//! support) ranked by how far they lie in the direction `e`, Eq. 9's
//! `gamma(j) = exp(inside_beta (t(j) - 1))` with `t` the normalised projection `c_j . e`.
//!
//! A landmark with nothing inside it also has what lies at that end of it: "the exit at the
//! bottom of the lobby" is outside the lobby, against its south wall. Each area `j` beyond the
//! support area `i`'s extreme edge in `e` (its centre past that edge) gets, on top,
//! `end_neighbour_weight * max(base) * L(i) exp(-d^2 / (2 sigma_min^2))`, `d` its distance to the
//! middle of that edge, within `3 sigma_min`. The landmark itself stays first for a phrase with
//! no head of another kind ("the north end of the west wing").

use nalgebra::Vector2;

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::geometry::P2;
use crate::map::TIE_METRES;
use crate::result::StepKind;
use crate::spatial::rank_by;

pub(crate) const RON: Declared = Declared {
    phrases: &["directions", "direction_prefixes", "direction_nouns"],
    params: &[
        "inside_beta",
        "end_neighbour_weight",
        "sigma_min",
        "support_cutoff",
        "max_support",
    ],
};

pub(crate) struct Inside {
    /// Compass degrees counter-clockwise from east, north at 90.
    pub angle: f64,
}

/// Whether "on the west side of X" means inside X: X (its top area) contains other areas.
pub(crate) fn is_container(cx: &Context, landmark: &Belief) -> bool {
    cx.support(landmark)
        .first()
        .is_some_and(|&(i, _)| !cx.map.inside(i).is_empty())
}

impl Spatial for Inside {
    fn kind(&self) -> StepKind {
        StepKind::Inside
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let e = cx.map.direction(self.angle);
        let mut base = vec![0.0; cx.map.len()];
        let support = cx.support(landmark);
        let mut contained = false;
        for &(i, li) in &support {
            for j in cx.map.inside(i) {
                base[j] += li;
                contained = true;
            }
        }
        if !contained {
            for &(i, li) in &support {
                base[i] += li;
            }
        }
        rank_by(
            &mut base,
            |j| cx.map.areas[j].centroid.coords.dot(&e),
            cx.p.inside_beta,
            0.0,
            None,
        );
        if !contained {
            let top = base.iter().copied().fold(0.0, f64::max);
            let mut beyond = vec![0.0; cx.map.len()];
            for &(i, li) in &support {
                at_the_end(cx, i, &e, li * top * cx.p.end_neighbour_weight, &mut beyond);
            }
            for (b, x) in base.iter_mut().zip(beyond) {
                *b += x;
            }
        }
        Spread::of(base)
    }
}

/// Adds `weight exp(-d^2 / (2 sigma_min^2))` to each area beyond `i`'s extreme edge towards `e`.
fn at_the_end(cx: &Context, i: usize, e: &Vector2<f64>, weight: f64, out: &mut [f64]) {
    let pts: Vec<P2> = cx.map.areas[i]
        .shapes
        .iter()
        .flat_map(|s| s.outer.iter().copied())
        .collect();
    let Some(far) = pts.iter().map(|p| p.coords.dot(e)).reduce(f64::max) else {
        return;
    };
    let width = cx.p.sigma_min.max(1.0);
    let edge: Vec<&P2> = pts
        .iter()
        .filter(|p| p.coords.dot(e) >= far - width - TIE_METRES)
        .collect();
    let end = P2::from(edge.iter().fold(Vector2::zeros(), |m, p| m + p.coords) / edge.len() as f64);
    let sigma = cx.p.sigma_min;
    let radius = 3.0 * sigma;
    for j in cx.map.around(i, radius) {
        if j == i || cx.map.areas[j].centroid.coords.dot(e) <= far + TIE_METRES {
            continue;
        }
        let d = (cx.map.closest_point(j, &end) - end).norm();
        if d <= radius + TIE_METRES {
            out[j] += weight * (-(d * d) / (2.0 * sigma * sigma)).exp();
        }
    }
}
