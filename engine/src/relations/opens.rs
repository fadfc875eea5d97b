//! "the room that opens onto the main corridor", "the lobby the main entrance opens into" (RON
//! `adjacency`: `Opens`): the areas that share a door with an area of X's support,
//! `b(j) = sum_{i in S(L)} L(i) [door(i, j)]`, then `b(j) *= 1 - L(j) / max L` (X's own areas are
//! not what opens onto X). Doors are the map's (GeoJSON `doors`, IMDF openings, OSM doors), or,
//! for a map that lists none, every shared wall of at least `map.adjacency_min_shared`; links
//! between levels do not count.

use std::collections::HashSet;

use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["adjacency"],
    params: &["support_cutoff", "max_support"],
};

pub(crate) struct Opens;

/// The doors (same level, as ordered pairs both ways) with an end in `ends`.
pub(super) fn doors_at(cx: &Context, ends: &HashSet<usize>) -> HashSet<(usize, usize)> {
    cx.map
        .doors
        .iter()
        .filter(|d| (ends.contains(&d.a) || ends.contains(&d.b)) && cx.map.same_level(d.a, d.b))
        .flat_map(|d| [(d.a, d.b), (d.b, d.a)])
        .collect()
}

/// How the trace says where the doors came from.
pub(super) fn door_source(cx: &Context) -> &'static str {
    if cx.map.doors_inferred {
        " (the map lists no doors: every shared wall stands for one)"
    } else {
        ""
    }
}

impl Spatial for Opens {
    fn kind(&self) -> StepKind {
        StepKind::OpensOnto
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let support = cx.support(landmark);
        let ends: HashSet<usize> = support.iter().map(|s| s.0).collect();
        let doors = doors_at(cx, &ends);
        let mut out = vec![0.0; cx.map.len()];
        for &(a, b) in &doors {
            if let Some(&(_, li)) = support.iter().find(|s| s.0 == a) {
                out[b] += li;
            }
        }
        cx.exclude_support(&mut out, landmark);
        let n = out.iter().filter(|&&x| x > 0.0).count();
        let note = format!(
            "the {n} areas that share a door with {}{}",
            cx.label(support[0].0),
            door_source(cx)
        );
        Spread::noted(out, note)
    }
}
