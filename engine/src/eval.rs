//! Evaluation: walks the parsed description bottom-up (landmarks first), applies one update per
//! modifier, and records the chain and the trace an auditor follows.
//!
//! Per description: each constraint's landmark is grounded from the uniform prior b0 and turned
//! into a belief by its relation; several constraints multiply (with a floor); the head's
//! precise update then picks areas whose words match, within that prior (paper Eq. 7), ranked
//! by direction and size adjectives (Eq. 9); appositions refine the result further.

use beliefnav_grammar::{
    Command, Constraint, Description, DirWord, NounPhrase, Relation, Span, Token, Unknown,
};

use crate::belief::Belief;
use crate::ctx::Ctx;
use crate::relations::{self, Outcome, Selector, Spatial};
use crate::result::*;
use crate::spatial::{projection, rank_by};

mod contents;
pub use contents::CONTENTS_TERM;
mod context;
mod named;
mod phrase;
mod place;
mod record;
mod robot;
mod whole;

/// Where a phrase is said: the inputs of an evaluation besides the phrase.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Situation {
    /// The robot's area: where "the nearest" counts from.
    pub start: Option<usize>,
    /// The robot's pose: the frame of "on your left".
    pub pose: Option<crate::world::Pose>,
    /// The last answer of a dialogue: what "the other" excludes.
    pub in_play: Option<usize>,
    /// Whether to keep every trace step's full belief.
    pub keep_steps: bool,
}

/// What an evaluation found: the belief, the chain and trace that led to it, and what it could
/// not use. [`crate::decide`] turns it into an answer.
pub(crate) struct Evaluated {
    /// The final belief, when it says anything (not uniform).
    pub belief: Option<Belief>,
    pub chain: Vec<ChainStep>,
    pub trace: Vec<TraceStep>,
    pub unmatched: Vec<String>,
    pub heads: HeadWords,
    pub ignored: Vec<Ignored>,
    pub contradicted: Vec<(Span, String)>,
    pub nearest_kinds: Vec<String>,
    /// Phrase-level kind matches, and those not sure enough for `ok`.
    pub readings: Vec<crate::result::PhraseReading>,
    pub unsure: Vec<crate::result::Unsure>,
    /// Each trace step's full belief, when kept (else empty).
    pub step_beliefs: Vec<crate::result::StepBelief>,
    /// The points of point relations, by the span of their constraint.
    pub points: Vec<(Span, Vec<relations::Placed>)>,
}

/// Evaluates `cmd` on the engine's map in `situation`.
pub(crate) fn evaluate(e: Ctx<'_>, cmd: &Command, situation: Situation) -> Evaluated {
    let mut ev = Eval::new(e, &cmd.input, situation);
    if let Some(first) = &cmd.skipped {
        ev.rec.ignored.push(Ignored {
            text: first.text.clone(),
            span: [first.span.start, first.span.end],
            reason: "the phrase is read from the word after this".into(),
        });
    }
    if let Some(rest) = &cmd.unread {
        ev.rec.ignored.push(Ignored {
            text: rest.text.clone(),
            span: [rest.span.start, rest.span.end],
            reason: "the phrase could not be read on from here".into(),
        });
    }
    let belief = ev.run(cmd).filter(|b| b.informative);
    let mut rec = ev.rec;
    let step_beliefs = rec
        .step_beliefs
        .take()
        .unwrap_or_default()
        .into_iter()
        .map(|b| b.map(|b| b.with_mass()))
        .collect();
    Evaluated {
        belief,
        chain: rec.chain,
        trace: rec.trace,
        unmatched: rec.unmatched,
        heads: rec.heads,
        ignored: rec.ignored,
        contradicted: rec.contradicted,
        nearest_kinds: rec.nearest_kinds,
        readings: rec.readings,
        unsure: rec.unsure,
        step_beliefs,
        points: rec.points,
    }
}

#[derive(Clone)]
struct Node {
    b: Belief,
    step: usize,
}

pub(crate) struct Eval<'a> {
    e: Ctx<'a>,
    /// Where the phrase is said: the robot's area (the origin of "the nearest ..."), its pose
    /// (the frame of "on your left"), the area already in play (what "the other" excludes).
    /// Read only.
    at: Situation,
    /// What the answer will show, appended to as the evaluation goes (record.rs).
    rec: record::Recorder<'a>,
    // The rest is the state of the head being evaluated, set and reset around its constraints.
    /// The head's ordinal and which areas are like the head, while its constraints evaluate.
    ordinal: Option<(usize, Vec<bool>)>,
    /// What the last recorded precise step's required words did: (any matched, those that did not).
    last_words: (bool, Vec<Span>),
    /// Whether the head's ordinal was used by a counted directional ("the second office east of").
    ordinal_used: bool,
    /// The destination head's ordinal, for an order written in an apposition ("the third
    /// door on the north side, counting from the west wing").
    dest_ordinal: Option<i64>,
    /// Whether the destination counts from a reference anywhere ("from", "counting from").
    dest_has_order: bool,
    /// Kind terms of the last recorded precise step, one list of (term, similarity) per word.
    last_kind: Vec<Vec<(usize, f64)>>,
    /// The kind of place the destination's first head with a kind names.
    pub kind: Option<(Vec<bool>, Span)>,
    /// The areas of the kind the destination's head names by its own words (a confident
    /// match, not a reading of a phrase): what a clause with no head of its own keeps to.
    head_kind: Option<Vec<bool>>,
    /// Unknown relations of the description whose head is evaluated next (kinds.rs).
    relation_words: Vec<Span>,
    /// Contents clauses of the description whose head is evaluated next (eval/contents.rs).
    contents: Vec<contents::Clause>,
    /// Whether the destination excludes a place somewhere ("not the one by lassen").
    dest_excludes: bool,
    /// The rank of the ordinal of the head whose constraint is being evaluated (negative: from
    /// the far end), for "the last room before X"; `None` when it has none.
    head_rank: Option<i64>,
    /// Where the robot comes from when the phrase says so ("coming from the west wing"): used
    /// instead of its pose or area by the relations measured from it.
    origin: Option<crate::map::geometry::P2>,
}

