//! "the room facing the kitchen", "the office that faces the lobby" (RON `adjacency`: `Faces`):
//! what lies across the space its door opens onto from X. For each area `i` of X's support and
//! each space `k` (`facing_categories`: corridors, lobbies...) X shares a wall with, the areas
//! `j` with a door onto `k` that lie beyond it (the across relation's test: `(c_j - w) . n > 0`,
//! `w` the midpoint of the wall X shares with `k`, `n` from `c_i` to `w`) get
//! `L(i) exp(-along^2 / (2 (sigma tight)^2))` of their offset along that wall,
//! `sigma = max(sqrt|B_i| / 2, across_sigma_min)`. When X is itself such a space ("the rooms
//! facing the main hallway"), what opens onto it faces it too: `+ L(i) [door(i, j)]` for the
//! areas `j` that are not spaces.

use std::collections::HashSet;

use super::across::{beyond, sigma};
use super::opens::{door_source, doors_at};
use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::geometry::P2;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["adjacency", "tighteners"],
    params: &[
        "facing_categories",
        "across_sigma_min",
        "support_cutoff",
        "max_support",
    ],
};

pub(crate) struct Faces {
    /// The tighteners' factor ("directly facing"): narrows the tolerance along the wall.
    pub tight: f64,
}

impl Spatial for Faces {
    fn kind(&self) -> StepKind {
        StepKind::Faces
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let support = cx.support(landmark);
        let space = |j: usize| cx.map.areas[j].is_any_of(&cx.p.facing_categories);
        // The spaces each landmark area meets, and the wall where it meets them.
        let spaces: Vec<(usize, usize, P2)> = support
            .iter()
            .flat_map(|&(i, _)| {
                cx.map.touching[i]
                    .iter()
                    .filter(|t| space(t.0))
                    .map(move |&(k, _, wall)| (i, k, wall))
            })
            .collect();
        let ends: HashSet<usize> = support
            .iter()
            .map(|s| s.0)
            .chain(spaces.iter().map(|s| s.1))
            .collect();
        let doors = doors_at(cx, &ends);
        let mut out = vec![0.0; cx.map.len()];
        let mut via: Vec<usize> = Vec::new();
        for &(i, li) in &support {
            if space(i) {
                // What opens onto a corridor faces it.
                for &(a, j) in &doors {
                    if a == i && !space(j) {
                        out[j] += li;
                    }
                }
            }
            let s = sigma(cx, i) * self.tight;
            for &(_, k, wall) in spaces.iter().filter(|x| x.0 == i) {
                for (j, w) in beyond(cx, i, wall, &cx.map.touching[k], s, &space) {
                    if doors.contains(&(j, k)) {
                        out[j] += li * w;
                        via.push(k);
                    }
                }
            }
        }
        cx.exclude_support(&mut out, landmark);
        let n = out.iter().filter(|&&x| x > 0.0).count();
        let top = cx.label(support[0].0);
        if n == 0 {
            return Err(format!(
                "nothing has a door onto {top} or onto a corridor or open space across from it"
            ));
        }
        via.sort_unstable();
        via.dedup();
        let mut onto: Vec<String> = Vec::new();
        if support.iter().any(|s| space(s.0)) {
            onto.push(top.clone());
        }
        if !via.is_empty() {
            let names: Vec<String> = via.iter().map(|&k| cx.label(k)).collect();
            onto.push(format!("{} across from {top}", names.join(" or ")));
        }
        let note = format!(
            "the {n} areas whose door opens onto {}{}",
            onto.join(" or onto "),
            door_source(cx)
        );
        Spread::noted(out, note)
    }
}
