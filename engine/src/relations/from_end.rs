//! "the third room from the east end of the top row", "the second office from the west end of
//! the corridor": an ordinal counted within a place from one of its ends. The place's members
//! are the areas like the head that it holds: the rows lining it when it is a corridor, the
//! areas inside it when it contains others, else the areas its own belief names (a group such
//! as "the top row"). They are counted in rows ([`super::order`]: areas that stand one behind
//! another across the count), from the end the phrase names; one row's n-th is the answer,
//! several rows' are equally likely and the answer asks which. Read as a side of the place
//! instead, "from the east end of" kept the few areas at that end, and the count then ran
//! within them.

use super::order::{count_in_rows, rows};
use super::{Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

pub(crate) struct FromEnd {
    /// The end the count starts from, in compass degrees (north 90).
    pub angle: f64,
    /// The head's ordinal (negative: from the far end).
    pub n: i64,
    /// The areas like the head: only these are counted.
    pub like: Vec<bool>,
}

impl Spatial for FromEnd {
    fn kind(&self) -> StepKind {
        StepKind::Order
    }

    fn declared(&self) -> Declared {
        Declared {
            phrases: &["direction_prefixes", "direction_nouns", "ordinals"],
            params: &[
                "candidate_fraction",
                "uncounted_categories",
                "corridor_categories",
            ],
        }
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let members = self.members(cx, landmark);
        if members.is_empty() {
            return Err("the place holds no area like the one counted".into());
        }
        let e = cx.map.direction(self.angle);
        let far = |j: usize| -cx.map.areas[j].centroid.coords.dot(&e);
        let first = members
            .iter()
            .map(|&j| far(j))
            .fold(f64::INFINITY, f64::min);
        let line: Vec<(f64, usize)> = members.iter().map(|&j| (far(j) - first, j)).collect();
        let mut w = vec![0.0; cx.map.len()];
        for &j in &members {
            w[j] = 1.0;
        }
        let within = Belief::from_weights(w).ok_or("no area left to count")?;
        let (b, note) = count_in_rows(cx, &within, rows(cx, line, &e), self.n, "that end")?;
        Spread::with(b, format!("within the place, {note}"))
    }
}

impl FromEnd {
    /// The areas like the head that the place holds, counted ones only (a corridor or an exit is
    /// passed over unless it is the head's kind).
    fn members(&self, cx: &Context, landmark: &Belief) -> Vec<usize> {
        let support = cx.support(landmark);
        let mut held = vec![false; cx.map.len()];
        match support.first() {
            Some(&(i, _)) if cx.is_corridor(i) => {
                for &(k, _) in support.iter().filter(|s| cx.is_corridor(s.0)) {
                    for &(j, _, _) in &cx.map.touching[k] {
                        held[j] = true;
                    }
                }
            }
            Some(&(i, _)) if !cx.map.inside(i).is_empty() => {
                for &(k, _) in &support {
                    for j in cx.map.inside(k) {
                        held[j] = true;
                    }
                }
            }
            _ => {
                for j in cx.candidates(landmark) {
                    held[j] = true;
                }
            }
        }
        let like: Vec<usize> = (0..cx.map.len())
            .filter(|&j| held[j] && self.like[j])
            .collect();
        let counted: Vec<usize> = like.iter().copied().filter(|&j| !cx.uncounted(j)).collect();
        if counted.is_empty() {
            like
        } else {
            counted
        }
    }
}