/// Whether the heads of the destination and its appositions named anything on the map.
#[derive(Default)]
pub(crate) struct HeadWords {
    pub matched: bool,
    pub unmatched: Vec<Span>,
}

/// What a phrase's words matched ([`Eval::match_words`]): per-area weighted coverage by
/// required and optional words, their total weights, and the words that matched nothing.
struct Words {
    req_score: Vec<f64>,
    opt_score: Vec<f64>,
    req_weight: f64,
    opt_weight: f64,
    unmatched_spans: Vec<Span>,
    /// The index's own terms (`@cafe`), for the phrase-level kind match; `info.unmatched`
    /// holds what the person wrote, for questions and the trace.
    unmatched_terms: Vec<String>,
    info: StepInfo,
}

/// A description's constraints, sorted by when they apply ([`Eval::sort_constraints`]).
#[derive(Default)]
struct Sorted<'d> {
    /// Regions ("on the north side"): read by the head's precise update.
    regions: Vec<(&'d Constraint, &'d DirWord)>,
    /// Constraints handed back to the enclosing head.
    floated: Vec<&'d Constraint>,
    /// Constraints applied before the head, with whether a landmark handed them back.
    pending: Vec<(&'d Constraint, bool)>,
    /// Selectors: pick among what the head and its constraints leave, applied after them.
    post: Vec<&'d Constraint>,
}

struct StepInfo {
    words: Vec<WordMatch>,
    unmatched: Vec<String>,
    note: Option<String>,
}

impl StepInfo {
    /// A step that matched no words, with what the trace says about it.
    fn note(note: Option<String>) -> Self {
        StepInfo {
            words: vec![],
            unmatched: vec![],
            note,
        }
    }
}

impl<'a> Eval<'a> {
    pub fn new(e: Ctx<'a>, input: &'a str, at: Situation) -> Self {
        Eval {
            e,
            at,
            rec: record::Recorder::new(input, at.keep_steps),
            ordinal: None,
            last_words: (false, Vec::new()),
            ordinal_used: false,
            dest_ordinal: None,
            dest_has_order: false,
            last_kind: Vec::new(),
            head_kind: None,
            kind: None,
            relation_words: Vec::new(),
            contents: Vec::new(),
            dest_excludes: false,
            head_rank: None,
            origin: None,
        }
    }

    pub fn run(&mut self, cmd: &Command) -> Option<Belief> {
        let rewritten = self.e.without_whole_map(cmd);
        let (d, whole) = match &rewritten {
            Some((d, notes)) => (d, notes.as_slice()),
            None => (&cmd.destination, &[][..]),
        };
        let named = self.e.with_names(d);
        let d = named.as_ref().unwrap_or(d);
        for w in whole {
            self.rec.dummy(w.span, w.rule.clone());
        }
        self.dest_ordinal = d.head.ordinal.as_ref().map(|o| o.1);
        self.dest_has_order = has_order(d);
        self.dest_excludes = excludes(d);
        // "coming from X" anywhere in the phrase: grounded first, for every relation after it.
        for c in origins(d) {
            if let Relation::Origin { landmark } = &c.relation {
                self.origin(c, landmark);
            }
        }
        let node = self.description(d, None, false).0;
        let node = match (node, self.kind.take()) {
            (Some(n), Some((mask, span))) => Some(self.apply_kind(n, &mask, span)),
            (n, _) => n,
        };
        node.map(|n| n.b)
    }

    /// The head decides the kind: areas of another kind lose their mass.
    fn apply_kind(&mut self, n: Node, mask: &[bool], span: Span) -> Node {
        let w: Vec<f64> =
            n.b.w
                .iter()
                .zip(mask)
                .map(|(x, &k)| if k { *x } else { 0.0 })
                .collect();
        // Below 1 % outside the kind the answer cannot change: no step for the auditor to read.
        let outside: f64 =
            n.b.w
                .iter()
                .zip(mask)
                .filter(|(_, &k)| !k)
                .map(|(x, _)| x)
                .sum();
        if outside < 0.01 {
            return n;
        }
        let chain = self.chain_step(StepKind::Kind, span, "kind of the head".into());
        let kept = mask.iter().filter(|&&k| k).count();
        match Belief::from_weights(w) {
            Some(b) => {
                let note = format!("kept the {kept} areas of the kind `{}`", self.text(span));
                let info = StepInfo::note(Some(note));
                let step = self.push(chain, vec![n.step], Some(&b), info);
                Node { b, step }
            }
            None => {
                let note = format!(
                    "no area of the kind `{}` fits the rest of the phrase",
                    self.text(span)
                );
                self.ignore(span, note.clone());
                let info = StepInfo::note(Some(note));
                self.push(chain, vec![n.step], Some(&n.b), info);
                n
            }
        }
    }

    /// An apposition with a head of its own names the same place ("Leto, the coffee place"); one
    /// whose best area the description before it all but excludes ("the stairs ..., right above
    /// 1011 and 1012" read as "... and 1012") names another: it is reported as contradicted, and
    /// the description before it stands.
    fn names_another_place(&mut self, a: &Description, before: &Node, after: &Node) -> bool {
        if a.head.words.is_empty() || !before.b.informative {
            return false;
        }
        let (Some(&(best, _)), top) = (after.b.ranked(1).first(), before.b.max()) else {
            return false;
        };
        if top <= 0.0 || before.b.w[best] >= self.e.rules.file.result.contradiction * top {
            return false;
        }
        let what = a
            .head
            .words
            .iter()
            .map(|t| t.text.as_str())
            .collect::<Vec<_>>()
            .join(" ");
        let reason = format!(
            "contradicted: `{what}` names another place than what comes before it ({} holds {:.1} % of the weight of the best there)",
            self.e.map.areas[best].label(),
            100.0 * before.b.w[best] / top
        );
        self.ignore(a.span, reason);
        self.rec.contradicted.push((a.span, what));
        true
    }

