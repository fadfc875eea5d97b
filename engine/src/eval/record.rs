//! The recorder: everything an evaluation writes down for the answer, in the order it happens.
//! The chain (the paper's modifier chain as the user reads it), the trace (one step per update,
//! with its inputs and its top areas), the words that matched nothing, the parts that changed
//! nothing and why, the constraints contradicted, and (when asked) each step's full belief.
//!
//! The evaluator only appends, through [`Recorder::push`], [`Recorder::dummy`] and
//! [`Recorder::ignore`]; a step's note is written when it is recorded. Two later passes are named
//! operations here, so the trace is never rewritten behind the recorder's back: a head's landmark
//! that was already unique ([`Recorder::note_last`]), and unknown relations that a phrase-level
//! match read after all (`phrase::Fill::forgive`, through [`Recorder::forgive`]), and the phrase
//! readings of the destination's own head ([`Recorder::destination_readings`]).

use beliefnav_grammar::{Span, Token};

use super::{HeadWords, StepInfo};
use crate::belief::Belief;
use crate::result::{ChainStep, Ignored, PhraseReading, Ranked, StepKind, TraceStep, Unsure};

pub(super) struct Recorder<'a> {
    input: &'a str,
    pub chain: Vec<ChainStep>,
    pub trace: Vec<TraceStep>,
    pub unmatched: Vec<String>,
    /// Whether the heads of the destination and its appositions named anything on the map.
    pub heads: HeadWords,
    /// Parts of the phrase that changed nothing, and why.
    pub ignored: Vec<Ignored>,
    /// Constraints no area the head names satisfies, with the head's text (also in `ignored`).
    pub contradicted: Vec<(Span, String)>,
    /// The kinds an unclear phrase came closest to (phrase-level matching), for the question.
    pub nearest_kinds: Vec<String>,
    /// Every phrase-level kind match, in order (for calibration).
    pub readings: Vec<PhraseReading>,
    /// The decided phrase matches that are not sure enough for `ok`.
    pub unsure: Vec<Unsure>,
    /// Each trace step's full belief, kept only when `Some` (for the SVG's step panels).
    pub step_beliefs: Option<Vec<Option<Belief>>>,
    /// The points of point relations ("three metres east of X"), by the span of their constraint.
    pub points: Vec<(Span, Vec<crate::relations::Placed>)>,
}

impl<'a> Recorder<'a> {
    pub fn new(input: &'a str, keep_steps: bool) -> Self {
        Recorder {
            input,
            chain: Vec::new(),
            trace: Vec::new(),
            unmatched: Vec::new(),
            heads: HeadWords::default(),
            ignored: Vec::new(),
            contradicted: Vec::new(),
            nearest_kinds: Vec::new(),
            readings: Vec::new(),
            unsure: Vec::new(),
            step_beliefs: keep_steps.then(Vec::new),
            points: Vec::new(),
        }
    }

    /// The phrase as the user wrote it.
    pub fn input(&self) -> &'a str {
        self.input
    }

    /// The user's words under `span`, trimmed.
    pub fn text(&self, span: Span) -> String {
        span.text(self.input).trim().to_string()
    }

    /// A chain entry for the words under `span`.
    pub fn chain_step(&self, kind: StepKind, span: Span, rule: String) -> ChainStep {
        ChainStep {
            text: self.text(span),
            span: [span.start, span.end],
            kind,
            rule,
        }
    }

    /// Records one update: its chain entry, the steps it started from, its belief (`top` its
    /// best areas, as the caller ranked them) and what it matched; returns its step number.
    pub fn push(
        &mut self,
        chain: ChainStep,
        inputs: Vec<usize>,
        b: Option<&Belief>,
        top: Vec<Ranked>,
        info: StepInfo,
    ) -> usize {
        self.chain.push(chain.clone());
        self.unmatched.extend(info.unmatched.iter().cloned());
        if let Some(kept) = &mut self.step_beliefs {
            kept.push(b.cloned())
        }
        self.trace.push(TraceStep {
            step: self.trace.len(),
            chain,
            inputs,
            words: info.words,
            unmatched: info.unmatched,
            note: info.note,
            top,
        });
        self.trace.len() - 1
    }

    /// An identity update (an article, a filler, a dummy word): in the chain, not in the trace.
    pub fn dummy(&mut self, span: Span, rule: String) {
        self.chain.push(ChainStep {
            text: self.text(span),
            span: [span.start, span.end],
            kind: StepKind::Dummy,
            rule,
        });
    }

    /// The dummy words `tokens`, each under `rule[word]`.
    pub fn dummies(&mut self, tokens: &[Token], rule: &str) {
        for t in tokens {
            self.dummy(t.span, format!("{rule}[{:?}]", t.text));
        }
    }

    /// A part of the phrase that changed nothing, and why.
    pub fn ignore(&mut self, span: Span, reason: String) {
        self.ignored.push(Ignored {
            text: self.text(span),
            span: [span.start, span.end],
            reason,
        });
    }

    /// Gives the last step `note` unless it has one: what the evaluator learnt about a step only
    /// once it was recorded.
    pub fn note_last(&mut self, note: &str) {
        if let Some(t) = self.trace.last_mut() {
            t.note.get_or_insert_with(|| note.to_string());
        }
    }

    /// Unknown relations a phrase-level match read with the head leave `ignored`, and their
    /// steps say where they went.
    pub fn forgive(&mut self, fill: &super::phrase::Fill) {
        fill.forgive(&mut self.ignored, &mut self.trace);
    }

    /// A phrase-level match: its reading, the answer's doubt when it was decided but not sure,
    /// and for an unclear phrase the kinds it came closest to (the question names them).
    pub fn read_phrase(&mut self, fill: &super::phrase::Fill) {
        self.readings.push(fill.reading.clone());
        self.unsure.extend(fill.unsure.clone());
        if fill.unclear {
            self.nearest_kinds = fill
                .word
                .matched
                .iter()
                .take(3)
                .map(|m| m.0.clone())
                .collect();
        }
    }

    /// The readings from the `from`-th on were of the destination's own head.
    pub fn destination_readings(&mut self, from: usize) {
        for r in self.readings.iter_mut().skip(from) {
            r.destination = true;
        }
    }
}
