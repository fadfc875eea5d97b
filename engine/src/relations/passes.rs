//! "the hallway that runs past A and B", "the corridor passing the kitchen": a corridor-kind
//! area (`corridor_categories`) near every landmark.
//!
//! With `n_L(k) = sum_i L(i) exp(-g(i,k)^2 / (2 sigma^2))` for a corridor area `k` (`g` the
//! polygon gap, `sigma = passes_sigma * tight`),
//! `w(k) = prod_L max_{k' in G(k)} n_L(k') * max(mean_L n_L(k), epsilon)`, `G(k)` the corridor
//! areas of `k`'s name on its level: a corridor drawn as segments runs past what any of its
//! segments passes, and of its segments those passing the landmarks weigh most.

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

pub(crate) struct Passes {
    pub tight: f64,
}

pub(crate) const RON: Declared = Declared {
    phrases: &["passes"],
    params: &[
        "passes_sigma",
        "corridor_categories",
        "epsilon",
        "support_cutoff",
        "max_support",
    ],
};

impl Spatial for Passes {
    fn kind(&self) -> StepKind {
        StepKind::Proximity
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let (map, p) = (cx.map, cx.p);
        let corridors: Vec<usize> = (0..map.len())
            .filter(|&k| map.areas[k].is_any_of(&p.corridor_categories))
            .collect();
        if corridors.is_empty() || landmarks.is_empty() {
            return Err("this map has no corridor-kind area to run past".into());
        }
        let sigma = p.passes_sigma * self.tight;
        // Per landmark, how near each corridor area is to it.
        let near: Vec<Vec<f64>> = landmarks
            .iter()
            .map(|l| {
                let support = l.support(p.support_cutoff, p.max_support);
                let mut n = vec![0.0; map.len()];
                for &k in &corridors {
                    n[k] = support
                        .iter()
                        .filter(|&&(i, _)| i != k)
                        .filter_map(|&(i, li)| map.gap_within(i, k, 4.0 * sigma).map(|g| (g, li)))
                        .map(|(g, li)| li * (-g * g / (2.0 * sigma * sigma)).exp())
                        .sum();
                }
                n
            })
            .collect();
        let name = |k: usize| {
            map.areas[k]
                .name
                .as_deref()
                .map(str::to_lowercase)
                .filter(|n| !n.is_empty())
        };
        let mut w = vec![0.0; map.len()];
        for &k in &corridors {
            let group: Vec<usize> = match name(k) {
                Some(n) => corridors
                    .iter()
                    .copied()
                    .filter(|&o| map.same_level(o, k) && name(o).as_deref() == Some(n.as_str()))
                    .collect(),
                None => vec![k],
            };
            // The corridor runs past every landmark; of its segments, those that pass them.
            let own = near.iter().map(|n| n[k]).sum::<f64>() / near.len() as f64;
            w[k] = near
                .iter()
                .map(|n| group.iter().map(|&o| n[o]).fold(0.0, f64::max))
                .product::<f64>()
                * own.max(p.epsilon);
        }
        match Belief::from_weights(w) {
            Some(b) => Spread::with(b,
                format!(
                    "frame: map; corridors near each of the {} landmark(s), segments of one named corridor together",
                    landmarks.len()
                ),
            ),
            None => Err("no corridor runs near every landmark".into()),
        }
    }
}
