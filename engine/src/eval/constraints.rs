//! A description's constraints: sorted by when they apply (before the head, with it, after
//! it, or handed back to the enclosing head), then grounded one scope each, last written first.

use beliefnav_grammar::{Constraint, Description, DirWord, NounPhrase, Relation, Span, Unknown};

use super::{contents, Eval, Node, Scope, StepInfo};
use crate::belief::Belief;
use crate::relations;
use crate::result::*;

impl Eval<'_> {
    /// Sorts a description's constraints by when they apply: regions go to the head's precise
    /// update, selectors after it, the rest first; what floats to the enclosing head is set
    /// apart, and relations with no rule or no count to order are reported.
    pub(super) fn sort_constraints<'d>(&mut self, d: &'d Description, nested: bool) -> Sorted<'d> {
        // "the third room on the north side of the hallway from the west exit": a count from a
        // reference after a landmark with no ordinal of its own counts the enclosing head's.
        let counts_for_head = nested && self.scope.rank.is_some() && d.head.ordinal.is_none();
        let float = nested && self.hands_back(d);
        let mut sorted = Sorted::default();
        // Written order, with the relations a contents clause's words carried spliced in after
        // it ("the room for classes on the north side of the passage": the side is the room's).
        let mut todo: std::collections::VecDeque<&'d Constraint> = d.constraints.iter().collect();
        while let Some(c) = todo.pop_front() {
            match &c.relation {
                // "from the west wing on the north side": the wing is unique, so its side
                // belongs to the head.
                Relation::Region { .. } if float => sorted.floated.push(c),
                Relation::Region { direction, .. } => {
                    self.dummies(&c.dummies, "dummies");
                    sorted.regions.push((c, direction));
                }
                Relation::Unknown { .. } => {
                    let (clause, carried) = self.e.split_clause(c);
                    sorted.clauses.extend(self.clause_or_unknown(&clause));
                    for (i, r) in carried.into_iter().enumerate() {
                        todo.insert(i, r);
                    }
                }
                // "as you go east" orders the head's count (`counting_end`); alone it says
                // nothing about where the place is.
                Relation::Travel { .. } => self.travel(c, d, nested),
                // Grounded before the rest of the phrase (`origin`).
                Relation::Origin { .. } => self.dummies(&c.dummies, "dummies"),
                Relation::Order { .. } if counts_for_head => sorted.floated.push(c),
                Relation::Exclusion { .. }
                | Relation::Superlative { .. }
                | Relation::Order { .. } => sorted.post.push(c),
                _ if float => {
                    debug_assert!(handed_back(c), "`handed_back` lists what floats here");
                    sorted.floated.push(c)
                }
                _ => sorted.pending.push((c, false)),
            }
        }
        // A landmark that is only a region ("the east end") has no sides of its own: a second
        // region after it ("from the east end on the north side") belongs to the head.
        if nested && d.head.is_empty() && sorted.regions.len() > 1 {
            let rest: Vec<(&Constraint, &DirWord)> = sorted.regions.drain(1..).collect();
            sorted.floated.extend(rest.into_iter().map(|r| r.0));
        }
        sorted
    }

    /// A relation the rules have no update for: reported, and it changes nothing.
    pub(super) fn unknown_relation(&mut self, c: &Constraint) {
        self.dummies(&c.dummies, "dummies");
        let reason = match c.relation {
            Relation::Unknown {
                why: Unknown::NoPlace,
                ..
            } => format!("`{}` with no place: say what it is", c.phrase.text),
            _ => format!("no rule for the relation `{}`", c.phrase.text),
        };
        self.ignore(c.span, reason.clone());
        let chain = self.chain_step(StepKind::Ignored, c.span, c.rule.clone());
        let info = StepInfo::note(Some(format!("{reason}: this part changed nothing")));
        self.push(chain, vec![], None, info);
    }

    /// "as you go east": it orders a count, and is reported when there is none to order.
    pub(super) fn travel(&mut self, c: &Constraint, d: &Description, nested: bool) {
        self.dummies(&c.dummies, "dummies");
        // Written after a landmark ("the last office on the south corridor going east"), it
        // orders the enclosing head's count.
        let heads_count = nested && self.scope.rank.is_some();
        // "..., counting east from the admin office": it orders the count from the reference.
        let orders = d
            .constraints
            .iter()
            .any(|k| matches!(k.relation, Relation::Order { .. }));
        if d.head.ordinal.is_none() && !heads_count && !orders {
            let reason = format!(
                "`{}` orders a count, and there is none (\"the second room {}\")",
                self.text(c.span),
                self.text(c.span)
            );
            self.ignore(c.span, reason.clone());
            let chain = self.chain_step(StepKind::Ignored, c.span, c.rule.clone());
            let info = StepInfo::note(Some(format!("{reason}: ignored")));
            self.push(chain, vec![], None, info);
        }
    }

    /// "the second office east of X": the ordinal counts, along the direction, only areas that
    /// match the head; `None` when the head has no ordinal or it counts from a reference.
    pub(super) fn head_ordinal(
        &mut self,
        d: &Description,
        counts_from_reference: bool,
    ) -> Option<(usize, Vec<bool>)> {
        match &d.head.ordinal {
            Some((_, n)) if *n > 0 && !counts_from_reference => {
                let kind = NounPhrase {
                    ordinal: None,
                    ..d.head.clone()
                };
                self.precise(&kind, &[], None, false).map(|like| {
                    let top = like.b.max();
                    (
                        *n as usize,
                        like.b
                            .w
                            .iter()
                            .map(|&x| x >= 0.5 * top)
                            .collect::<Vec<bool>>(),
                    )
                })
            }
            _ => None,
        }
    }

    /// Grounds the pending constraints into `factors`, last written first; constraints a
    /// unique landmark hands back join them. Returns the beliefs of those with a hard edge, and
    /// whether a counted relation used the head's ordinal.
    pub(super) fn apply_constraints<'d>(
        &mut self,
        d: &'d Description,
        sorted: &mut Sorted<'d>,
        ordinal: Option<(usize, Vec<bool>)>,
        factors: &mut Vec<Node>,
    ) -> (Vec<(Belief, Span, bool)>, bool) {
        // Constraints with a hard edge (a side of a landmark, the far side of a corridor): one
        // can exclude every area the head names, and that is reported (see `contradictions`).
        // "between" and "at the end of" are left out: their bands are narrower than people
        // mean (the lobby "between" two rooms at its ends; the entrance "at the end" of a hall).
        let mut hard: Vec<(Belief, Span, bool)> = Vec::new();
        let mut used = false;
        let early = match ordinal {
            Some(_) => self.float_early(sorted),
            None => Vec::new(),
        };
        if ordinal.is_some() && sorted.pending.len() > 1 {
            // A step the ordinal may count along goes after the others (the stack pops from the
            // end), so it counts within what they leave.
            let (counted, rest): (Vec<_>, Vec<_>) = sorted
                .pending
                .drain(..)
                .partition(|(c, _)| relations::may_count(c));
            sorted.pending = counted.into_iter().chain(rest).collect();
        }
        while let Some((c, moved)) = sorted.pending.pop() {
            if let Relation::Region { direction, .. } = &c.relation {
                sorted.regions.push((c, direction));
                continue;
            }
            if matches!(c.relation, Relation::Order { .. }) {
                sorted.post.push(c);
                continue;
            }
            self.dummies(&c.dummies, "dummies");
            // A scope per constraint: a landmark with constraints of its own enters its own
            // while it is grounded, and the relation reads this head's after that.
            let mut own = ordinal.clone().filter(|_| !moved);
            if let Some((_, like)) = own.as_mut().filter(|_| relations::may_count(c)) {
                within_factors(like, factors, self.e.rules.file.updates.candidate_fraction);
            }
            let scope = Scope {
                ordinal: own,
                rank: d.head.ordinal.as_ref().map(|o| o.1),
                used: false,
            };
            let ((node, up), after) = self.scoped(scope, |ev| ev.relation(c));
            used |= after.used;
            if moved {
                self.rec
                    .note_last("attached to this head: the landmark before it was already unique");
            }
            if let Some(n) = &node {
                // A level is as hard an edge as a side: "the toilets on level 1" with every
                // toilet on level 0 must not answer with one of those.
                if matches!(
                    c.relation,
                    Relation::Directional { .. } | Relation::Across { .. } | Relation::Level { .. }
                ) {
                    let level = matches!(c.relation, Relation::Level { .. });
                    hard.push((n.b.clone(), c.span, level));
                }
            }
            factors.extend(node);
            let up = up
                .into_iter()
                .filter(|c| !early.iter().any(|e| std::ptr::eq(*e, *c)));
            sorted.pending.extend(up.map(|c| (c, true)));
        }
        (hard, used)
    }

    /// "the fourth room west of stairs TR03 along the top corridor": the stairs are unique, so
    /// "along the top corridor" is handed back to the head, but only once the stairs are
    /// grounded, after the count west of them ran on both sides of every corridor. Constraints
    /// a landmark of a counted relation will hand back are pending before it instead, so the
    /// count runs within them; they are returned, to be dropped when they float up again.
    pub(super) fn float_early<'d>(&mut self, sorted: &mut Sorted<'d>) -> Vec<&'d Constraint> {
        let counted: Vec<&'d Constraint> = sorted
            .pending
            .iter()
            .map(|(c, _)| *c)
            .filter(|c| relations::may_count(c))
            .collect();
        let mut early = Vec::new();
        for c in counted {
            for l in c.relation.landmarks() {
                if self.hands_back(l) {
                    early.extend(l.constraints.iter().filter(|lc| handed_back(lc)));
                }
            }
        }
        sorted.pending.extend(early.iter().map(|c| (*c, true)));
        early
    }

    /// Whether a head alone already picks one area with confidence.
    /// Whether a landmark hands its constraints back to the enclosing head: its head is unique
    /// on its own ("south of the main hallway between A and B": the hallway needs no help).
    pub(super) fn hands_back(&mut self, d: &Description) -> bool {
        !d.head.is_empty() && !d.constraints.is_empty() && self.unique(&d.head)
    }

    /// Whether a landmark's words pick one area. Its size and direction words that name no
    /// area only rank ("the big open hall between A and B": "big" makes no hall unique, and the
    /// between is the hall's); those that name one ("the main hallway", "the west wing") count.
    pub(super) fn unique(&mut self, np: &NounPhrase) -> bool {
        let threshold = self.e.rules.file.result.unique_landmark;
        let names = |t: &beliefnav_grammar::Token| {
            crate::text::words(&t.text)
                .iter()
                .all(|w| self.e.index.get(w).is_some())
        };
        let mut said = np.clone();
        said.sizes.retain(|s| names(&s.token));
        said.directions.retain(|d| names(&d.token));
        self.precise(&said, &[], None, false)
            .is_some_and(|n| n.b.max() >= threshold)
    }
}

