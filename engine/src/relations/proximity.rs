//! "near the kitchen", "next to X", "beside X" (paper Eq. 12): a Gaussian of the polygon gap
//! around each area of the landmark's support,
//! `b(j) = sum_i L(i) exp(-(g(i,j)^2 + cw r(i,j)^2) / (2 sigma_i^2))`, then
//! `b(j) *= 1 - L(j) / max L` so "near X" is never X. The phrase's spread factor (RON
//! `proximity`) and its tighteners ("just", "right") scale sigma.

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["proximity", "tighteners"],
    params: &[
        "rho",
        "sigma_min",
        "sigma_max",
        "centroid_weight",
        "support_cutoff",
        "max_support",
    ],
};

pub(crate) struct Proximity {
    /// The phrase's spread factor times its tighteners.
    pub spread: f64,
}

impl Spatial for Proximity {
    fn kind(&self) -> StepKind {
        StepKind::Proximity
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let mut out = vec![0.0; cx.map.len()];
        for (i, li) in cx.support(landmark) {
            let sigma = cx.sigma(i, self.spread);
            let radius = 4.0 * sigma;
            for j in cx.map.around(i, radius) {
                if j == i {
                    continue;
                }
                let Some(g) = cx.map.gap_within(i, j, radius) else {
                    continue;
                };
                let (r, _) = cx.reach(i, j);
                let d2 = g * g + cx.p.centroid_weight * r * r;
                out[j] += li * (-d2 / (2.0 * sigma * sigma)).exp();
            }
        }
        cx.exclude_support(&mut out, landmark);
        Spread::of(out)
    }
}
