//! Parse errors (span, message, help) and properties: the parser never panics and every span
//! it returns is a slice of the input.

use crate::common;

use std::sync::OnceLock;

use beliefnav_grammar::{Constraint, Description, Relation, Unknown};
use common::*;
use proptest::prelude::*;

#[test]
fn empty_phrase_is_an_error_with_help() {
    for input in ["", "   ", " , "] {
        let e = fail(input);
        assert!(e.help.is_some(), "{input:?}: no help");
        let (s, end) = span_of(&e);
        assert!(s <= end && end <= input.len(), "{input:?}: span {s}..{end}");
    }
}

#[test]
fn too_long_phrase_is_an_error_with_help() {
    let max = vocabulary().max_phrase_chars;
    let input = "the kitchen ".repeat(max / 12 + 2);
    assert!(input.chars().count() > max);
    let e = fail(&input);
    assert!(e.message.contains(&max.to_string()), "{}", e.message);
    assert!(e.help.is_some());
    // Exactly at the limit is accepted (if it parses at all it must not be rejected as too long).
    let ok = format!(
        "{}{}",
        "x".repeat(max - "the kitchen".len() - 1),
        " the kitchen"
    );
    assert_eq!(ok.chars().count(), max);
    if let Err(e) = grammar().parse(&ok) {
        assert!(!e.message.contains("at most"), "{}", e.message);
    }
}

/// The relation a phrase cut short ends with: no place, reported, its words kept.
fn cut_short(input: &str) -> Constraint {
    let c = parse(input);
    let mut all: Vec<&Constraint> = c.destination.constraints.iter().collect();
    all.extend(
        c.destination
            .appositions
            .iter()
            .flat_map(|a| &a.constraints),
    );
    let last = all
        .last()
        .copied()
        .unwrap_or_else(|| panic!("{input:?}: no relation"));
    assert!(
        matches!(
            last.relation,
            Relation::Unknown {
                landmark: None,
                why: Unknown::NoPlace
            }
        ),
        "{input:?}: {last:#?}"
    );
    last.clone()
}

#[test]
fn a_relation_cut_short_is_a_relation_with_no_place_not_an_error() {
    // A person's sentence is no parse error (issue 23): the words before it read, and the
    // relation is reported as having no place (the answer asks, `partial`).
    for (input, phrase, rule) in [
        ("the room next to", "next to", "proximity[\"next to\"]"),
        ("the room next to ", "next to", "proximity[\"next to\"]"),
        ("the meeting room near", "near", "proximity[\"near\"]"),
        (
            "the kitchen near the",
            "near the",
            "proximity[\"near the\"]",
        ),
        (
            "the room north of the",
            "north of the",
            "directions[\"north of the\"]",
        ),
        (
            "the office farthest from",
            "farthest from",
            "superlatives[\"farthest from\"]",
        ),
    ] {
        let c = cut_short(input);
        assert_eq!(at(input, c.phrase.span), phrase, "{input:?}");
        assert_eq!(c.rule, rule, "{input:?}");
        assert!(!words(&parse(input).destination).is_empty(), "{input:?}");
    }
}

#[test]
fn between_with_a_dangling_and_is_cut_short() {
    let input = "the area between yosemite and";
    let c = cut_short(input);
    assert_eq!(at(input, c.span), "between yosemite and");
    assert_eq!(words(&parse(input).destination), ["area"]);
}

// ── properties ──────────────────────────────────────────────────────────────────────────────

fn check_spans(input: &str, d: &Description) {
    at(input, d.span);
    for w in d.head.words.iter().chain(&d.head.dummies) {
        at(input, w.span);
    }
    for c in &d.constraints {
        at(input, c.span);
        at(input, c.phrase.span);
        match &c.relation {
            Relation::Between { first, second } => {
                check_spans(input, first);
                if let Some(second) = second {
                    check_spans(input, second);
                }
            }
            Relation::Region { direction, .. } => {
                at(input, direction.token.span);
            }
            Relation::Place { landmarks, .. } => {
                for l in landmarks {
                    check_spans(input, l);
                }
            }
            Relation::Unknown { landmark: None, .. }
            | Relation::Level { .. }
            | Relation::Egocentric { .. }
            | Relation::Travel { .. } => {}
            _ => check_spans(input, landmark(c)),
        }
    }
    for a in &d.appositions {
        check_spans(input, a);
    }
}

fn check(input: &str) {
    match grammar().parse(input) {
        Ok(c) => {
            assert_eq!(c.input, input);
            check_spans(input, &c.destination);
        }
        Err(e) => {
            let (s, end) = span_of(&e);
            assert!(
                s <= end && end <= input.len(),
                "{input:?}: error span {s}..{end}"
            );
            assert!(
                input.is_char_boundary(s) && input.is_char_boundary(end),
                "{input:?}: error span {s}..{end} splits a character"
            );
        }
    }
}

fn vocabulary_words() -> &'static [String] {
    static W: OnceLock<Vec<String>> = OnceLock::new();
    W.get_or_init(all_vocabulary_words)
}