/// A description's constraints, sorted by when they apply ([`Eval::sort_constraints`]).
#[derive(Default)]
pub(super) struct Sorted<'d> {
    /// Regions ("on the north side"): read by the head's precise update.
    pub(super) regions: Vec<(&'d Constraint, &'d DirWord)>,
    /// Constraints handed back to the enclosing head.
    pub(super) floated: Vec<&'d Constraint>,
    /// Constraints applied before the head, with whether a landmark handed them back.
    pub(super) pending: Vec<(&'d Constraint, bool)>,
    /// Selectors: pick among what the head and its constraints leave, applied after them.
    pub(super) post: Vec<&'d Constraint>,
    /// Contents clauses ("the room with the printer"): read by the head's precise update.
    pub(super) clauses: Vec<contents::Clause>,
}

/// Whether one of the description's own constraints (not its landmarks') is of a kind.
pub(super) fn has_own(d: &Description, kind: fn(&Relation) -> bool) -> bool {
    d.constraints.iter().any(|c| kind(&c.relation))
}

/// Whether the destination or an apposition excludes a place ("not the one by lassen").
pub(super) fn excludes(d: &Description) -> bool {
    has_own(d, |r| matches!(r, Relation::Exclusion { .. })) || d.appositions.iter().any(excludes)
}

