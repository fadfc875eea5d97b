//! Relations that pick among candidates: given the belief the rest of the phrase leaves in play
//! (the head within its constraints), each re-weights it by one rule and says what it did.
//!
//! | relation | phrase | file |
//! |---|---|---|
//! | superlative | "the office farthest from the entrance" | `superlative.rs` |
//! | order | "the third room from the west exit" | `order.rs` |
//! | group | "the middle one of the three offices" | `group.rs` |
//! | exclusion | "not the one by the kitchen" | `exclusion.rs` |
//! | kind | the head's kind of place ("phone room") | `kind.rs` |
//! | comparative | "the smaller auditorium east of 109" | `comparative.rs` |
//! | landmark frame | "left of the printer as you face it", "behind X" | `facing.rs` |
//! | vertical | "the restroom above the lobby", "below X" | `vertical.rs` |
//! | depth | "the inner of the two stairs", "the outermost office" | `outline.rs` |
//! | wall | "along the south wall", "on the outside wall of X" | `wall.rs` |
//! | outside | "right outside the kitchen" | `outside.rs` |
//! | passes | "the hallway that runs past A and B" | `passes.rs` |
//! | egocentric | "the room on your left" (from the robot's pose) | `egocentric.rs` |
//!
//! Every relation here implements [`Selector`]: it reads the candidates (areas within
//! `candidate_fraction` of the best weight) and, when it needs one, a landmark belief grounded
//! from the uniform prior. A selector that cannot apply returns [`Outcome::Ignored`] with the
//! reason, and the evaluator reports that part of the phrase as not understood.

pub(crate) mod comparative;
mod egocentric;
mod exclusion;
mod facing;
pub(crate) mod group;
mod kind;
mod order;
pub(crate) mod outline;
mod outside;
mod passes;
mod place;
mod superlative;
mod vertical;
mod wall;

pub(crate) use egocentric::Egocentric;
pub(crate) use exclusion::Exclusion;
pub(crate) use facing::LandmarkFrame;
pub(crate) use group::Group;
pub(crate) use kind::kind_mask;
pub(crate) use order::Order;
pub(crate) use outline::Depth;
pub(crate) use outside::Outside;
pub(crate) use passes::Passes;
pub(crate) use place::Placer;
pub(crate) use superlative::Superlative;
pub(crate) use vertical::Vertical;
pub(crate) use wall::Wall;

use crate::belief::Belief;
use crate::map::Map;
use crate::rules::UpdateParams;

/// What a selector sees.
pub(crate) struct Context<'a> {
    pub map: &'a Map,
    pub p: &'a UpdateParams,
}

/// What a selector did.
pub(crate) enum Outcome {
    /// The re-weighted belief, with a note for the trace.
    Applied(Belief, String),
    /// It could not apply; the belief is unchanged and the reason is reported.
    Ignored(String),
}

/// One relation that ranks or filters the candidates of a head.
pub(crate) trait Selector {
    /// The trace's name for it, e.g. `superlative`.
    fn name(&self) -> &'static str;
    /// Re-weights `candidates`; `landmark` is the grounded reference, when the phrase has one.
    fn select(&self, cx: &Context, candidates: &Belief, landmark: Option<&Belief>) -> Outcome;
}

impl Context<'_> {
    /// The areas within `candidate_fraction` of the best weight, best first.
    pub fn candidates(&self, b: &Belief) -> Vec<usize> {
        let top = b.max();
        let mut c: Vec<usize> = (0..b.w.len())
            .filter(|&j| b.w[j] > 0.0 && b.w[j] >= self.p.candidate_fraction * top)
            .collect();
        c.sort_by(|&x, &y| b.w[y].total_cmp(&b.w[x]).then(x.cmp(&y)));
        c
    }

    /// Distance of area `j` from a landmark: the gap to each area of its strong support (at least
    /// half the top weight) plus a little of the centroid distance (ties between touching
    /// areas), averaged with the landmark's weights.
    /// Infinite for an area on another level than all of the support.
    pub fn distance(&self, landmark: &Belief, j: usize) -> f64 {
        // Only the landmark's strong support: a spread region ("the east end") must be measured
        // from its end, not from every area it touches.
        let support = landmark.support(0.5, self.p.max_support);
        let (mut sum, mut weight) = (0.0, 0.0);
        for (i, li) in support {
            let g = self.map.gap(i, j);
            if !g.is_finite() {
                continue;
            }
            let c = (self.map.areas[i].centroid - self.map.areas[j].centroid).norm();
            sum += li * (g + self.p.centroid_weight * c);
            weight += li;
        }
        if weight > 0.0 {
            sum / weight
        } else {
            f64::INFINITY
        }
    }

    /// Whether `j` is of a kind that is passed over when counting rooms (corridors, exits).
    pub fn uncounted(&self, j: usize) -> bool {
        self.map.areas[j].is_any_of(&self.p.uncounted_categories)
    }

    /// Multiplies the candidates' weights by `factor(rank)` for a ranking of them, and every
    /// other area by the factor of the rank after the last: the result, normalised.
    pub fn reweight_ranked(&self, b: &Belief, ranked: &[usize], target: f64) -> Option<Belief> {
        let bump = |rank: f64| (-(rank - target).powi(2) / 0.5).exp();
        let outside = bump(ranked.len() as f64);
        let mut w: Vec<f64> = b.w.iter().map(|x| x * outside).collect();
        for (rank, &j) in ranked.iter().enumerate() {
            w[j] = b.w[j] * bump(rank as f64);
        }
        Belief::from_weights(w)
    }

    pub fn label(&self, j: usize) -> String {
        self.map.areas[j].label()
    }
}