fn all_vocabulary_words() -> Vec<String> {
    let v = vocabulary();
    let mut out: Vec<String> = [
        &v.politeness,
        &v.verbs,
        &v.objects,
        &v.particles,
        &v.fillers,
        &v.articles,
        &v.dummies,
        &v.clause_openers,
        &v.conjunctions,
        &v.across,
        &v.between,
        &v.containment,
        &v.direction_links,
    ]
    .into_iter()
    .flatten()
    .cloned()
    .collect();
    out.extend(
        v.proximity
            .keys()
            .chain(v.directions.keys())
            .chain(v.direction_prefixes.keys())
            .chain(v.direction_nouns.keys())
            .chain(v.directional_prepositions.keys())
            .chain(v.sizes.keys())
            .cloned(),
    );
    out.extend(
        [
            "kitchen", "room", "124", "100.1", "men’s", ",", ";", "-", ".", "«", "é",
        ]
        .map(String::from),
    );
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn never_panics_on_arbitrary_strings(input in "\\PC{0,80}") {
        check(&input);
    }

    #[test]
    fn never_panics_on_arbitrary_bytes_as_text(input in any::<String>()) {
        check(&input);
    }

    #[test]
    fn never_panics_on_vocabulary_sequences(picks in proptest::collection::vec(any::<proptest::sample::Index>(), 0..14), seps in proptest::collection::vec(prop_oneof![Just(" "), Just(", "), Just("-"), Just("  ")], 14)) {
        let vocab = vocabulary_words();
        let mut input = String::new();
        for (k, p) in picks.iter().enumerate() {
            if k > 0 {
                input.push_str(seps[k]);
            }
            input.push_str(&vocab[p.index(vocab.len())]);
        }
        check(&input);
    }

    /// A person's sentence is never a parse error: any words of the vocabulary and of English,
    /// in any order, that end on a place parse to a command (what does not read is kept as an
    /// unread beginning or end, reported as not understood). Only a phrase over a limit is
    /// refused.
    #[test]
    fn words_that_end_on_a_place_always_parse(picks in proptest::collection::vec(any::<proptest::sample::Index>(), 0..10), english in proptest::collection::vec(any::<proptest::sample::Index>(), 10), mix in proptest::collection::vec(any::<bool>(), 10)) {
        let input = format!("{} the kitchen", sentence(&picks, &english, &mix));
        only_limits_refuse(input.trim_start())?;
    }

    /// ...nor is one cut short, whatever its last word: a relation with no place after it is
    /// kept as such (and reported).
    #[test]
    fn words_cut_short_anywhere_parse(picks in proptest::collection::vec(any::<proptest::sample::Index>(), 1..10), english in proptest::collection::vec(any::<proptest::sample::Index>(), 10), mix in proptest::collection::vec(any::<bool>(), 10)) {
        only_limits_refuse(&format!("the kitchen {}", sentence(&picks, &english, &mix)))?;
    }
}

/// Words of the vocabulary (`mix` true) and of English, one per pick, joined by spaces.
fn sentence(
    picks: &[proptest::sample::Index],
    english: &[proptest::sample::Index],
    mix: &[bool],
) -> String {
    const ENGLISH: &[&str] = &[
        "sitting",
        "by",
        "itself",
        "my",
        "colleague",
        "said",
        "yesterday",
        "parcels",
        "quickly",
        "hmm",
        "so",
        "well",
        "there",
        "thing",
        "we",
        "talked",
        "about",
        "and",
        "the",
        "a",
        "of",
        "which",
        "is",
        "really",
        "nice",
        "i",
        "think",
        "yes",
        "no",
        "why",
    ];
    let vocab = vocabulary_words();
    let words: Vec<&str> = picks
        .iter()
        .zip(english)
        .zip(mix)
        .map(|((p, e), &m)| {
            if m {
                vocab[p.index(vocab.len())].as_str()
            } else {
                ENGLISH[e.index(ENGLISH.len())]
            }
        })
        .collect();
    words.join(" ")
}

/// `input` parses, or is refused only for a limit (its length, its tangle).
fn only_limits_refuse(input: &str) -> Result<(), TestCaseError> {
    match grammar().parse(input) {
        Ok(c) => check_spans(input, &c.destination),
        Err(e) => prop_assert!(
            e.message.contains("at most") || e.message.contains("too tangled"),
            "{input:?}: {}",
            e.message
        ),
    }
    Ok(())
}

#[test]
fn too_many_relations_is_an_error_not_a_slow_parse() {
    // Nested relations cost the PEG parser more than linear time: refused with a clear limit.
    let phrase = format!("{}the kitchen", "between ".repeat(40));
    let e = grammar().parse(&phrase).unwrap_err();
    assert!(e.message.contains("40 relation words"), "{}", e.message);
    assert!(e
        .help
        .as_deref()
        .unwrap_or("")
        .contains("vocabulary.max_relations"));
    // A long but ordinary phrase is within the limit.
    let ok = "the meeting room next to the kitchen, south of the lobby, between the lab and the \
              library, across the hall from 124, not the one by the stairs";
    assert!(grammar().parse(ok).is_ok());
}

