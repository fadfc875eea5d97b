//! Shared helpers of the grammar tests: the default vocabulary, a compiled grammar, and
//! accessors for the parsed tree.
#![allow(dead_code, unused_macros)]

use std::sync::OnceLock;

use beliefnav_grammar::{
    Command, Constraint, Description, Grammar, ParseError, Relation, Span, Vocabulary,
};
use serde::Deserialize;

const RULES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../rules/default.ron");

#[derive(Deserialize)]
struct R {
    vocabulary: Vocabulary,
}

pub fn vocabulary() -> Vocabulary {
    let text = std::fs::read_to_string(RULES).expect("rules/default.ron is readable");
    ron::from_str::<R>(&text)
        .expect("the vocabulary of rules/default.ron deserializes")
        .vocabulary
}

pub fn grammar() -> &'static Grammar {
    static G: OnceLock<Grammar> = OnceLock::new();
    G.get_or_init(|| Grammar::compile(vocabulary()).expect("the default vocabulary compiles"))
}

pub fn parse(input: &str) -> Command {
    grammar()
        .parse(input)
        .unwrap_or_else(|e| panic!("{input:?} does not parse: {e:?}"))
}

pub fn fail(input: &str) -> ParseError {
    match grammar().parse(input) {
        Ok(c) => panic!("{input:?} parses but should not: {c:#?}"),
        Err(e) => e,
    }
}

/// The error's span as a byte range.
pub fn span_of(e: &ParseError) -> (usize, usize) {
    (e.span.offset(), e.span.offset() + e.span.len())
}

/// The text a span covers, checked against the input (a bad span panics here, not later).
pub fn at(input: &str, s: Span) -> &str {
    input
        .get(s.start..s.end)
        .unwrap_or_else(|| panic!("span {s:?} is not a slice of {input:?}"))
}

pub fn words(d: &Description) -> Vec<&str> {
    d.head.words.iter().map(|w| w.text.as_str()).collect()
}

pub fn landmark(c: &Constraint) -> &Description {
    // `Relation::landmarks` lists across's landmark before the corridor crossed.
    // "between the stairs" (one plural landmark) has no single one either.
    match (c.relation.landmarks().as_slice(), &c.relation) {
        (_, Relation::Between { .. }) => panic!("no single landmark in {:?}", c.relation),
        ([l], _) | ([l, _], Relation::Across { .. }) => l,
        (_, r) => panic!("no single landmark in {r:?}"),
    }
}

/// `head!("phrase" => ["content", "words"])`: the destination's head words, no constraints.
macro_rules! head {
    ($input:expr => [$($w:expr),*]) => {{
        let c = parse($input);
        assert_eq!(words(&c.destination), vec![$($w),*] as Vec<&str>, "{:?}: {:#?}", $input, c.destination);
        assert!(c.destination.constraints.is_empty(), "{:?}: {:#?}", $input, c.destination.constraints);
        c
    }};
}
