//! Evaluation: walks the parsed description bottom-up (landmarks first), applies one update per
//! modifier, and records the chain and the trace an auditor follows.
//!
//! Per description: each constraint's landmark is grounded from the uniform prior b0 and turned
//! into a belief by its relation; several constraints multiply (with a floor); the head's
//! precise update then picks areas whose words match, within that prior (paper Eq. 7), ranked
//! by direction and size adjectives (Eq. 9); appositions refine the result further.

use beliefnav_grammar::{
    Command, Constraint, Description, DirMode, DirWord, NounPhrase, Relation, Span, Token,
};

use crate::belief::Belief;
use crate::ctx::Ctx;
use crate::relations::{self, Outcome, Selector};
use crate::result::*;

mod contents;
pub use contents::CONTENTS_TERM;
mod constraints;
mod context;
mod named;
mod parts;
mod phrase;
mod place;
mod record;
mod robot;
mod select;
mod sides;
mod whole;
mod words;

use constraints::{excludes, has_order, only_excludes, origins};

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
    /// What the whole destination says, read before its tree is walked; read only after.
    dest: Dest,
    /// The head whose constraint is being grounded, as its relation reads it; entered and left
    /// only through [`Eval::scoped`].
    scope: Scope,
    /// The kind of place the destination's heads name, found once as the walk goes.
    kinds: Kinds,
}

/// What the whole destination says, read before its tree is walked ([`Eval::run`]).
#[derive(Default)]
struct Dest {
    /// The destination head's ordinal, for an order written in an apposition ("the third
    /// door on the north side, counting from the west wing").
    ordinal: Option<i64>,
    /// Whether the destination counts from a reference anywhere ("from", "counting from").
    has_order: bool,
    /// Whether the destination excludes a place somewhere ("not the one by lassen").
    excludes: bool,
    /// Where the robot comes from when the phrase says so ("coming from the west wing"): used
    /// instead of its pose or area by the relations measured from it.
    origin: Option<crate::map::geometry::P2>,
    /// The direction of travel the phrase names anywhere ("..., going east"): with no robot
    /// position, "past X" is X's far side that way and "before X" its near side.
    heading: Option<f64>,
}

/// The head whose constraint is being grounded: what the constraint's relation may count
/// with, and whether it did.
#[derive(Default)]
struct Scope {
    /// The head's ordinal and which areas are like the head.
    ordinal: Option<(usize, Vec<bool>)>,
    /// The rank of the head's ordinal (negative: from the far end), for "the last room before
    /// X"; `None` when it has none.
    rank: Option<i64>,
    /// Whether a counted relation used the ordinal ("the second office east of").
    used: bool,
}

/// The kind of place the destination names, set by its first head with a kind (note_kind).
#[derive(Default)]
struct Kinds {
    /// The kind step's mask and the span of the head that named it.
    step: Option<(Vec<bool>, Span)>,
    /// The areas of the kind the destination's head names by its own words (a confident
    /// match, not a reading of a phrase): what a clause with no head of its own keeps to.
    head: Option<Vec<bool>>,
}

/// What a precise update found of its words, for the head that asked for it.
#[derive(Default)]
struct Said {
    /// Whether a required word matched.
    matched: bool,
    /// The required words that matched nothing.
    unmatched: Vec<Span>,
    /// Kind terms of the required words, one list of (term, similarity) per word (recorded
    /// updates only).
    kinds: Vec<Vec<(usize, f64)>>,
}

/// What a head's precise update reads besides its words: the description's contents clauses
/// (eval/contents.rs) and its unknown relations (read with the head as one phrase, kinds.rs).
#[derive(Default)]
struct Reads {
    contents: Vec<contents::Clause>,
    relations: Vec<Span>,
}

