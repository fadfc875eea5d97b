//! "the fourth classroom on the north side, counting from the west end": a side named with no
//! landmark, when the head's candidates line one corridor, is that corridor's side, the row that
//! lines it there, by the corridor's own axis (by the arm of it by each room, where it is drawn
//! with arms or widens at an end). On a plan drawn askew the map's north ranks the
//! rooms of both rows together (the north row's west end lies south of the south row's east
//! end); a person reading the plan means the row.
//!
//! Only where the reading is clear: a compass side (not a corner), most candidates have a door
//! onto one corridor, the direction named runs across it (not along it: "the east side" of an
//! east-west corridor is its east part), and rooms line it on both sides. A room lines it by a
//! door or a wall on it. Otherwise the side ranks by the map's direction, as before.

use beliefnav_grammar::{Constraint, DirMode, Relation};

use super::Eval;
use crate::relations::{
    lining,
    pieces::{Axis, BESIDE},
};

/// The share of the candidates that must open onto the one corridor.
const MOST: f64 = 0.5;
/// How far from the corridor's axis (metres) an area's centre must lie to be on a side.
const ON_AXIS: f64 = 0.5;

impl Eval<'_> {
    /// Whether a region names a side: a RON `direction_nouns` word of mode `Auto` ("side",
    /// "wall"), which is a side of a landmark, not a part of it ("the north part", "the east
    /// end") nor a bare direction ("the eastern one").
    pub(super) fn names_a_side(&self, c: &Constraint) -> bool {
        let Relation::Region { end: false, .. } = c.relation else {
            return false;
        };
        let nouns = &self.e.rules.file.vocabulary.direction_nouns;
        nouns
            .iter()
            .filter(|(_, &m)| m == DirMode::Auto)
            .any(|(n, _)| c.rule.contains(&format!("direction_nouns[{n:?}]")))
    }

    /// The weights `w` kept to the row lining the candidates' corridor on the side at `angle`,
    /// and that corridor; `None` when no one corridor is what the candidates line.
    pub(super) fn corridor_side(&self, w: &[f64], angle: f64) -> Option<(Vec<f64>, usize)> {
        // A corner ("in the bottom left") is no side: only the four compass sides are.
        if (angle / 90.0 - (angle / 90.0).round()).abs() > 1e-6 {
            return None;
        }
        let map = &self.e.map;
        let u = &self.e.rules.file.updates;
        let corridors = &u.corridor_categories;
        let top = w.iter().copied().fold(0.0, f64::max);
        let cands: Vec<usize> = (0..w.len())
            .filter(|&j| w[j] > u.support_cutoff * top && !map.areas[j].is_any_of(corridors))
            .collect();
        if cands.len() < 3 {
            return None;
        }
        // The corridors of its own level each candidate has a door onto.
        let opens = |j: usize| {
            let mut ks: Vec<usize> = self
                .e
                .graph
                .door_neighbours(map, j)
                .filter(|&k| map.areas[k].is_any_of(corridors))
                .filter(|&k| map.areas[k].level == map.areas[j].level)
                .collect();
            ks.sort_unstable();
            ks.dedup();
            ks
        };
        let opening: Vec<Vec<usize>> = cands.iter().map(|&j| opens(j)).collect();
        let mut count = vec![0usize; map.len()];
        for &k in opening.iter().flatten() {
            count[k] += 1;
        }
        let k = (0..map.len()).max_by_key(|&k| (count[k], std::cmp::Reverse(k)))?;
        if (count[k] as f64) < MOST * cands.len() as f64 {
            return None;
        }
        let axis = Axis::of(map, &[k])?;
        // A corridor drawn with arms, or widening at an end, is sided by each room's arm of it
        // (lining.rs); a straight one by its own axis, across which the direction must run.
        let straight = axis.straight(map, &[k]);
        let e = map.direction(angle);
        if straight && axis.across().dot(&e).abs() < lining::ACROSS {
            return None;
        }
        let mut row = vec![false; w.len()];
        let mut lined = 0;
        // A room lines the corridor by a door onto it or a wall on it: a room entered through
        // a lobby of its own still stands in the row ("the last classroom before the toilets").
        for (&j, ks) in cands.iter().zip(&opening) {
            if ks.contains(&k) || map.gap_within(j, k, BESIDE).is_some() {
                lined += 1;
                row[j] = lining::side_of(map, k, &axis, straight, j, &e, ON_AXIS)
                    .is_some_and(|s| s > 0.5);
            }
        }
        let on_side = row.iter().filter(|&&r| r).count();
        // A corridor with rooms on one side only has no sides to tell apart.
        if on_side == 0 || on_side == lined {
            return None;
        }
        // What does not line it there keeps the share a corridor's side leaves (lining.rs).
        let kept = (0..w.len())
            .map(|j| w[j] * if row[j] { 1.0 } else { lining::LINING_FLOOR })
            .collect();
        Some((kept, k))
    }
}
