//! "in the west wing", "inside X", "within X" (RON `containment`): X and the areas inside X
//! (centroid in X; for a nearly convex X, in its convex hull), each with X's weight. An exit
//! contains nothing: "just inside the west exit" (X mostly of `threshold_categories`) is the
//! place the exit opens into, proximity with half the spread.

use super::{Context, Declared, Proximity, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["containment", "tighteners"],
    params: &["threshold_categories", "support_cutoff", "max_support"],
};

pub(crate) struct Containment {
    /// The tighteners' factor, for a threshold ("just inside the exit").
    pub tight: f64,
}

impl Containment {
    /// Whether a landmark is mostly an exit or entrance (a threshold, not a container).
    fn is_threshold(cx: &Context, l: &Belief) -> bool {
        l.ranked(1).first().is_some_and(|&(i, p)| {
            p >= 0.5 && cx.map.areas[i].is_any_of(&cx.p.threshold_categories)
        })
    }
}

impl Spatial for Containment {
    fn kind(&self) -> StepKind {
        StepKind::Containment
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        if Self::is_threshold(cx, landmark) {
            let spread = 0.5 * self.tight;
            return Proximity { spread }.apply(cx, landmarks);
        }
        let mut out = vec![0.0; cx.map.len()];
        for (i, li) in cx.support(landmark) {
            out[i] += li;
            for j in cx.map.inside(i) {
                out[j] += li;
            }
        }
        Spread::of(out)
    }
}