/// Whether a description counts from a reference anywhere ("from X", "counting from X").
pub(super) fn has_order(d: &Description) -> bool {
    let own = |d: &Description| has_own(d, |r| matches!(r, Relation::Order { .. }));
    // A count after a landmark with no ordinal counts the head's (see `counts_for_head`).
    let floated = |d: &Description| {
        d.head.ordinal.is_some()
            && d.constraints.iter().any(|c| {
                spatial_landmarks(&c.relation)
                    .into_iter()
                    .any(|l| l.head.ordinal.is_none() && own(l))
            })
    };
    own(d) || floated(d) || d.appositions.iter().any(has_order)
}

/// The "coming from X" constraints of a description, its landmarks' and its appositions'.
pub(super) fn origins(d: &Description) -> Vec<&Constraint> {
    let mut out = Vec::new();
    for c in &d.constraints {
        if matches!(c.relation, Relation::Origin { .. }) {
            out.push(c);
        }
        for l in c.relation.landmarks() {
            out.extend(origins(l));
        }
    }
    out.extend(d.appositions.iter().flat_map(origins));
    out
}

/// The landmarks of a spatial relation (those a count from a reference can follow).
pub(super) fn spatial_landmarks(r: &Relation) -> Vec<&Description> {
    match r {
        Relation::Proximity { landmark, .. }
        | Relation::Directional { landmark, .. }
        | Relation::Across { landmark, .. }
        | Relation::Containment { landmark }
        | Relation::End { landmark, .. }
        | Relation::Before { landmark } => vec![landmark],
        Relation::Between { first, second } => {
            std::iter::once(&**first).chain(second.as_deref()).collect()
        }
        _ => vec![],
    }
}

