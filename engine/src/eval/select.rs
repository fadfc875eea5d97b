//! Selectors: what picks among the candidates a head and its constraints leave (an ordinal
//! counted along a line or from a reference, a superlative, an exclusion).

use beliefnav_grammar::{Constraint, Description, DirWord, NounPhrase, Relation};

use super::{Eval, Node, StepInfo};
use crate::belief::Belief;
use crate::relations::{self, Spatial};
use crate::result::*;

impl Eval<'_> {
    /// "nearest the kitchen" with nothing to rank: a proximity update around the landmark.
    pub(super) fn nearest_place(&mut self, c: &Constraint, landmark: &Description) -> Option<Node> {
        let l = self.description(landmark, None, true).0?;
        let spread = c.tight;
        let b = relations::Proximity { spread }
            .apply(&self.cx(), &[&l.b])
            .ok()?
            .b;
        let chain = self.chain_step(StepKind::Proximity, c.phrase.span, c.rule.clone());
        let info = StepInfo::note(Some(
            "nothing to rank: the place nearest the landmark".into(),
        ));
        let step = self.push(chain, vec![l.step], Some(&b), info);
        Some(Node { b, step })
    }

    /// Constraints a selector's landmark handed back, applied to the candidates: regions rank
    /// them, other relations multiply in.
    pub(super) fn attach(&mut self, n: Node, up: &[&Constraint]) -> Node {
        let regions: Vec<(&Constraint, &DirWord)> = up
            .iter()
            .filter_map(|c| match &c.relation {
                Relation::Region { direction, .. } => Some((*c, direction)),
                _ => None,
            })
            .collect();
        let mut n = n;
        for c in up
            .iter()
            .filter(|c| !matches!(c.relation, Relation::Region { .. }))
        {
            if let (Some(f), _) = self.relation(c) {
                let eps = self.e.rules.file.updates.epsilon;
                if let Some(b) = Belief::product(&[n.b.clone(), f.b.clone()], eps) {
                    let chain =
                        self.chain_step(StepKind::Combine, c.span, "product of constraints".into());
                    let info = StepInfo::note(None);
                    let step = self.push(chain, vec![n.step, f.step], Some(&b), info);
                    n = Node { b, step };
                }
            }
        }
        if regions.is_empty() {
            return n;
        }
        let empty = NounPhrase::default();
        let keep = n.clone();
        self.precise(&empty, &regions, Some(n), true)
            .unwrap_or(keep)
    }

    /// Superlatives, order, exclusion and group picks, on what the head and its constraints
    /// leave in play.
    pub(super) fn selectors(
        &mut self,
        d: &Description,
        post: &[&Constraint],
        mut node: Option<Node>,
        ordinal_used: bool,
        counts_from_reference: bool,
    ) -> Option<Node> {
        // "the inner of the two stairs": depth adjectives rank the head's candidates first. On
        // a side with no head word ("the outer (west) side of the corridor") they say which
        // side it is, which the side's own direction already does: nothing to rank.
        let names_a_side = d.head.words.is_empty()
            && d.constraints.iter().any(|c| {
                matches!(
                    c.relation,
                    Relation::Directional {
                        mode: beliefnav_grammar::DirMode::Auto,
                        end: false,
                        count: None,
                        ..
                    }
                )
            });
        for (tok, order) in &d.head.depths {
            if names_a_side {
                self.rec.dummy(
                    tok.span,
                    format!("depths[{:?}] (of the side named)", tok.text),
                );
                continue;
            }
            if let Some(n) = node.clone() {
                let sel = relations::Depth { order: *order };
                let rule = format!("depths[{:?}]", tok.text);
                node = Some(self.select(&sel, StepKind::Superlative, tok.span, rule, n, None));
            }
        }
        // "the third room from the east end, not counting the stairs": what is excluded is
        // out of the candidates before any of them is counted or ranked.
        let (excluded, picks): (Vec<&Constraint>, Vec<&Constraint>) = post
            .iter()
            .partition(|c| matches!(c.relation, Relation::Exclusion { .. }));
        for c in excluded.into_iter().chain(picks) {
            self.dummies(&c.dummies, "dummies");
            let Some(n) = node.clone() else {
                // "closest to the kitchen" with no head: the place next to it (Eq. 12).
                if let Relation::Superlative {
                    extreme: beliefnav_grammar::Extreme::Nearest,
                    landmark,
                } = &c.relation
                {
                    node = self.nearest_place(c, landmark);
                    continue;
                }
                let reason = "nothing to pick from: the rest of the phrase matched nothing";
                self.ignore(c.span, reason.into());
                continue;
            };
            node = Some(match &c.relation {
                Relation::Superlative { extreme, landmark } => {
                    let (l, up) = self.description(landmark, None, true);
                    let n = self.attach(n, &up);
                    let sel = relations::Superlative(*extreme);
                    self.select(&sel, StepKind::Superlative, c.span, c.rule.clone(), n, l)
                }
                Relation::Order { landmark } => self.order(d, c, landmark, n),
                Relation::Exclusion { landmark } => {
                    // A place named by its own words ("not the west wing") is found on the whole
                    // map; one described only relative to the candidates ("not the big one",
                    // "not the one by the kitchen") among the candidates.
                    let within = landmark.head.words.is_empty().then(|| n.clone());
                    let l = self.description(landmark, within, true).0;
                    let l = l.filter(|l| l.b.informative);
                    self.select(
                        &relations::Exclusion,
                        StepKind::Exclusion,
                        c.span,
                        c.rule.clone(),
                        n,
                        l,
                    )
                }
                _ => n,
            });
        }
        if let (Some(tok), Some(n)) = (&d.head.other, node.clone()) {
            node = Some(self.other(tok, n));
        }
        if let (Some((tok, k)), Some(n)) = (&d.head.ordinal, node.clone()) {
            if !ordinal_used && !counts_from_reference {
                let sel = relations::Group {
                    n: *k,
                    end: self.counting_end(d),
                };
                let rule = format!("ordinals[{:?}]", tok.text);
                node = Some(self.select(&sel, StepKind::Group, tok.span, rule, n, None));
            }
        }
        node
    }

    /// "the third room from the west exit", "counting from the east end on the south side of
    /// F10": the head's ordinal (1 when it has none) counted from the reference, or from the
    /// candidates' own end when the reference is only a direction ([`bare_end`]).
    pub(super) fn order(
        &mut self,
        d: &Description,
        c: &Constraint,
        landmark: &Description,
        n: Node,
    ) -> Node {
        let k = d
            .head
            .ordinal
            .as_ref()
            .map(|o| o.1)
            .or(self.dest.ordinal)
            .unwrap_or(1);
        if let Some((angle, rest)) = bare_end(landmark) {
            // "from the east end on the south side of F10": the sides and places written after
            // the end describe the row counted, so they restrict the head.
            let n = if rest.is_empty() {
                n
            } else {
                let clause = Description {
                    span: landmark.span,
                    head: NounPhrase::default(),
                    constraints: rest.to_vec(),
                    appositions: vec![],
                };
                self.description(&clause, Some(n.clone()), false)
                    .0
                    .unwrap_or(n)
            };
            let sel = relations::Order {
                n: k,
                side: true,
                end: Some(angle),
                travel: None,
                way: None,
            };
            return self.select(&sel, StepKind::Order, c.span, c.rule.clone(), n, None);
        }
        let (l, up) = self.description(landmark, None, true);
        let n = self.attach(n, &up);
        // "from the west": a side, not a place; its first areas are counted.
        let side = landmark.head.words.is_empty()
            && landmark.constraints.is_empty()
            && !landmark.head.directions.is_empty();
        let sel = relations::Order {
            n: k,
            side,
            end: None,
            // "counting east from the admin office": only what lies beyond it that way.
            travel: super::context::travel_in(d),
            way: self.count_direction(&d.head),
        };
        let node = self.select(&sel, StepKind::Order, c.span, c.rule.clone(), n, l);
        // The way said only chooses between the two ways a count from mid-row runs; anywhere
        // else it is reported, not silently dropped.
        if let (Some(_), Some(tok)) = (sel.way, d.head.words.last()) {
            let note = self.rec.trace.last().and_then(|t| t.note.as_deref());
            if !note.is_some_and(|n| n.contains(relations::order::WAY_NOTE)) {
                let reason = "the count runs one way only from here: the way said chose nothing";
                self.ignore(tok.span, reason.into());
            }
        }
        node
    }

    /// The way a counted head's last word says the count goes (RON `count_directions`: "the
    /// second office down from Elbe" counts south along the row).
    fn count_direction(&self, h: &NounPhrase) -> Option<f64> {
        h.ordinal.as_ref()?;
        self.e
            .count_way(&crate::text::normalize_word(&h.words.last()?.text))
    }
}

/// A reference that is only a direction ("from the east", "from the north end", "counting
/// from the west end on the south side of the corridor"): an end of the candidates' own line.
/// Returns its direction and the constraints written after it, which describe the line.
pub(super) fn bare_end(landmark: &Description) -> Option<(f64, &[Constraint])> {
    let h = &landmark.head;
    if !h.words.is_empty() || h.ordinal.is_some() || !landmark.appositions.is_empty() {
        return None;
    }
    match (h.directions.as_slice(), landmark.constraints.split_first()) {
        ([one], _) => Some((one.angle, &landmark.constraints[..])),
        (
            [],
            Some((
                Constraint {
                    relation: Relation::Region { direction, .. },
                    ..
                },
                rest,
            )),
        ) => Some((direction.angle, rest)),
        _ => None,
    }
}
