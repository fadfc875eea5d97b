//! "right outside the kitchen", "just outside the north exit": the area the landmark's door
//! opens onto, outside it; the inverse of "just inside X" (an exit's threshold, eval.rs).
//!
//! For each support area `i`, its door neighbours on its level that are not inside it (on a map
//! without doors, the walls it shares with a corridor), corridors (`corridor_categories`) first:
//! each of the `n` chosen gets `L(i) / n`. For an exit or entrance (`threshold_categories`)
//! the outside is the side away from the building: only neighbours beyond it, against the
//! direction it opens into (facing.rs: its doors onto corridors), or, when its doors disagree,
//! against the direction of the mean centre of its level's other areas. With nothing mapped
//! there, the exit itself is the nearest mapped place, and the trace says so.

use super::facing::facing;
use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

pub(crate) struct Outside;

pub(crate) const RON: Declared = Declared {
    phrases: &["outside"],
    params: &[
        "corridor_categories",
        "threshold_categories",
        "support_cutoff",
        "max_support",
    ],
};

impl Spatial for Outside {
    fn kind(&self) -> StepKind {
        StepKind::Proximity
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let Some(l) = landmarks.first() else {
            return Err("no landmark".into());
        };
        let (map, p) = (cx.map, cx.p);
        let corridor = |k: usize| map.areas[k].is_any_of(&p.corridor_categories);
        let mut w = vec![0.0; map.len()];
        let mut notes = Vec::new();
        for (i, li) in l.support(p.support_cutoff, p.max_support) {
            let inside = map.inside(i);
            let mut next: Vec<usize> = map
                .doors
                .iter()
                .filter(|d| d.cost == 0.0 && (d.a == i || d.b == i))
                .map(|d| if d.a == i { d.b } else { d.a })
                // A map that lists its doors says where they are; otherwise shared walls do.
                .chain(
                    map.touching[i]
                        .iter()
                        .map(|t| t.0)
                        .filter(|&k| map.doors_inferred && corridor(k)),
                )
                .filter(|&k| k != i && map.same_level(i, k) && !inside.contains(&k))
                .collect();
            next.sort_unstable();
            next.dedup();
            let threshold = map.areas[i].is_any_of(&p.threshold_categories);
            if threshold {
                // Outside an exit is away from the side it opens into.
                let c = map.areas[i].centroid;
                let inward = facing(map, p, i).map(|f| f.0).or_else(|| {
                    // Doors to both sides and none onto a corridor: the building is where
                    // the level's other areas are.
                    let others: Vec<_> = (0..map.len())
                        .filter(|&k| k != i && map.same_level(i, k))
                        .map(|k| map.areas[k].centroid.coords)
                        .collect();
                    let mean =
                        others.iter().sum::<nalgebra::Vector2<f64>>() / others.len().max(1) as f64;
                    let v = mean - c.coords;
                    (v.norm() > 1e-9).then(|| v / v.norm())
                });
                next.retain(|&k| inward.is_some_and(|f| (map.areas[k].centroid - c).dot(&f) < 0.0));
            } else if next.iter().any(|&k| corridor(k)) {
                next.retain(|&k| corridor(k));
            }
            if next.is_empty() && threshold {
                w[i] += li;
                if notes.len() < 2 {
                    notes.push(format!(
                        "nothing is mapped outside {}, so the exit itself is the nearest mapped place",
                        cx.label(i)
                    ));
                }
                continue;
            }
            for &k in &next {
                w[k] += li / next.len() as f64;
            }
            if notes.len() < 2 && !next.is_empty() {
                let names: Vec<String> = next.iter().take(3).map(|&k| cx.label(k)).collect();
                notes.push(format!("{} opens onto {}", cx.label(i), names.join(", ")));
            }
        }
        match Belief::from_weights(w) {
            Some(b) => Spread::with(b, format!("frame: landmark; {}", notes.join(", and "))),
            None => Err("the landmark has no door to anything outside it".into()),
        }
    }
}