    /// What an applied relation brings besides its belief: the points it put (for the goal)
    /// and why its reading is a guess (reported, so the answer asks).
    fn keep_points_and_doubt(
        &mut self,
        span: Span,
        points: Vec<relations::Placed>,
        doubt: Option<String>,
    ) {
        if !points.is_empty() {
            self.rec.points.push((span, points));
        }
        if let Some(why) = doubt {
            self.ignore(span, why);
        }
    }

    fn ignore(&mut self, span: Span, reason: String) {
        self.rec.ignore(span, reason);
    }

    /// Runs a selector on `node` and records its step; an inapplicable one is reported.
    fn select(
        &mut self,
        sel: &dyn Selector,
        kind: StepKind,
        c_span: Span,
        rule: String,
        node: Node,
        landmark: Option<Node>,
    ) -> Node {
        let outcome = sel.select(&self.cx(), &node.b, landmark.as_ref().map(|l| &l.b));
        let mut inputs = vec![node.step];
        inputs.extend(landmark.map(|l| l.step));
        inputs.retain(|&s| s != usize::MAX);
        let chain = self.chain_step(kind, c_span, rule);
        match outcome {
            Outcome::Applied(b, note) => {
                let info = StepInfo::note(Some(note));
                let step = self.push(chain, inputs, Some(&b), info);
                Node { b, step }
            }
            Outcome::Ignored(why) => {
                self.ignore(c_span, format!("{}: {why}", sel.name()));
                let info = StepInfo::note(Some(format!("{why}: ignored")));
                self.push(chain, inputs, None, info);
                node
            }
        }
    }

