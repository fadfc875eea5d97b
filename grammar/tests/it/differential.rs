//! The parser held to recorded outputs: every phrase of `fixtures/phrases.jsonl` (the test
//! sources' phrases, the dev sets, the fuzz corpora and phrases spliced from them) parses to
//! exactly the tree, or fails with exactly the error, recorded in `fixtures/parses.jsonl`.
//!
//! The record was made with the grammar compiled by pest_meta and run by pest_vm, before the
//! vocabulary stopped being compiled into the grammar; a change of parser must not change a
//! single answer. A deliberate change of the grammar re-records it:
//! `BELIEFNAV_BLESS=1 cargo test -p beliefnav-grammar --test it differential`, and the diff of
//! `parses.jsonl` goes into the commit with the reason.

use crate::common;

use common::grammar;
use serde_json::{json, Value};

const PHRASES: &str = include_str!("../fixtures/phrases.jsonl");
const RECORD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/parses.jsonl");

fn outcome(phrase: &str) -> Value {
    match grammar().parse(phrase) {
        Ok(c) => json!({ "input": phrase, "parse": c }),
        Err(e) => json!({
            "input": phrase,
            "error": {
                "message": e.message,
                "label": e.label,
                "help": e.help,
                "span": [e.span.offset(), e.span.len()],
            },
        }),
    }
}

#[test]
fn every_recorded_phrase_parses_as_recorded() {
    let phrases: Vec<String> = PHRASES
        .lines()
        .map(|l| serde_json::from_str(l).expect("phrases.jsonl holds JSON strings"))
        .collect();
    assert!(phrases.len() > 4000, "the phrase set is complete");
    let now: Vec<Value> = phrases.iter().map(|p| outcome(p)).collect();
    if std::env::var_os("BELIEFNAV_BLESS").is_some() {
        let text: String = now.iter().map(|v| format!("{v}\n")).collect();
        std::fs::write(RECORD, text).expect("the record is writable");
        return;
    }
    let record = std::fs::read_to_string(RECORD).expect("tests/fixtures/parses.jsonl exists");
    let recorded: Vec<Value> = record
        .lines()
        .map(|l| serde_json::from_str(l).expect("parses.jsonl holds JSON"))
        .collect();
    assert_eq!(recorded.len(), now.len(), "one record per phrase");
    let differ: Vec<String> = recorded
        .iter()
        .zip(&now)
        .filter(|(r, n)| r != n)
        .map(|(r, n)| format!("recorded: {r}\n     now: {n}"))
        .collect();
    assert!(
        differ.is_empty(),
        "{} of {} phrases parse differently; the first:\n{}",
        differ.len(),
        now.len(),
        differ
            .iter()
            .take(5)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
    let parsed = now.iter().filter(|v| v.get("parse").is_some()).count();
    assert!(
        parsed * 2 > now.len(),
        "most recorded phrases parse ({parsed})"
    );
}
