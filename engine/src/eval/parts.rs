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
use crate::map::geometry::P2;
use crate::spatial::{rank_by, rank_by_ratio};

/// One of a plan's wholes (a separate part, a wing) that a head names: the area weights it
/// gives, the rule and note the trace shows, and, for a wing, the direction it runs in.
pub(super) struct Whole {
    pub w: Vec<f64>,
    pub rule: String,
    pub note: String,
    /// The wing's direction (a unit vector); `None` for a separate part.
    pub axis: Option<[f64; 2]>,
}

impl Eval<'_> {
    /// The area weights of the parts `np` picks, and the rule that says so; `None` when `np`
    /// is not a building word, or the plan is one part, or nothing ranks the parts.
    pub(super) fn part_weights(
        &self,
        np: &NounPhrase,
        regions: &[(&Constraint, &DirWord)],
        prior: Option<&Node>,
    ) -> Option<Whole> {
        let e = self.e;
        let parts = &e.map.parts;
        let building = made_of(np, &e.rules.file.matching.part_heads);
        if !building || !placed(np, regions) || parts.members.len() < 2 {
            return None;
        }
        let keep = e.rules.file.updates.candidate_fraction;
        let (pw, said) = self.rank_wholes(
            np,
            regions,
            prior,
            (&parts.members, &parts.size, &parts.centre),
            keep,
        );
        let n = parts.members.len();
        Some(Whole {
            w: parts.of.iter().map(|&p| pw[p]).collect(),
            rule: format!("part_heads[{}] of {n} parts", said.join(", ")),
            note: format!(
                "read as one of the plan's {n} separate parts (areas no gap divides), each ranked as a whole"
            ),
            axis: None,
        })
    }

    /// Like [`Eval::part_weights`] for a wing of a building ("the west wing", "the north end
    /// of the east wing"): a head of RON `matching.wing_heads` words naming no area, placed by
    /// its adjectives, is one of the wings the floor's shape gives (map/wings.rs), ranked as a
    /// whole.
    pub(super) fn wing_weights(
        &self,
        np: &NounPhrase,
        regions: &[(&Constraint, &DirWord)],
        prior: Option<&Node>,
    ) -> Option<Whole> {
        let e = self.e;
        if !made_of(np, &e.rules.file.matching.wing_heads) || !placed(np, regions) {
            return None;
        }
        let wings = e.map.wings();
        if wings.members.len() < 2 {
            return None;
        }
        let (ww, said) = self.rank_wholes(
            np,
            regions,
            prior,
            (&wings.members, &wings.size, &wings.centre),
            WING_KEEP,
        );
        // The wing that ranks first lends its direction to the sides of the reading.
        let top = (0..ww.len()).max_by(|&a, &b| ww[a].total_cmp(&ww[b]).then(b.cmp(&a)));
        let axis = top.map(|k| {
            let t = wings.axis[k].to_radians();
            [t.cos(), t.sin()]
        });
        let n = wings.members.len();
        Some(Whole {
            w: wings.of.iter().map(|o| o.map_or(0.0, |k| ww[k])).collect(),
            rule: format!("wing_heads[{}] of {n} wings", said.join(", ")),
            note: format!(
                "read as one of the building's {n} wings (its straight arms, from the floor's shape), each ranked as a whole"
            ),
            axis,
        })
    }

    /// Each whole (a part, a wing) ranked as one place by the adjectives and regions of `np`:
    /// its centre for a direction, its floor area for a size (the wholes given as their areas,
    /// sizes and centres); then only those within `keep` of the best keep their weight. Also
    /// what ranked them, for the rule.
    fn rank_wholes(
        &self,
        np: &NounPhrase,
        regions: &[(&Constraint, &DirWord)],
        prior: Option<&Node>,
        (members, size, centre): (&[Vec<usize>], &[f64], &[P2]),
        keep: f64,
    ) -> (Vec<f64>, Vec<String>) {
        let e = self.e;
        let u = &e.rules.file.updates;
        let mut pw: Vec<f64> = members
            .iter()
            .map(|m| match prior {
                Some(p) => m.iter().map(|&j| p.b.w[j]).sum(),
                None => 1.0,
            })
            .collect();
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
            // A part of the map is sized by its floor area, short or small alike.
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
        // A whole is one of the candidates or not: the areas of the others are out, so that a
        // side of the one named ("on the west side of the far-right block") is its own.
        let best = pw.iter().copied().fold(0.0, f64::max);
        let cut = keep * best;
        for x in &mut pw {
            if *x < cut {
                *x = 0.0;
            }
        }
        (pw, said)
    }
}

/// The wings kept for "the west wing": those nearly as far west as the farthest (half its
/// weight). A building has few wings and a person names the one at that end; the central
/// block half-way along is not a reading of it, though buildings of a campus may be.
const WING_KEEP: f64 = 0.5;

/// Whether `np` has an adjective or region that places or sizes what it names.
fn placed(np: &NounPhrase, regions: &[(&Constraint, &DirWord)]) -> bool {
    !regions.is_empty() || !np.directions.is_empty() || !np.sizes.is_empty()
}
