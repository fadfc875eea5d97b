//! Runs the structural grammar, compiled once at build time (`build.rs`), over one input.
//!
//! The rules and their expressions are static tables; a rule is called by index, not looked up
//! by name. A vocabulary class (`K_PROX`...) is not an expression: the [`Lattice`] of the input
//! says where its longest phrase ends, and the class matches exactly that far. Everything else
//! goes through pest's own [`ParserState`], so the pairs, the atomicity and the error positions
//! are those pest_vm gave when the classes were compiled into the grammar.

use pest::error::Error;
use pest::iterators::Pairs;
use pest::{Atomicity, ParseResult, ParserState};

use crate::lexer::Lattice;

// The VM runs every form pest's optimizer produces for the rule types and expressions the
// structure may use, so an edit of phrase.pest needs no change here; some are unused today.
/// How a rule makes pairs, as pest's rule types (`_{}`, `@{}`, `${}`, `!{}`).
#[derive(Clone, Copy)]
#[allow(dead_code)]
pub(crate) enum Ty {
    Normal,
    Silent,
    Atomic,
    CompoundAtomic,
    NonAtomic,
}

pub(crate) struct RuleDef {
    pub name: &'static str,
    pub ty: Ty,
    /// Index of the rule's expression in [`NODES`].
    pub expr: usize,
}

/// The builtin rules the structure calls.
#[derive(Clone, Copy)]
#[allow(clippy::upper_case_acronyms, non_camel_case_types, dead_code)]
pub(crate) enum Builtin {
    ANY,
    SOI,
    EOI,
    ASCII_DIGIT,
    ASCII_ALPHA,
    ASCII_ALPHANUMERIC,
}

/// One expression of pest's optimized form; children are indices into [`NODES`].
#[derive(Clone, Copy)]
#[allow(dead_code)]
pub(crate) enum Node {
    Str(&'static str),
    Insens(&'static str),
    Range(char, char),
    Rule(usize),
    /// A vocabulary class, by its index in [`CLASS_RULES`].
    Class(usize),
    Builtin(Builtin),
    PosPred(usize),
    NegPred(usize),
    Seq(usize, usize),
    Choice(usize, usize),
    Opt(usize),
    Rep(usize),
    Skip(&'static [&'static str]),
    RestoreOnErr(usize),
}

include!(concat!(env!("OUT_DIR"), "/structure.rs"));

type State<'i> = Box<ParserState<'i, &'static str>>;

/// The index of the rule named `name`.
pub(crate) fn rule_index(name: &str) -> Option<usize> {
    RULES.iter().position(|r| r.name == name)
}

/// One run of the structure over `text`, whose class matches `lattice` holds.
pub(crate) struct Run<'i, 'l> {
    pub text: &'i str,
    pub lattice: &'l Lattice<'l>,
}

impl<'i> Run<'i, '_> {
    /// Parses `text` from the rule `start` (an index from [`rule_index`]).
    pub fn parse(&self, start: usize) -> Result<Pairs<'i, &'static str>, Error<&'static str>> {
        pest::state(self.text, |state| self.rule(start, state))
    }

    fn rule(&self, r: usize, state: State<'i>) -> ParseResult<State<'i>> {
        let state = state.check_stack_limit()?;
        let def = &RULES[r];
        let body = def.expr;
        match def.ty {
            Ty::Normal => state.rule(def.name, |s| self.expr(body, s)),
            Ty::Silent => self.expr(body, state),
            Ty::Atomic => state.rule(def.name, |s| {
                s.atomic(Atomicity::Atomic, |s| self.expr(body, s))
            }),
            Ty::CompoundAtomic => state.atomic(Atomicity::CompoundAtomic, |s| {
                s.rule(def.name, |s| self.expr(body, s))
            }),
            Ty::NonAtomic => state.atomic(Atomicity::NonAtomic, |s| {
                s.rule(def.name, |s| self.expr(body, s))
            }),
        }
    }

    /// A class is an atomic rule: one pair, matching its longest phrase at this position.
    fn class(&self, class: usize, state: State<'i>) -> ParseResult<State<'i>> {
        let pos = state.position().pos();
        let end = self.lattice.end(class, pos, self.text);
        state.rule(CLASS_RULES[class], |s| {
            s.atomic(Atomicity::Atomic, |s| match end {
                Some(end) => s.match_string(&self.text[pos..end]),
                None => Err(s),
            })
        })
    }

    // pest's `match_range` includes both ends, so `'0'..'9'` is every digit.
    #[allow(clippy::almost_complete_range)]
    fn builtin(&self, b: Builtin, state: State<'i>) -> ParseResult<State<'i>> {
        match b {
            Builtin::ANY => state.skip(1),
            Builtin::SOI => state.start_of_input(),
            Builtin::EOI => state.rule("EOI", |s| s.end_of_input()),
            Builtin::ASCII_DIGIT => state.match_range('0'..'9'),
            Builtin::ASCII_ALPHA => state
                .match_range('a'..'z')
                .or_else(|s| s.match_range('A'..'Z')),
            Builtin::ASCII_ALPHANUMERIC => state
                .match_range('a'..'z')
                .or_else(|s| s.match_range('A'..'Z'))
                .or_else(|s| s.match_range('0'..'9')),
        }
    }

    // The structure has no WHITESPACE or COMMENT rule (build.rs refuses them), so pest's
    // implicit skipping between the parts of a sequence or a repetition is nothing; the
    // `sequence` wrappers stay, as they restore the position and the pairs on failure.
    fn expr(&self, n: usize, state: State<'i>) -> ParseResult<State<'i>> {
        let state = state.check_stack_limit()?;
        match NODES[n] {
            Node::Str(s) => state.match_string(s),
            Node::Insens(s) => state.match_insensitive(s),
            Node::Range(a, b) => state.match_range(a..b),
            Node::Rule(r) => self.rule(r, state),
            Node::Class(c) => self.class(c, state),
            Node::Builtin(b) => self.builtin(b, state),
            Node::PosPred(e) => state.lookahead(true, |s| self.expr(e, s)),
            Node::NegPred(e) => state.lookahead(false, |s| self.expr(e, s)),
            Node::Seq(a, b) => state.sequence(|s| self.expr(a, s).and_then(|s| self.expr(b, s))),
            Node::Choice(a, b) => self.expr(a, state).or_else(|s| self.expr(b, s)),
            Node::Opt(e) => state.optional(|s| self.expr(e, s)),
            Node::Rep(e) => state.sequence(|s| {
                s.optional(|s| {
                    self.expr(e, s)
                        .and_then(|s| s.repeat(|s| s.sequence(|s| self.expr(e, s))))
                })
            }),
            Node::Skip(strings) => state.skip_until(strings),
            Node::RestoreOnErr(e) => state.restore_on_err(|s| self.expr(e, s)),
        }
    }
}
