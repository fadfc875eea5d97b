//! "the office that backs onto the kitchen" (RON `adjacency`: `Backs`): the areas that share a
//! wall of at least `backs_min_wall` metres with an area of X's support but no door,
//! `b(j) = sum_{i in S(L)} L(i) [wall(i, j) >= backs_min_wall] [no door(i, j)]`, then
//! `b(j) *= 1 - L(j) / max L`. On a map that lists no doors every shared wall is taken for a
//! door, so nothing backs onto anything: the relation says so and is ignored.

use std::collections::HashSet;

use super::opens::doors_at;
use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["adjacency"],
    params: &["backs_min_wall", "support_cutoff", "max_support"],
};

pub(crate) struct Backs;

impl Spatial for Backs {
    fn kind(&self) -> StepKind {
        StepKind::BacksOnto
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let support = cx.support(landmark);
        let top = cx.label(support[0].0);
        if cx.map.doors_inferred {
            return Err(format!(
                "this map lists no doors, so every shared wall is taken for one: nothing \
                 backs onto {top} without a door"
            ));
        }
        let ends: HashSet<usize> = support.iter().map(|s| s.0).collect();
        let doors = doors_at(cx, &ends);
        let mut out = vec![0.0; cx.map.len()];
        for &(i, li) in &support {
            for &(j, len, _) in &cx.map.touching[i] {
                if len + crate::map::TIE_METRES >= cx.p.backs_min_wall && !doors.contains(&(i, j)) {
                    out[j] += li;
                }
            }
        }
        cx.exclude_support(&mut out, landmark);
        let n = out.iter().filter(|&&x| x > 0.0).count();
        let note = format!(
            "the {n} areas that share at least {} m of wall with {top} but no door",
            cx.p.backs_min_wall
        );
        Spread::noted(out, note)
    }
}
