//! "not the one by the kitchen", "but not yosemite", "the restroom that isn't next to the
//! kitchen": the excluded place `X` is grounded *within* the candidates (so "not the big one"
//! is the big one of these), then `b'(j) = b(j) (1 - X(j) / max X) + epsilon max b`.

use super::{Context, Outcome, Selector};
use crate::belief::Belief;

pub(crate) struct Exclusion;

impl Selector for Exclusion {
    fn name(&self) -> &'static str {
        "exclusion"
    }

    fn select(&self, cx: &Context, candidates: &Belief, landmark: Option<&Belief>) -> Outcome {
        let Some(x) = landmark else {
            return Outcome::Ignored("what to exclude matched nothing on the map".into());
        };
        let top = x.max();
        if top <= 0.0 {
            return Outcome::Ignored("what to exclude matched nothing on the map".into());
        }
        let excluded = x.ranked(1).first().map(|&(j, _)| j);
        let floor = cx.p.epsilon * candidates.max();
        let w: Vec<f64> = candidates
            .w
            .iter()
            .zip(&x.w)
            .map(|(&b, &xi)| {
                if b > 0.0 {
                    b * (1.0 - xi / top) + floor
                } else {
                    0.0
                }
            })
            .collect();
        match Belief::from_weights(w) {
            Some(b) if b.ranked(1).first().map(|&(j, _)| j) != excluded => Outcome::Applied(
                b,
                format!(
                    "excluded {}",
                    excluded.map_or("it".to_string(), |j| cx.label(j))
                ),
            ),
            _ => Outcome::Ignored("excluding it would leave no candidate".into()),
        }
    }
}