/// The constraints a landmark that [`Eval::hands_back`] gives to the enclosing head to be
/// grounded there as relations of its own (the last arm of `sort_constraints`); a region or an
/// order that floats joins the head's regions or count instead, and the rest stay where written.
pub(super) fn handed_back(c: &Constraint) -> bool {
    !matches!(
        c.relation,
        Relation::Region { .. }
            | Relation::Unknown { .. }
            | Relation::Travel { .. }
            | Relation::Origin { .. }
            | Relation::Order { .. }
            | Relation::Exclusion { .. }
            | Relation::Superlative { .. }
    )
}

/// An apposition with no head of its own that only excludes ("..., not counting the stairs",
/// "..., except the lab").
pub(super) fn only_excludes(a: &Description) -> bool {
    a.head.is_empty()
        && a.appositions.is_empty()
        && !a.constraints.is_empty()
        && a.constraints
            .iter()
            .all(|c| matches!(c.relation, Relation::Exclusion { .. }))
}

/// Keeps to the areas the factors grounded so far leave (their product within `fraction` of its
/// best): "the second room above TR02 on the west side of F05" counts the west side's row only.
/// Unchanged when no factor is grounded yet or the product leaves nothing like the head.
pub(super) fn within_factors(like: &mut [bool], factors: &[Node], fraction: f64) {
    if factors.is_empty() {
        return;
    }
    let mut w = vec![1.0; like.len()];
    for f in factors {
        for (x, y) in w.iter_mut().zip(&f.b.w) {
            *x *= y;
        }
    }
    let top = w.iter().copied().fold(0.0, f64::max);
    if top <= 0.0 {
        return;
    }
    let kept: Vec<bool> = like
        .iter()
        .zip(&w)
        .map(|(&l, &x)| l && x >= fraction * top)
        .collect();
    if kept.iter().any(|&k| k) {
        like.copy_from_slice(&kept);
    }
}