/// Whether the heads of the destination and its appositions named anything on the map.
#[derive(Default)]
pub(crate) struct HeadWords {
    pub matched: bool,
    pub unmatched: Vec<Span>,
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
            dest: Dest::default(),
            scope: Scope::default(),
            kinds: Kinds::default(),
        }
    }

    /// Runs `f` with `scope` as the head whose constraint is grounded, and gives back what `f`
    /// returned and the scope as `f` left it; the enclosing head's scope is restored after.
    fn scoped<R>(&mut self, scope: Scope, f: impl FnOnce(&mut Self) -> R) -> (R, Scope) {
        let outer = std::mem::replace(&mut self.scope, scope);
        let r = f(self);
        (r, std::mem::replace(&mut self.scope, outer))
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
        self.dest = Dest {
            ordinal: d.head.ordinal.as_ref().map(|o| o.1),
            has_order: has_order(d),
            excludes: excludes(d),
            origin: None,
            heading: std::iter::once(d)
                .chain(&d.appositions)
                .find_map(context::travel_in),
        };
        // "coming from X" anywhere in the phrase: grounded first, for every relation after it
        // (a second one is grounded from the first).
        for c in origins(d) {
            if let Relation::Origin { landmark } = &c.relation {
                if let Some(at) = self.origin(c, landmark) {
                    self.dest.origin = Some(at);
                }
            }
        }
        let node = self.description(d, None, false).0;
        let node = match (node, self.kinds.step.take()) {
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

    /// "the restroom next to E001, on its west side": an apposition that is only a side, said
    /// with a pronoun (RON `matching.landmark_pronouns`), is that side of the landmark `d` named
    /// last, as "west of E001"; `None` for any other apposition.
    fn side_of_landmark(&self, d: &Description, a: &Description) -> Option<Description> {
        let [c] = a.constraints.as_slice() else {
            return None;
        };
        let Relation::Region { direction, end } = &c.relation else {
            return None;
        };
        let pronouns = &self.e.rules.file.matching.landmark_pronouns;
        let said = crate::text::words(&c.phrase.text);
        if !a.head.is_empty()
            || !a.appositions.is_empty()
            || !said.iter().any(|w| listed(pronouns, w))
        {
            return None;
        }
        let landmark = d
            .constraints
            .iter()
            .flat_map(|c| c.relation.landmarks())
            .max_by_key(|l| l.span.end)?;
        let relation = Relation::Directional {
            angle: direction.angle,
            mode: if *end { DirMode::Inside } else { DirMode::Auto },
            count: None,
            landmark: Box::new(landmark.clone()),
            end: *end,
            wall: false,
        };
        let c = Constraint {
            relation,
            rule: format!("{} + matching.landmark_pronouns", c.rule),
            ..c.clone()
        };
        Some(Description {
            constraints: vec![c],
            ..a.clone()
        })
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
            .then(|| self.kinds.head.clone())
            .flatten();
        let mut factors: Vec<Node> = outer.into_iter().collect();
        let mut sorted = self.sort_constraints(d, nested);
        let clauses = std::mem::take(&mut sorted.clauses);
        let counts_from_reference = if nested {
            sorted
                .post
                .iter()
                .any(|c| matches!(c.relation, Relation::Order { .. }))
        } else {
            self.dest.has_order
        };
        let ordinal = self.head_ordinal(d, counts_from_reference);
        let (hard, ordinal_used) = self.apply_constraints(d, &mut sorted, ordinal, &mut factors);
        let prior = self.combine(d, factors, within);
        self.dummies(&d.head.dummies, "articles/fillers/dummies");
        // Unknown relations ("the spot with the microwaves") join the head's phrase (kinds.rs),
        // contents clauses its precise update (eval/contents.rs).
        let reads = Reads {
            relations: self.head_relations(d, &clauses),
            contents: clauses,
        };
        let phrase = !reads.relations.is_empty() || !reads.contents.is_empty();
        let (mut node, kinds) = if !d.head.is_empty() || !sorted.regions.is_empty() || phrase {
            self.head(d, &sorted.regions, prior, &hard, nested, reads)
        } else {
            (prior, Vec::new())
        };
        if !nested {
            self.note_kind(d, &kinds);
        }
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
            let of_landmark = self.side_of_landmark(d, a);
            let a = of_landmark.as_ref().unwrap_or(a);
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
    /// destination's own heads) which of its words named anything; with the kind terms its
    /// words named.
    fn head(
        &mut self,
        d: &Description,
        regions: &[(&Constraint, &DirWord)],
        prior: Option<Node>,
        hard: &[(Belief, Span, bool)],
        nested: bool,
        reads: Reads,
    ) -> (Option<Node>, Vec<Vec<(usize, f64)>>) {
        let read = self.rec.readings.len();
        let (node, said) = self.precise_reading(&d.head, regions, prior, true, reads);
        if d.head.ordinal.is_none() && d.head.count.is_none() {
            self.contradictions(&d.head, hard);
        }
        if !nested {
            // A head of the destination itself (or of an apposition): did its words name
            // anything on the map? Words that name nothing were not used (when no head names
            // anything, the answer is `no_match` instead).
            self.rec.destination_readings(read);
            for span in &said.unmatched {
                self.ignore(*span, "matches nothing on the map".to_string());
            }
            self.rec.heads.matched |= said.matched;
            self.rec.heads.unmatched.extend(said.unmatched);
        }
        (node, said.kinds)
    }

    /// The kind of place the destination's head names, for the kind step and for clauses with
    /// no head of their own.
    fn note_kind(&mut self, d: &Description, kinds: &[Vec<(usize, f64)>]) {
        if self.kinds.head.is_none() {
            self.kinds.head = relations::named_kind(&self.e.index, self.e.map.len(), kinds);
        }
        if self.kinds.step.is_none() && !kinds.is_empty() {
            let mask = relations::kind_mask(&self.e.index, self.e.map.len(), kinds);
            let span = d.head.span.unwrap_or(d.span);
            self.kinds.step = mask.map(|m| (m, span));
        }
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
        let robot = self
            .dest
            .origin
            .or(self.at.pose.map(|p| p.point()))
            .or(far_from);
        let last = self
            .scope
            .rank
            .filter(|&k| k < 0)
            .map(|k| k.unsigned_abs() as usize);
        let build = relations::Build {
            l: &l,
            pose: self.at.pose,
            robot,
            heading: self.dest.heading,
            ordinal: self.scope.ordinal.as_ref(),
            last,
        };
        let Some(relations::Built { rel, counted }) = relations::build(c, &cx, &build) else {
            return (None, floated);
        };
        if counted {
            self.scope.ordinal = None;
        }
        self.scope.used |= counted;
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

/// Whether the normalised `word` is one of the RON words `list`.
fn listed(list: &[String], word: &str) -> bool {
    list.iter().any(|g| crate::text::normalize_word(g) == word)
}

/// Whether `np` has words and each is one of the RON words `list` ("the block", "the row").
fn made_of(np: &NounPhrase, list: &[String]) -> bool {
    !np.words.is_empty()
        && np
            .words
            .iter()
            .all(|w| listed(list, &crate::text::normalize_word(&w.text)))
}
