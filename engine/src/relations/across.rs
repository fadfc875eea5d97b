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

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Option<Spread> {
        let landmark = landmarks.first()?;
        let mut out = vec![0.0; cx.map.len()];
        for (i, li) in cx.support(landmark) {
            let ci = cx.map.areas[i].centroid;
            let sigma = (cx.map.areas[i].size.sqrt() / 2.0).max(cx.p.across_sigma_min);
            for &(k, _, wall) in cx.map.touching[i].iter().filter(|t| cx.is_corridor(t.0)) {
                let n = wall - ci;
                if n.norm() < 1e-9 {
                    continue;
                }
                let n = n / n.norm();
                let u = Vector2::new(-n.y, n.x);
                for &(j, _, _) in &cx.map.touching[k] {
                    if j == i || cx.is_corridor(j) {
                        continue;
                    }
                    let cj = cx.map.areas[j].centroid;
                    if (cj - wall).dot(&n) <= 0.0 {
                        continue;
                    }
                    let along = (cj - ci).dot(&u);
                    out[j] += li * (-(along * along) / (2.0 * sigma * sigma)).exp();
                }
            }
        }
        Spread::of(out)
    }
}