/// Descriptions in a parsed tree, itself included.
fn descriptions(d: &beliefnav_grammar::Description) -> usize {
    let mut n = 1;
    for c in &d.constraints {
        n += match &c.relation {
            Relation::Between { first, second } => {
                descriptions(first) + second.as_deref().map_or(0, descriptions)
            }
            Relation::Proximity { landmark, .. } | Relation::Directional { landmark, .. } => {
                descriptions(landmark)
            }
            _ => 0,
        };
    }
    n + d.appositions.iter().map(descriptions).sum::<usize>()
}

#[test]
fn nested_plural_betweens_grow_the_tree_linearly() {
    // "between between ... the kitchen": one plural landmark per "between", not two copies of
    // it (which doubled the tree, and the work of grounding it, at each level).
    for n in [1usize, 6, 11] {
        let phrase = format!("{}the kitchen", "between ".repeat(n));
        let d = grammar().parse(&phrase).unwrap().destination;
        assert_eq!(descriptions(&d), n + 1, "{phrase}");
    }
}

#[test]
fn a_sentence_that_cannot_be_read_on_keeps_its_readable_beginning() {
    // A person's sentence is no parse error: what reads is the destination, the rest is
    // reported (the evaluator lists it as ignored, so the answer is never `ok`).
    let input = "the office next to the kitchen, not which one but the next";
    let c = parse(input);
    assert_eq!(words(&c.destination), ["office"]);
    assert_eq!(
        landmark(&c.destination.constraints[0]).head.words[0].text,
        "kitchen"
    );
    let unread = c.unread.expect("the rest is kept");
    assert_eq!(at(input, unread.span), "not which one but the next");
    assert_eq!(unread.text, "not which one but the next");
    // A phrase that reads to its end has nothing unread...
    assert!(parse("the office next to the kitchen").unread.is_none());
    // ...and one cut short ends in a relation with no place.
    cut_short("the office next to the kitchen and north of the");
}

#[test]
fn a_sentence_whose_first_words_cannot_be_read_is_read_from_the_next_word() {
    // "which are" is no opener of the rules: the rest reads, and the first word is kept to be
    // reported (the evaluator lists it as ignored, so the answer is never `ok`).
    let input = "which are the toilets at the west end of the hallway";
    let c = parse(input);
    let skipped = c.skipped.expect("the beginning is kept");
    assert_eq!(at(input, skipped.span), "which");
    assert_eq!(skipped.text, "which");
    assert_eq!(words(&c.destination), ["toilets"]);
    // Both ends at once: a beginning and an end that do not read.
    let input = "and the office next to the kitchen, not which one but the next";
    let c = parse(input);
    assert_eq!(at(input, c.skipped.expect("beginning").span), "and");
    assert_eq!(c.unread.expect("end").text, "not which one but the next");
    assert_eq!(words(&c.destination), ["office"]);
    // A phrase that reads from its first word skips nothing...
    assert!(parse("the toilets at the west end").skipped.is_none());
    // ...and a phrase cut short ends in a relation with no place.
    cut_short("where is the room next to");
}

#[test]
fn an_error_shows_no_terminal_escape_that_was_typed() {
    use miette::{GraphicalReportHandler, GraphicalTheme};
    let max = vocabulary().max_phrase_chars;
    let input = format!("the \u{202e}room \u{1b}[31m {}", "x".repeat(max));
    let input = input.as_str();
    let e = fail(input);
    let mut out = String::new();
    GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor())
        .render_report(&mut out, &e)
        .unwrap();
    assert!(
        !out.contains('\u{1b}') && !out.contains('\u{202e}'),
        "{out:?}"
    );
    // The label still points at the same bytes of what was typed.
    let (start, end) = span_of(&e);
    assert!(
        input.is_char_boundary(start) && input.is_char_boundary(end),
        "{start}..{end}"
    );
}

#[test]
fn a_tangle_of_short_words_is_refused_within_a_bounded_number_of_steps() {
    // Found by the grammar fuzzer: each added "to" multiplied the readings tried (0.18 s for
    // these 158 bytes in a release build, 15 s under the fuzzer). The parse stops at
    // `vocabulary.max_parse_calls` and says so.
    let input = ";e-u--53333\u{3},------\u{b}\u{0}\u{0}  in\t\u{0}[\u{0}\u{0}eae g ro o\u{0}\u{0}\u{0}te pr to! to\rkin\r\r\r\r\r\rto  to\r\r\r\r\r\r\ryo  to\r\r\r\r\r\rto  to\r\r\r\r\r\r\ryo  to\r\r\r\rw the of to\rkin\r\r\r\r\r\rtg  to\u{0}em near, t\u{fffd}\u{fffd}\u{fffd}\u{5}\u{fffd}e";
    let e = fail(input);
    assert!(e.message.contains("too tangled"), "{}", e.message);
    assert!(
        e.help
            .as_deref()
            .is_some_and(|h| h.contains("max_parse_calls")),
        "{:?}",
        e.help
    );
    // A long phrase people say stays far below the limit.
    parse("could you please head over to the small phone booth right next to the kitchen on the north side of the main corridor, the one across from the lobby and not far from the west exit");
}