    /// What the relations see.
    fn cx(&self) -> relations::Context<'a> {
        relations::Context {
            map: &self.e.world.map,
            graph: &self.e.world.graph,
            p: &self.e.rules.file.updates,
            outline: &self.e.world.outline,
        }
    }

    fn text(&self, span: Span) -> String {
        self.rec.text(span)
    }

    fn chain_step(&self, kind: StepKind, span: Span, rule: String) -> ChainStep {
        self.rec.chain_step(kind, span, rule)
    }

    /// Records one update ([`record::Recorder::push`]), its best areas ranked here.
    fn push(
        &mut self,
        chain: ChainStep,
        inputs: Vec<usize>,
        b: Option<&Belief>,
        info: StepInfo,
    ) -> usize {
        let top = b
            .filter(|b| b.informative)
            .map(|b| self.e.ranked(b, 3))
            .unwrap_or_default();
        self.rec.push(chain, inputs, b, top, info)
    }

    fn dummies(&mut self, tokens: &[Token], rule: &str) {
        self.rec.dummies(tokens, rule);
    }

    /// Evaluates a description. For a landmark (`nested`), constraints that follow a head which
    /// is already unique on its own ("south of the main hallway between A and B": the hallway
    /// needs no help) are not applied to it but handed back, to attach to the enclosing head.
    fn description<'d>(
        &mut self,
        d: &'d Description,
        outer: Option<Node>,
        nested: bool,
    ) -> (Option<Node>, Vec<&'d Constraint>) {
        // "..., the one that faces the lobby": a description with no head of its own restricts
        // the head's candidates; it brings in no area of another kind than the head names.
        let within = (outer.is_some() && d.head.is_empty())
            .then(|| self.head_kind.clone())
            .flatten();
        let mut factors: Vec<Node> = outer.into_iter().collect();
        let mut sorted = self.sort_constraints(d, nested);
        let clauses = std::mem::take(&mut self.contents);
        let counts_from_reference = if nested {
            sorted
                .post
                .iter()
                .any(|c| matches!(c.relation, Relation::Order { .. }))
        } else {
            self.dest_has_order
        };
        let ordinal = self.head_ordinal(d, counts_from_reference);
        // Saved and restored: a landmark grounded later must not clear what this head's
        // counted step said (nor this head's flag leak into the enclosing one).
        let outer_used = std::mem::replace(&mut self.ordinal_used, false);
        let hard = self.apply_constraints(d, &mut sorted, ordinal, &mut factors);
        let prior = self.combine(d, factors, within);
        self.dummies(&d.head.dummies, "articles/fillers/dummies");
        // Unknown relations ("the spot with the microwaves") join the head's phrase (kinds.rs),
        // contents clauses its precise update (eval/contents.rs).
        let phrase = self.head_clauses(d, clauses);
        let mut node = if !d.head.is_empty() || !sorted.regions.is_empty() || phrase {
            self.head(d, &sorted.regions, prior, &hard, nested)
        } else {
            prior
        };
        if !nested {
            self.note_kind(d);
        }
        self.last_kind.clear();
        let ordinal_used = std::mem::replace(&mut self.ordinal_used, outer_used);
        // "the third room from the east end, not counting the stairs": an apposition that only
        // excludes restricts this head's candidates before they are counted or ranked.
        sorted.post.extend(
            d.appositions
                .iter()
                .filter(|a| only_excludes(a))
                .flat_map(|a| &a.constraints),
        );
        node = self.selectors(d, &sorted.post, node, ordinal_used, counts_from_reference);
        for a in d.appositions.iter().filter(|a| !only_excludes(a)) {
            let (n, up) = self.description(a, node.clone(), false);
            debug_assert!(up.is_empty(), "top-level descriptions float nothing");
            if let (Some(before), Some(after)) = (&node, &n) {
                if self.names_another_place(a, before, after) {
                    continue;
                }
            }
            node = n.or(node);
        }
        (node, sorted.floated)
    }

    /// Sorts a description's constraints by when they apply: regions go to the head's precise
    /// update, selectors after it, the rest first; what floats to the enclosing head is set
    /// apart, and relations with no rule or no count to order are reported.
    fn sort_constraints<'d>(&mut self, d: &'d Description, nested: bool) -> Sorted<'d> {
        // "the third room on the north side of the hallway from the west exit": a count from a
        // reference after a landmark with no ordinal of its own counts the enclosing head's.
        let counts_for_head = nested && self.head_rank.is_some() && d.head.ordinal.is_none();
        let float = nested && self.hands_back(d);
        let mut sorted = Sorted::default();
        for c in &d.constraints {
            match &c.relation {
                // "from the west wing on the north side": the wing is unique, so its side
                // belongs to the head.
                Relation::Region { .. } if float => sorted.floated.push(c),
                Relation::Region { direction, .. } => {
                    self.dummies(&c.dummies, "dummies");
                    sorted.regions.push((c, direction));
                }
                Relation::Unknown { .. } => self.clause_or_unknown(c),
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
    fn unknown_relation(&mut self, c: &Constraint) {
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
    fn travel(&mut self, c: &Constraint, d: &Description, nested: bool) {
        self.dummies(&c.dummies, "dummies");
        // Written after a landmark ("the last office on the south corridor going east"), it
        // orders the enclosing head's count.
        let heads_count = nested && self.head_rank.is_some();
        if d.head.ordinal.is_none() && !heads_count {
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
    fn head_ordinal(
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
    /// unique landmark hands back join them. Returns the beliefs of those with a hard edge.
    fn apply_constraints<'d>(
        &mut self,
        d: &'d Description,
        sorted: &mut Sorted<'d>,
        ordinal: Option<(usize, Vec<bool>)>,
        factors: &mut Vec<Node>,
    ) -> Vec<(Belief, Span, bool)> {
        // Constraints with a hard edge (a side of a landmark, the far side of a corridor): one
        // can exclude every area the head names, and that is reported (see `contradictions`).
        // "between" and "at the end of" are left out: their bands are narrower than people
        // mean (the lobby "between" two rooms at its ends; the entrance "at the end" of a hall).
        let mut hard: Vec<(Belief, Span, bool)> = Vec::new();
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
            // Saved and restored, not reset: a landmark with constraints of its own sets its
            // own head's while it is grounded, and the relation reads this head's after that.
            let mut own = ordinal.clone().filter(|_| !moved);
            if let Some((_, like)) = own.as_mut().filter(|_| relations::may_count(c)) {
                within_factors(like, factors, self.e.rules.file.updates.candidate_fraction);
            }
            let outer_ordinal = std::mem::replace(&mut self.ordinal, own);
            let outer_rank =
                std::mem::replace(&mut self.head_rank, d.head.ordinal.as_ref().map(|o| o.1));
            let (node, up) = self.relation(c);
            self.ordinal = outer_ordinal;
            self.head_rank = outer_rank;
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
        hard
    }

    /// "the fourth room west of stairs TR03 along the top corridor": the stairs are unique, so
    /// "along the top corridor" is handed back to the head, but only once the stairs are
    /// grounded, after the count west of them ran on both sides of every corridor. Constraints
    /// a landmark of a counted relation will hand back are pending before it instead, so the
    /// count runs within them; they are returned, to be dropped when they float up again.
    fn float_early<'d>(&mut self, sorted: &mut Sorted<'d>) -> Vec<&'d Constraint> {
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

    /// The product of the constraints' beliefs (kept to the head's kind for a description
    /// with no head of its own): the prior of the head's precise update.
    fn combine(
        &mut self,
        d: &Description,
        mut factors: Vec<Node>,
        within: Option<Vec<bool>>,
    ) -> Option<Node> {
        match factors.len() {
            0 => None,
            1 => factors.pop(),
            _ => {
                let parts: Vec<Belief> = factors.iter().map(|n| n.b.clone()).collect();
                let eps = self.e.rules.file.updates.epsilon;
                let b = Belief::product(&parts, eps).map(|b| match &within {
                    Some(kind) => b.keep_kind(kind, eps),
                    None => b,
                });
                let inputs = factors.iter().map(|n| n.step).collect();
                let chain =
                    self.chain_step(StepKind::Combine, d.span, "product of constraints".into());
                let info =
                    StepInfo::note(b.is_none().then(|| "constraints exclude each other".into()));
                let step = self.push(chain, inputs, b.as_ref(), info);
                b.map(|b| Node { b, step })
            }
        }
    }

    /// The head's precise update within `prior`, its contradictions, and (for the
    /// destination's own heads) which of its words named anything.
    fn head(
        &mut self,
        d: &Description,
        regions: &[(&Constraint, &DirWord)],
        prior: Option<Node>,
        hard: &[(Belief, Span, bool)],
        nested: bool,
    ) -> Option<Node> {
        let read = self.rec.readings.len();
        let node = self.precise(&d.head, regions, prior, true);
        if d.head.ordinal.is_none() && d.head.count.is_none() {
            self.contradictions(&d.head, hard);
        }
        if !nested {
            // A head of the destination itself (or of an apposition): did its words name
            // anything on the map? Words that name nothing were not used (when no head names
            // anything, the answer is `no_match` instead).
            self.rec.destination_readings(read);
            let (matched, unmatched) = std::mem::take(&mut self.last_words);
            for span in &unmatched {
                self.ignore(*span, "matches nothing on the map".to_string());
            }
            self.rec.heads.matched |= matched;
            self.rec.heads.unmatched.extend(unmatched);
        }
        node
    }

    /// The kind of place the destination's head names, for the kind step and for clauses with
    /// no head of their own.
    fn note_kind(&mut self, d: &Description) {
        if self.head_kind.is_none() {
            self.head_kind =
                relations::named_kind(&self.e.index, self.e.map.len(), &self.last_kind);
        }
        if self.kind.is_none() && !self.last_kind.is_empty() {
            let mask = relations::kind_mask(&self.e.index, self.e.map.len(), &self.last_kind);
            let span = d.head.span.unwrap_or(d.span);
            self.kind = mask.map(|m| (m, span));
        }
    }

    /// "nearest the kitchen" with nothing to rank: a proximity update around the landmark.
    fn nearest_place(&mut self, c: &Constraint, landmark: &Description) -> Option<Node> {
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
    fn attach(&mut self, n: Node, up: &[&Constraint]) -> Node {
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
    fn selectors(
        &mut self,
        d: &Description,
        post: &[&Constraint],
        mut node: Option<Node>,
        ordinal_used: bool,
        counts_from_reference: bool,
    ) -> Option<Node> {
        // "the inner of the two stairs": depth adjectives rank the head's candidates first.
        for (tok, order) in &d.head.depths {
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
    fn order(&mut self, d: &Description, c: &Constraint, landmark: &Description, n: Node) -> Node {
        let k = d
            .head
            .ordinal
            .as_ref()
            .map(|o| o.1)
            .or(self.dest_ordinal)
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
        };
        self.select(&sel, StepKind::Order, c.span, c.rule.clone(), n, l)
    }

    fn is_group_word(&self, word: &str) -> bool {
        listed(&self.e.rules.file.matching.group_heads, word)
    }

    fn is_generic(&self, word: &str) -> bool {
        listed(&self.e.rules.file.matching.generic_heads, word)
    }

    /// Whether a head alone already picks one area with confidence.
    /// Whether a landmark hands its constraints back to the enclosing head: its head is unique
    /// on its own ("south of the main hallway between A and B": the hallway needs no help).
    fn hands_back(&mut self, d: &Description) -> bool {
        !d.head.is_empty() && !d.constraints.is_empty() && self.unique(&d.head)
    }

    fn unique(&mut self, np: &NounPhrase) -> bool {
        let threshold = self.e.rules.file.result.unique_landmark;
        self.precise(np, &[], None, false)
            .is_some_and(|n| n.b.max() >= threshold)
    }

    fn relation<'d>(&mut self, c: &'d Constraint) -> (Option<Node>, Vec<&'d Constraint>) {
        if let Relation::Level { label, step } = &c.relation {
            return (self.level(c, label.as_ref(), *step), vec![]);
        }
        if let Relation::Egocentric { .. } = &c.relation {
            return (self.egocentric(c), vec![]);
        }
        if let Relation::Place { landmarks, .. } = &c.relation {
            return self.placed(c, landmarks);
        }
        let (kind, landmarks): (StepKind, Vec<&'d Description>) = match &c.relation {
            Relation::Proximity { landmark, .. } => (StepKind::Proximity, vec![landmark]),
            Relation::Directional { landmark, .. } => (StepKind::Directional, vec![landmark]),
            Relation::Offset { landmark, .. } => {
                (StepKind::Relation(relations::offset_step()), vec![landmark])
            }
            // "across the main corridor from X": X, then the corridor crossed.
            Relation::Across { landmark, crossed } => (
                StepKind::Across,
                std::iter::once(&**landmark)
                    .chain(crossed.as_deref())
                    .collect(),
            ),
            Relation::Adjacency { kind, landmark } => (relations::step_of(*kind), vec![landmark]),
            Relation::Containment { landmark } => (StepKind::Containment, vec![landmark]),
            Relation::Before { landmark } => (StepKind::Directional, vec![landmark]),
            Relation::End { landmark, .. } => (StepKind::End, vec![landmark]),
            Relation::Between { first, second } => {
                // One plural landmark is both ends of the pairs.
                let second = second.as_deref().unwrap_or(first);
                (StepKind::Between, vec![first, second])
            }
            Relation::Region { .. }
            | Relation::Level { .. }
            | Relation::Egocentric { .. }
            | Relation::Travel { .. }
            | Relation::Origin { .. }
            | Relation::Exclusion { .. }
            | Relation::Superlative { .. }
            | Relation::Order { .. }
            | Relation::Place { .. }
            | Relation::Unknown { .. } => return (None, vec![]),
        };
        let mut floated = Vec::new();
        let mut nodes: Vec<Option<Node>> = Vec::new();
        for (k, l) in landmarks.iter().enumerate() {
            // "between the stairs" names one plural landmark twice: ground it once, or each
            // nested "between" would double the work.
            if let Some(same) = landmarks[..k].iter().position(|m| m.span == l.span) {
                nodes.push(nodes[same].clone());
                continue;
            }
            let (n, up) = self.description(l, None, true);
            nodes.push(n);
            floated.extend(up);
        }
        let inputs: Vec<usize> = nodes.iter().flatten().map(|n| n.step).collect();
        if nodes
            .iter()
            .any(|n| n.as_ref().is_none_or(|n| !n.b.informative))
        {
            let chain = self.chain_step(kind, c.phrase.span, c.rule.clone());
            let reason = "its landmark matched nothing on the map".to_string();
            self.ignore(c.span, reason.clone());
            let note = Some(format!("{reason}: constraint ignored"));
            self.push(chain, inputs, None, StepInfo::note(note));
            return (None, floated);
        }
        let l: Vec<&Belief> = nodes.iter().flatten().map(|n| &n.b).collect();
        let cx = self.cx();
        let far_from = self.at.start.map(|f| self.e.map.areas[f].centroid);
        // "past X" is beyond X from the robot: its pose, else its area (or the map's start).
        let robot = self.origin.or(self.at.pose.map(|p| p.point())).or(far_from);
        let last = self
            .head_rank
            .filter(|&k| k < 0)
            .map(|k| k.unsigned_abs() as usize);
        let build = relations::Build {
            l: &l,
            pose: self.at.pose,
            robot,
            ordinal: self.ordinal.as_ref(),
            last,
        };
        let Some(relations::Built { rel, counted }) = relations::build(c, &cx, &build) else {
            return (None, floated);
        };
        if counted {
            self.ordinal = None;
        }
        self.ordinal_used |= counted;
        let kind = rel.kind();
        let (b, note) = match rel.apply(&cx, &l) {
            Ok(s) => {
                self.keep_points_and_doubt(c.span, s.points, s.doubt);
                (Some(s.b), s.note)
            }
            Err(why) => {
                self.ignore(c.span, why.clone());
                (None, Some(format!("{why}: constraint ignored")))
            }
        };
        // Compass directions are the map's own: the trace names the frame of every side.
        let note = match (&b, note) {
            (Some(_), note) if matches!(c.relation, Relation::Directional { .. }) => {
                Some(note.map_or_else(|| "frame: map".to_string(), |n| format!("frame: map; {n}")))
            }
            (_, note) => note,
        };
        let chain = self.chain_step(kind, c.phrase.span, c.rule.clone());
        let step = self.push(chain, inputs, b.as_ref(), StepInfo::note(note));
        (b.map(|b| Node { b, step }), floated)
    }

    /// The group size said ("the western of the two labs") must fit the group the words
    /// and constraints leave, before the adjectives pick in it; otherwise the phrase was
    /// read differently from what was meant.
    fn check_group(&mut self, np: &NounPhrase, record: bool, w: &[f64]) {
        if let (Some((tok, said)), true) = (&np.count, record) {
            let group = Belief::from_weights(w.to_vec());
            let cx = self.cx();
            if let Some(note) = group.and_then(|g| relations::group::check_count(&cx, &g, *said)) {
                self.ignore(tok.span, note);
            }
        }
    }

    /// "the two side-by-side offices": of the candidates (within `candidate_fraction` of the
    /// best), those that share a wall with no other candidate keep only `epsilon` of their
    /// weight; the group the count and adjectives then pick in is the ones side by side. With
    /// no two candidates side by side nothing changes, and the word is reported.
    fn together(&mut self, np: &NounPhrase, w: &mut [f64], rules: &mut Vec<String>) {
        let Some(tok) = &np.together else { return };
        let map = &self.e.map;
        let u = &self.e.rules.file.updates;
        let top = w.iter().copied().fold(0.0, f64::max);
        let cand: Vec<bool> = w
            .iter()
            .map(|&x| x > 0.0 && x >= u.candidate_fraction * top)
            .collect();
        let paired: Vec<bool> = (0..w.len())
            .map(|j| cand[j] && map.touching[j].iter().any(|t| t.0 != j && cand[t.0]))
            .collect();
        if !paired.iter().any(|&p| p) {
            let reason = "no two candidates share a wall".to_string();
            self.ignore(tok.span, reason);
            return;
        }
        for (x, (&c, &p)) in w.iter_mut().zip(cand.iter().zip(&paired)) {
            if c && !p {
                *x *= u.epsilon;
            }
        }
        rules.push(format!("together[{:?}]", tok.text));
    }

    /// Paper Eq. 7: w(i) = gamma(i) * attention(i) * prior(i), normalised.
    fn precise(
        &mut self,
        np: &NounPhrase,
        regions: &[(&Constraint, &DirWord)],
        prior: Option<Node>,
        record: bool,
    ) -> Option<Node> {
        let mut words = self.match_words(np, record);
        self.fill_contents(np, &mut words, record);
        self.fill_phrase(np, &mut words, record);
        let matched_any = words.req_weight > 0.0 || words.opt_weight > 0.0;
        let mut w = self.word_weights(&words, prior.as_ref());
        let mut rules: Vec<String> = vec![format!("precise[{}]", self.e.matcher.name())];
        let mut info = std::mem::replace(&mut words.info, StepInfo::note(None));
        let ranked = self.rank_adjectives(np, regions, record, &mut w, &mut rules, &mut info);
        let span = np
            .span
            .into_iter()
            .chain(regions.iter().map(|r| r.0.span))
            .chain(contents::spans(&info.words))
            .reduce(|a, b| Span::new(a.start.min(b.start), a.end.max(b.end)))
            .unwrap_or(Span::new(0, 0));
        let inputs: Vec<usize> = prior.iter().map(|p| p.step).collect();
        let informative = matched_any || ranked || prior.as_ref().is_some_and(|p| p.b.informative);
        let b = if matched_any || ranked {
            Belief::from_weights(w)
        } else {
            prior.as_ref().map(|p| p.b.clone())
        };
        if !matched_any && !np.words.is_empty() {
            info.note = Some(if ranked {
                // "the east wing" where no area is a wing: read as the east part of the map.
                "no word of this phrase matched the map: only its adjectives rank".into()
            } else {
                "no word of this phrase matched the map: identity update".into()
            });
        }
        if matched_any && b.is_none() {
            info.note =
                Some("no area both matches these words and satisfies the constraints".into());
        }
        let group = !matched_any
            && !np.words.is_empty()
            && np
                .words
                .iter()
                .all(|w| self.is_group_word(&crate::text::normalize_word(&w.text)));
        let region = (!matched_any && ranked && !np.words.is_empty()) || group;
        let b = b.map(|mut b| {
            b.informative = informative;
            b.region = region;
            b.group = group;
            b
        });
        if !record {
            return b.filter(|b| b.informative).map(|b| Node {
                b,
                step: usize::MAX,
            });
        }
        if region && !group {
            // "the west wing" where no area is a wing is read as the west part of the map: a
            // guess, to be confirmed before the robot drives to what it picks.
            let (first, last) = (&np.words[0], &np.words[np.words.len() - 1]);
            let what = Span::new(first.span.start, last.span.end);
            let reason = format!(
                "no area is a `{}`: read as the part of the map its adjectives name",
                self.text(what)
            );
            self.ignore(what, reason);
        }
        // "along corridor w999999": a number or id no area has is a name the map lacks, and
        // what the other words pick without it is a guess.
        for &u in &words.unmatched_spans {
            let said = self.text(u);
            if said.chars().any(|c| c.is_ascii_digit()) {
                self.ignore(u, format!("no area is named `{said}`"));
            }
        }
        self.last_words = (words.req_weight > 0.0, words.unmatched_spans);
        let chain = self.chain_step(StepKind::Precise, span, rules.join(" + "));
        let step = self.push(chain, inputs, b.as_ref(), info);
        match b {
            Some(b) if b.informative => Some(Node { b, step }),
            _ => prior,
        }
    }

    /// Attention (paper Eq. 7): each area's weighted coverage by the phrase's required and
    /// optional words, with what each word matched for the trace.
    fn match_words(&mut self, np: &NounPhrase, record: bool) -> Words {
        let e = self.e;
        let n = e.map.len();
        let (required, optional) = self.e.terms(np);
        let mut words = Words {
            req_score: vec![0.0; n],
            opt_score: vec![0.0; n],
            req_weight: 0.0,
            opt_weight: 0.0,
            unmatched_spans: Vec::new(),
            unmatched_terms: Vec::new(),
            info: StepInfo::note(None),
        };
        for (term, is_opt) in required
            .iter()
            .map(|t| (t, false))
            .chain(optional.iter().map(|t| (t, true)))
        {
            let matches = e.similar(&term.text);
            if matches.is_empty() {
                if !is_opt {
                    words.unmatched_terms.push(term.text.clone());
                    words
                        .info
                        .unmatched
                        .push(written(self.rec.input(), &term.text, term.span));
                    words.unmatched_spans.push(term.span);
                }
                continue;
            }
            let (best_t, _) = matches
                .iter()
                .copied()
                .max_by(|a, b| {
                    a.1.total_cmp(&b.1)
                        .then(e.index.idf[a.0].total_cmp(&e.index.idf[b.0]))
                })
                .unwrap_or(matches[0]);
            if !is_opt
                && record
                && !self.is_generic(&term.text)
                && matches
                    .iter()
                    .any(|&(t, _)| !e.index.kind_postings[t].is_empty())
            {
                self.last_kind.push(matches.clone());
            }
            let weight = e.index.idf[best_t];
            // Only the areas in the matched terms' postings: the cost follows the matches.
            let mut best_area: std::collections::HashMap<usize, f64> =
                std::collections::HashMap::new();
            for &(t, sim) in &matches {
                for &a in &e.index.postings[t] {
                    let b = best_area.entry(a).or_insert(0.0);
                    *b = b.max(sim);
                }
            }
            let (score, total) = if is_opt {
                (&mut words.opt_score, &mut words.opt_weight)
            } else {
                (&mut words.req_score, &mut words.req_weight)
            };
            *total += weight;
            for (a, b) in best_area {
                score[a] += weight * b;
            }
            let mut shown: Vec<(String, f64)> = matches
                .iter()
                .map(|&(t, s)| (shown_term(&e.index.terms[t]), round3(s)))
                .collect();
            shown.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            shown.truncate(4);
            words.info.words.push(WordMatch {
                word: written(self.rec.input(), &term.text, term.span),
                term: term.text.clone(),
                span: [term.span.start, term.span.end],
                weight: round3(weight),
                matched: shown,
                optional: is_opt,
            });
        }
        words
    }

    /// Phrase-level kind matching (engine/src/kinds.rs): head words that match nothing are
    /// read, with the description's unknown relations, as one phrase against the map's
    /// described kinds; a decided kind is one more required term and covers those words.
    fn fill_phrase(&mut self, np: &NounPhrase, words: &mut Words, record: bool) {
        let relations = std::mem::take(&mut self.relation_words);
        let (terms, spans) = (&words.unmatched_terms, &words.unmatched_spans);
        let Some(fill) = self
            .e
            .phrase_fill(self.rec.input(), np, &relations, terms, spans)
        else {
            return;
        };
        if record {
            self.rec.read_phrase(&fill);
        }
        words.req_weight += fill.weight;
        for &(a, s) in &fill.areas {
            words.req_score[a] += fill.weight * s;
        }
        if fill.decided {
            words.info.unmatched.clear();
            words.unmatched_terms.clear();
            words.unmatched_spans.clear();
            if record {
                self.rec.forgive(&fill);
            }
        }
        words.info.note = Some(match words.info.note.take() {
            Some(n) => format!("{}; {n}", fill.note),
            None => fill.note.clone(),
        });
        words.info.words.push(fill.word);
    }

    /// The precise update's weights before adjectives: the prior (with its floor) times the
    /// softmax of the word coverage; the prior alone when no word matched.
    fn word_weights(&self, words: &Words, prior: Option<&Node>) -> Vec<f64> {
        let e = self.e;
        let n = e.map.len();
        let m = &e.rules.file.matching;
        let (req_weight, opt_weight) = (words.req_weight, words.opt_weight);
        let mut w: Vec<f64> = match prior {
            Some(p) => {
                let floor = e.rules.file.updates.epsilon * p.b.max();
                p.b.w.iter().map(|x| x + floor).collect()
            }
            None => vec![1.0; n],
        };
        if req_weight <= 0.0 && opt_weight <= 0.0 {
            return w;
        }
        let bonus = if req_weight > 0.0 {
            m.adjective_word_bonus
        } else {
            1.0
        };
        // Required words decide; optional ones (a direction word that also names areas, the
        // "west" of "west wing") only boost areas the required words already cover.
        let s: Vec<f64> = if req_weight > 0.0 {
            (0..n)
                .map(|i| {
                    words.req_score[i] / req_weight
                        * (1.0 + bonus * words.opt_score[i] / opt_weight.max(1e-12))
                })
                .collect()
        } else {
            (0..n).map(|i| words.opt_score[i] / opt_weight).collect()
        };
        let best = s.iter().copied().fold(0.0, f64::max);
        for (x, si) in w.iter_mut().zip(&s) {
            *x *= if *si > 0.0 {
                ((si - best) / m.temperature).exp()
            } else {
                0.0
            };
        }
        w
    }

    /// Eq. 9: direction, size and shape adjectives and "nearest"/"farthest" rank what the
    /// words left. Returns whether anything ranked.
    fn rank_adjectives(
        &mut self,
        np: &NounPhrase,
        regions: &[(&Constraint, &DirWord)],
        record: bool,
        w: &mut [f64],
        rules: &mut Vec<String>,
        info: &mut StepInfo,
    ) -> bool {
        let e = self.e;
        let u = &e.rules.file.updates;
        let mut ranked = false;
        let (region_dirs, dirs): (Vec<&DirWord>, Vec<&DirWord>) = (
            regions.iter().map(|r| r.1).collect(),
            np.directions.iter().collect(),
        );
        for (k, d) in region_dirs.iter().chain(&dirs).enumerate() {
            if k == region_dirs.len() {
                self.together(np, w, rules);
                self.check_group(np, record, w);
            }
            let v = e.map.direction(d.angle);
            rank_by(
                w,
                |j| projection(&e.map, j, &v),
                u.beta,
                u.candidate_fraction,
                Some(&e.map),
            );
            rules.push(format!("directions[{:?}]", d.token.text));
            ranked = true;
        }
        if dirs.is_empty() {
            self.together(np, w, rules);
            self.check_group(np, record, w);
        }
        let shaped = crate::spatial::rank_by_shape(&e.map, u, np, w);
        ranked |= !shaped.is_empty();
        rules.extend(shaped);
        let Some(near) = &np.nearest else {
            return ranked;
        };
        let class = if np.farthest { "farthest" } else { "nearest" };
        match self.at.start {
            Some(start) => {
                // Walking distance through doors; areas no door path reaches rank last.
                let d = e.graph.distances(&e.map, start);
                let sign = if np.farthest { 1.0 } else { -1.0 };
                rank_by(
                    w,
                    |j| if d[j].is_finite() { sign * d[j] } else { -1e9 },
                    u.beta,
                    u.candidate_fraction,
                    Some(&e.map),
                );
                rules.push(format!(
                    "{class}[{:?}] from {}",
                    near.text, e.map.areas[start].id
                ));
                true
            }
            None => {
                info.note = Some(format!(
                    "`{}`: {class} to where? give --from (this map has no start area)",
                    near.text
                ));
                ranked
            }
        }
    }
}

/// Whether one of the description's own constraints (not its landmarks') is of a kind.
fn has_own(d: &Description, kind: fn(&Relation) -> bool) -> bool {
    d.constraints.iter().any(|c| kind(&c.relation))
}

/// Whether the destination or an apposition excludes a place ("not the one by lassen").
fn excludes(d: &Description) -> bool {
    has_own(d, |r| matches!(r, Relation::Exclusion { .. })) || d.appositions.iter().any(excludes)
}

/// Whether a description counts from a reference anywhere ("from X", "counting from X").
fn has_order(d: &Description) -> bool {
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
fn origins(d: &Description) -> Vec<&Constraint> {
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
fn spatial_landmarks(r: &Relation) -> Vec<&Description> {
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

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// A term as a person reads it: a synonym concept (`@cafe`) or a whole name (`=north exit`)
/// is the index's own spelling, so it shows as the words written for it.
fn written(input: &str, term: &str, span: Span) -> String {
    if !term.starts_with('@') && !term.starts_with(crate::index::NAME_PREFIX) {
        return term.to_string();
    }
    input
        .get(span.start..span.end)
        .map(str::trim)
        .filter(|w| !w.is_empty())
        .map_or_else(|| shown_term(term), str::to_string)
}

/// An area's term without the index's marks: `@meeting room` -> `meeting room`.
pub(crate) fn shown_term(term: &str) -> String {
    term.trim_start_matches(['@', crate::index::NAME_PREFIX])
        .to_string()
}

/// A reference that is only a direction ("from the east", "from the north end", "counting
/// from the west end on the south side of the corridor"): an end of the candidates' own line.
/// Returns its direction and the constraints written after it, which describe the line.
fn bare_end(landmark: &Description) -> Option<(f64, &[Constraint])> {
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

/// The constraints a landmark that [`Eval::hands_back`] gives to the enclosing head to be
/// grounded there as relations of its own (the last arm of `sort_constraints`); a region or an
/// order that floats joins the head's regions or count instead, and the rest stay where written.
fn handed_back(c: &Constraint) -> bool {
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
fn only_excludes(a: &Description) -> bool {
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
fn within_factors(like: &mut [bool], factors: &[Node], fraction: f64) {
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

/// Whether the normalised `word` is one of the RON words `list`.
fn listed(list: &[String], word: &str) -> bool {
    list.iter().any(|g| crate::text::normalize_word(g) == word)
}
