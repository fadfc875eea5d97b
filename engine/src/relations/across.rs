//! "across the hall from the kitchen", "opposite X" (RON `across`): for each corridor
//! (`corridor_categories`) that area `i` of X's support shares a wall with, the areas sharing a
//! wall with that corridor that lie beyond the shared wall (`(c_j - w) . n > 0` with `w` the
//! wall's midpoint and `n` the unit vector from `c_i` to `w`), weighted by
//! `exp(-along^2 / (2 sigma^2))` of their offset along the wall, `along = (c_j - c_i) . u` with
//! `u` perpendicular to `n`, `sigma = max(sqrt|B_i| / 2, across_sigma_min)`. The wall X shares
//! with the corridor fixes the corridor's local axis, which handles bends.

use nalgebra::Vector2;

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::geometry::P2;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["across"],
    params: &[
        "across_sigma_min",
        "corridor_categories",
        "support_cutoff",
        "max_support",
    ],
};

pub(crate) struct Across;

impl Spatial for Across {
    fn kind(&self) -> StepKind {
        StepKind::Across
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let mut out = vec![0.0; cx.map.len()];
        let corridor = |j: usize| cx.is_corridor(j);
        for (i, li) in cx.support(landmark) {
            let sigma = sigma(cx, i);
            for &(k, _, wall) in cx.map.touching[i].iter().filter(|t| corridor(t.0)) {
                for (j, w) in beyond(cx, i, wall, &cx.map.touching[k], sigma, &corridor) {
                    out[j] += li * w;
                }
            }
        }
        Spread::of(out)
    }
}

/// The tolerance along the wall for landmark area `i`: `max(sqrt|B_i| / 2, across_sigma_min)`.
pub(super) fn sigma(cx: &Context, i: usize) -> f64 {
    (cx.map.areas[i].size.sqrt() / 2.0).max(cx.p.across_sigma_min)
}

/// Of the areas `others` bordering the space that area `i` meets at `wall`, those (spaces
/// aside) on the far side of it, each with `exp(-along^2 / (2 sigma^2))` of its offset along the
/// wall.
pub(super) fn beyond(
    cx: &Context,
    i: usize,
    wall: P2,
    others: &[(usize, f64, P2)],
    sigma: f64,
    space: &dyn Fn(usize) -> bool,
) -> Vec<(usize, f64)> {
    let ci = cx.map.areas[i].centroid;
    let n = wall - ci;
    if n.norm() < 1e-9 {
        return Vec::new();
    }
    let n = n / n.norm();
    let u = Vector2::new(-n.y, n.x);
    others
        .iter()
        .filter(|&&(j, _, _)| j != i && !space(j))
        .filter_map(|&(j, _, _)| {
            let cj = cx.map.areas[j].centroid;
            if (cj - wall).dot(&n) <= 0.0 {
                return None;
            }
            let along = (cj - ci).dot(&u);
            Some((j, (-(along * along) / (2.0 * sigma * sigma)).exp()))
        })
        .collect()
}
