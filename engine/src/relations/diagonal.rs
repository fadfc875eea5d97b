//! "the room diagonally across from the kitchen", "kitty-corner from X" (RON `relations`:
//! `Diagonal`): across the corridor from X, as across.rs finds it (the areas beyond the wall X
//! shares with a corridor, or beyond a walkway's long axis for a room drawn over it), but one
//! place along rather than straight across. Along the corridor (the wall's direction `u`, or
//! the walkway's axis), X and each area `j` across cover the intervals `I_X` and `I_j`; `j`
//! weighs `(1 - overlap / min(|I_X|, |I_j|)) * exp(-gap^2 / (2 sigma^2))`, with `overlap` the
//! length the intervals share, `gap` the distance between them, and `sigma` half of across.rs's
//! tolerance (`max(sqrt|B_X| / 2, across_sigma_min) / 2`) scaled by the tighteners. So the area straight across (its interval within
//! X's) weighs nothing, its neighbours on either side (touching X's interval) the most, and areas
//! farther along fade. Both neighbours qualify: without a direction, that is a question.

use super::across::{across_corridors, sigma};
use super::{first, Context, Declared, Spatial, Spread};
use nalgebra::Vector2;

use crate::belief::Belief;
use crate::result::{RelationStep, StepKind};

pub(crate) static STEP: RelationStep = RelationStep {
    name: "diagonal",
    did: "put the belief diagonally across from {}",
};

pub(crate) struct Diagonal {
    /// "directly diagonally across": the tighteners' product, which narrows the spread.
    pub tight: f64,
}

impl Spatial for Diagonal {
    fn kind(&self) -> StepKind {
        StepKind::Relation(&STEP)
    }

    fn declared(&self) -> Declared {
        Declared {
            phrases: &["relations"],
            params: &[
                "across_sigma_min",
                "corridor_categories",
                "support_cutoff",
                "max_support",
            ],
        }
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = first(landmarks)?;
        let mut out = vec![0.0; cx.map.len()];
        for (i, li) in cx.support(landmark) {
            // One place along is the next area, not one beyond it: half the across tolerance.
            let spread = sigma(cx, i) / 2.0 * self.tight;
            let weight = |j: usize, u: Vector2<f64>| {
                let (a, b) = (cx.extent(i, &u), cx.extent(j, &u));
                let shorter = (a.1 - a.0).min(b.1 - b.0);
                let shared = a.1.min(b.1) - a.0.max(b.0);
                let overlap = if shorter > 0.0 {
                    (shared / shorter).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                let gap = (-shared).max(0.0);
                (1.0 - overlap) * (-(gap * gap) / (2.0 * spread * spread)).exp()
            };
            for (_, j, w) in across_corridors(cx, i, &weight, &|_| true) {
                out[j] += li * w;
            }
        }
        if out.iter().all(|&x| x <= 0.0) {
            return Err("the landmark opens onto no corridor with anything across it".into());
        }
        let note = "frame: map; across the corridor from the landmark, one place along it".into();
        Spread::noted(out, note)
    }
}
