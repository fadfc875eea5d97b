//! "at the north end of the west wing", "in the south part of X", and "on the west side of X"
//! when X contains areas (RON `direction_prefixes` / `direction_nouns`: `Inside`, or `Auto` with
//! a container): the areas inside X (or, for a spread-out X such as "the south side", X's own
//! support) ranked by how far they lie in the direction `e`, Eq. 9's
//! `gamma(j) = exp(inside_beta (t(j) - 1))` with `t` the normalised projection `c_j . e`.

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;
use crate::spatial::rank_by;

pub(crate) const RON: Declared = Declared {
    phrases: &["directions", "direction_prefixes", "direction_nouns"],
    params: &["inside_beta", "support_cutoff", "max_support"],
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
        Spread::of(base)
    }
}
