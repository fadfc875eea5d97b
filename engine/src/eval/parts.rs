//! A building word for one of the plan's separate parts: "the classroom in the top-left
//! building", "the passage in the southernmost block", on a level drawn as several buildings
//! (map/parts.rs).
//!
//! A head made only of RON `matching.part_heads` words, naming no area, with adjectives that
//! place or size it, on a plan of two parts or more, is one of those parts: each part is ranked
//! as one place (its centroid for a direction, its total floor area for a size), and every area
//! of a part carries the part's weight. On a plan of one part the words keep their reading as a
//! part of the map its adjectives name (eval/words.rs).

use beliefnav_grammar::{Constraint, DirWord, NounPhrase, SizeOrder};

use super::{made_of, Eval, Node};
use crate::spatial::{rank_by, rank_by_ratio};

impl Eval<'_> {
    /// The area weights of the parts `np` picks, and the rule that says so; `None` when `np`
    /// is not a building word, or the plan is one part, or nothing ranks the parts.
    pub(super) fn part_weights(
        &self,
        np: &NounPhrase,
        regions: &[(&Constraint, &DirWord)],
        prior: Option<&Node>,
    ) -> Option<(Vec<f64>, String)> {
        let e = self.e;
        let parts = &e.map.parts;
        let building = made_of(np, &e.rules.file.matching.part_heads);
        let placed = !regions.is_empty() || !np.directions.is_empty() || !np.sizes.is_empty();
        if !building || !placed || parts.members.len() < 2 {
            return None;
        }
        let u = &e.rules.file.updates;
        let mut pw: Vec<f64> = parts
            .members
            .iter()
            .map(|m| match prior {
                Some(p) => m.iter().map(|&j| p.b.w[j]).sum(),
                None => 1.0,
            })
            .collect();
        let (size, centre) = (&parts.size, &parts.centre);
        let mut said = Vec::new();
        for d in regions.iter().map(|r| r.1).chain(&np.directions) {
            let v = e.map.direction(d.angle);
            rank_by(
                &mut pw,
                |p| centre[p].coords.dot(&v),
                u.beta,
                u.candidate_fraction,
                None,
            );
            said.push(format!("{:?}", d.token.text));
        }
        for s in &np.sizes {
            let sign = if s.order == SizeOrder::Larger {
                1.0
            } else {
                -1.0
            };
            rank_by_ratio(
                &mut pw,
                |p| sign * size[p].ln(),
                u.size_beta,
                u.candidate_fraction,
            );
            said.push(format!("{:?}", s.token.text));
        }
        // A part is one of the candidates or not: the areas of the others are out, so that a
        // side of the part named ("on the west side of the far-right block") is its own.
        let best = pw.iter().copied().fold(0.0, f64::max);
        let cut = u.candidate_fraction * best;
        let w = parts
            .of
            .iter()
            .map(|&p| if pw[p] >= cut { pw[p] } else { 0.0 })
            .collect();
        let rule = format!(
            "part_heads[{}] of {} parts",
            said.join(", "),
            parts.members.len()
        );
        Some((w, rule))
    }
}
