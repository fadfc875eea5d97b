//! "north of the lobby", "to the west of X", "above X" (paper Eq. 13): the proximity Gaussian,
//! `sigma * directional_spread`, masked to the half-plane beyond the landmark in the direction
//! `e`: `cos(c_j - q_ij, e) > 0`, weighted by `cos^directional_sharpness`, where `q_ij` is the
//! point of landmark area `i` closest to the centre `c_j`. Measuring from the landmark's
//! boundary rather than its centroid makes "north of the hallway" cover the whole north row.
//! Directions are compass angles relative to the map's north (RON `directions`).

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &[
        "directions",
        "direction_prefixes",
        "direction_links",
        "directional_prepositions",
        "tighteners",
    ],
    params: &[
        "rho",
        "sigma_min",
        "sigma_max",
        "centroid_weight",
        "directional_spread",
        "directional_sharpness",
        "support_cutoff",
        "max_support",
    ],
};

/// Cosines at or below this are rounding noise of "exactly beside": far below any real offset
/// (1e-9 of the way north is a nanometre per metre), far above the noise (~1e-14).
const COS_EPSILON: f64 = 1e-9;

pub(crate) struct Directional {
    /// Compass degrees counter-clockwise from east, north at 90.
    pub angle: f64,
    /// The tighteners' factor ("just north of").
    pub tight: f64,
}

impl Spatial for Directional {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let e = cx.map.direction(self.angle);
        let mut out = vec![0.0; cx.map.len()];
        for (i, li) in cx.support(landmark) {
            let sigma = cx.sigma(i, cx.p.directional_spread * self.tight);
            let radius = 4.0 * sigma;
            for j in cx.map.around(i, radius) {
                if j == i {
                    continue;
                }
                let (r, v) = cx.reach(i, j);
                if r < 1e-6 {
                    continue;
                }
                let cos = v.dot(&e) / r;
                // Beside the landmark (cos 0) is not beyond it. Rounding leaves cos ~1e-16 there,
                // and when nothing lies beyond, those specks alone would pick the answer, and pick
                // another when the map is turned: they count as 0.
                if cos <= COS_EPSILON {
                    continue;
                }
                let Some(g) = cx.map.gap_within(i, j, radius) else {
                    continue;
                };
                let d2 = g * g + cx.p.centroid_weight * r * r;
                out[j] +=
                    li * (-d2 / (2.0 * sigma * sigma)).exp() * cos.powf(cx.p.directional_sharpness);
            }
        }
        cx.exclude_support(&mut out, landmark);
        Spread::of(out)
    }
}
