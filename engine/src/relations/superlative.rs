//! "the office farthest from the entrance", "the phone room closest to the kitchen": the
//! candidates ranked by their distance to the landmark, like a direction adjective ranks by
//! projection (Eq. 9): `gamma(j) = exp(beta (t(j) - 1))` with `t` the normalised nearness (or
//! farness) among the candidates.
//!
//! The distance is the walk from the landmark (plan.rs `DoorGraph::walking`: door to door, each
//! area crossed in a straight line) when RON `updates.superlative_walking` is on and doors lead
//! to at least two candidates; otherwise, and for candidates no door path reaches, the plan
//! distance of [`Context::distance`] (polygon gaps). The trace says which.

use beliefnav_grammar::Extreme;

use super::{Context, Outcome, Selector};
use crate::belief::Belief;
use crate::spatial::rank_by;

pub(crate) struct Superlative(pub Extreme);

impl Selector for Superlative {
    fn name(&self) -> &'static str {
        "superlative"
    }

    fn select(&self, cx: &Context, candidates: &Belief, landmark: Option<&Belief>) -> Outcome {
        let Some(l) = landmark else {
            return Outcome::Ignored("a superlative needs a place to measure from".into());
        };
        let cands = cx.candidates(candidates);
        let plan = || -> Vec<(usize, f64)> {
            cands
                .iter()
                .map(|&j| (j, cx.distance(l, j)))
                .filter(|x| x.1.is_finite())
                .collect()
        };
        // Walking distance where doors lead to at least two candidates; else the plan's.
        let (d, by) = if cx.p.superlative_walking {
            let walk: Vec<(usize, f64)> = cands
                .iter()
                .copied()
                .zip(cx.walking(l, &cands))
                .filter(|x| x.1.is_finite())
                .collect();
            if walk.len() >= 2 {
                (walk, "walking")
            } else {
                (plan(), "plan distance: no door path to two of them")
            }
        } else {
            (plan(), "plan distance")
        };
        if d.len() < 2 {
            return Outcome::Ignored(format!(
                "only {} candidate(s) to compare: nothing to rank",
                d.len()
            ));
        }
        let sign = match self.0 {
            Extreme::Nearest => -1.0,
            Extreme::Farthest => 1.0,
        };
        let dist = |j: usize| {
            d.iter()
                .find(|x| x.0 == j)
                .map_or(f64::NEG_INFINITY, |x| sign * x.1)
        };
        let mut w = candidates.w.clone();
        // Areas that are not candidates keep their small weight; only candidates are ranked.
        rank_by(
            &mut w,
            |j| {
                let v = dist(j);
                if v.is_finite() {
                    v
                } else {
                    -1e9
                }
            },
            cx.p.beta,
            cx.p.candidate_fraction,
            Some(cx.map),
        );
        let best = d
            .iter()
            .copied()
            .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
            .expect("two or more");
        match Belief::from_weights(w) {
            Some(b) => Outcome::Applied(
                b,
                format!(
                    "{} of {} candidates by {by}: {} at {:.1} m",
                    match self.0 {
                        Extreme::Nearest => "nearest",
                        Extreme::Farthest => "farthest",
                    },
                    d.len(),
                    cx.label(best.0),
                    best.1
                ),
            ),
            None => Outcome::Ignored("no candidate left to rank".into()),
        }
    }
}
