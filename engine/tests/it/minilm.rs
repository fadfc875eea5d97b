//! The minilm matcher with the real all-MiniLM-L6-v2 model (no mock): run
//! `scripts/fetch-model.sh` once before these tests.
#![cfg(feature = "minilm")]

use std::path::{Path, PathBuf};

use beliefnav_engine::map::Map;
use beliefnav_engine::result::{Grounding, Status};
use beliefnav_engine::rules::Rules;
use beliefnav_engine::{Engine, EngineError, MatcherChoice};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn rules() -> std::sync::Arc<Rules> {
    crate::common::rules()
}

fn office(rules: &Rules) -> Map {
    Map::load(format!("{ROOT}/maps/office.ron").as_ref(), &rules.file.map).unwrap()
}

/// A minilm engine on the office map with its disk cache in `cache`.
fn minilm(cache: &Path) -> Engine {
    let rules = rules();
    let map = office(&rules);
    let choice = MatcherChoice::MiniLm {
        model_dir: None,
        cache_dir: Some(cache.to_path_buf()),
    };
    Engine::build(map, rules, choice)
        .unwrap_or_else(|e| panic!("{e}: run scripts/fetch-model.sh first ({e:?})"))
}

fn lexical() -> Engine {
    let rules = rules();
    let map = office(&rules);
    Engine::build(map, rules, MatcherChoice::Lexical).unwrap()
}

/// A lexical engine whose rules list no contents: "urinal" is in the restroom's list
/// (eval/contents.rs reads it lexically), and these tests hold the word matcher alone.
fn without_contents() -> Engine {
    let mut rules = (*rules()).clone();
    rules.file.kinds.contents.clear();
    let map = office(&rules);
    Engine::build(map, rules, MatcherChoice::Lexical).unwrap()
}

/// What the precise steps of `g` matched for `word`.
fn matched<'g>(g: &'g Grounding, word: &str) -> Vec<&'g (String, f64)> {
    g.trace
        .iter()
        .flat_map(|t| &t.words)
        .filter(|w| w.word == word)
        .flat_map(|w| &w.matched)
        .collect()
}

fn in_synonyms(rules: &Rules, word: &str) -> bool {
    rules
        .file
        .synonyms
        .iter()
        .flatten()
        .any(|p| p.split_whitespace().any(|w| w.eq_ignore_ascii_case(word)))
}

#[test]
fn words_outside_the_synonyms_match_only_by_embedding() {
    let rules = rules();
    // Neither word is a synonym nor a typo of an office word: only meaning links them.
    for w in ["urinal", "passageway"] {
        assert!(
            !in_synonyms(&rules, w),
            "{w} is in rules/default.ron synonyms; pick another word"
        );
    }
    let lambda = rules.file.matching.lambda;
    let cache = tempfile::tempdir().unwrap();
    let (lex, emb) = (without_contents(), minilm(cache.path()));

    let g = lex.ground("the urinal").unwrap();
    assert_eq!(g.status, Status::NoMatch, "{g:?}");
    assert_eq!(g.unmatched, ["urinal"]);

    let g = emb.ground("the urinal").unwrap();
    assert_eq!(g.matcher, "minilm");
    assert!(g.unmatched.is_empty(), "{:?}", g.unmatched);
    let m = matched(&g, "urinal");
    assert_eq!(
        m.first().map(|m| m.0.as_str()),
        Some("restroom"),
        "trace shows the embedding match: {m:?}"
    );
    assert!(m.iter().all(|(_, s)| *s >= lambda && *s < 1.0), "{m:?}");
    let top: Vec<&str> = g.top.iter().map(|r| r.id.as_str()).collect();
    assert_eq!(&top[..2], ["wc-m", "wc-w"].as_slice(), "{top:?}");

    let g = lex.ground("the passageway").unwrap();
    assert_eq!(g.status, Status::NoMatch);
    let g = emb.ground("the passageway").unwrap();
    let goal = g.goal.as_ref().expect("a corridor");
    let area = &emb.map.areas[emb.map.index_of(&goal.id).unwrap()];
    assert_eq!(area.category, "corridor", "{goal:?}");
    assert!(matched(&g, "passageway")
        .iter()
        .any(|(t, _)| t == "corridor"));
}

#[test]
fn exact_words_and_typos_behave_as_lexical() {
    let cache = tempfile::tempdir().unwrap();
    let (lex, emb) = (lexical(), minilm(cache.path()));
    for phrase in [
        "go to room 124",
        "the yosemite room",
        "the classrom near the kitchen",
        "the printer in working area 306",
    ] {
        let (a, b) = (lex.ground(phrase).unwrap(), emb.ground(phrase).unwrap());
        assert_eq!(a.goal.map(|g| g.id), b.goal.map(|g| g.id), "{phrase}");
    }
    // An exact term is the whole answer, with no embedding neighbours.
    let t = emb.index.get("kitchen").unwrap();
    assert_eq!(emb.matcher.similar("kitchen", &emb.index), vec![(t, 1.0)]);
}

#[test]
fn numbers_never_match_by_embedding() {
    let cache = tempfile::tempdir().unwrap();
    let e = minilm(cache.path());
    // No number or id of the map is near any other: "3051" is not "305", "999" is nothing.
    let numeric: Vec<&String> = e
        .index
        .terms
        .iter()
        .filter(|t| beliefnav_engine::matcher::is_numeric(t))
        .collect();
    assert!(numeric.len() > 10);
    for t in numeric {
        let other = format!("{t}9");
        if e.index.get(&other).is_none() {
            assert_eq!(e.matcher.similar(&other, &e.index), vec![], "{other}");
        }
    }
    assert_eq!(e.matcher.similar("999", &e.index), vec![]);
    let g = e.ground("go to 999").unwrap();
    assert_eq!(g.status, Status::NoMatch);
    assert_eq!(g.unmatched, ["999"]);
    // "room" matches, "999" matches nothing (it is reported, not matched to 124 or 305).
    let g = e.ground("room 999").unwrap();
    assert!(matched(&g, "999").is_empty());
    assert_eq!(g.unmatched, ["999"]);
    assert_eq!(
        e.ground("working area 305").unwrap().goal.unwrap().id,
        "305"
    );
    assert_eq!(
        e.matcher.embed_stats().words_embedded,
        0,
        "numbers never reach the model"
    );
}

#[test]
fn a_second_build_reads_the_map_from_the_disk_cache() {
    let cache = tempfile::tempdir().unwrap();
    let first = minilm(cache.path()).matcher.embed_stats();
    assert!(first.map_terms > 20, "{first:?}");
    assert_eq!(first.map_embedded, first.map_terms, "{first:?}");

    let e = minilm(cache.path());
    let second = e.matcher.embed_stats();
    assert_eq!(second.map_terms, first.map_terms);
    assert_eq!(
        second.map_embedded, 0,
        "same map, same model: nothing embedded again"
    );

    // Query words are embedded once per process.
    e.ground("the urinal").unwrap();
    e.ground("the urinal near the kitchen").unwrap();
    assert_eq!(e.matcher.embed_stats().words_embedded, 1);

    // Another map content misses the cache (the key is the content, not the file name).
    let rules = rules();
    let mut map = office(&rules);
    map.areas[0].name = Some("north passage corridor".into());
    let choice = MatcherChoice::MiniLm {
        model_dir: None,
        cache_dir: Some(cache.path().to_path_buf()),
    };
    let third = Engine::build(map, rules, choice)
        .unwrap()
        .matcher
        .embed_stats();
    assert!(third.map_embedded > 0, "{third:?}");
}

#[test]
fn a_missing_model_folder_says_how_to_fetch_it() {
    let dir = tempfile::tempdir().unwrap();
    let missing: PathBuf = dir.path().join("no-model-here");
    let rules = rules();
    let map = office(&rules);
    let choice = MatcherChoice::MiniLm {
        model_dir: Some(missing.clone()),
        cache_dir: Some(dir.path().into()),
    };
    let err = match Engine::build(map, rules, choice) {
        Ok(_) => panic!("built without a model"),
        Err(e) => e,
    };
    assert!(matches!(err, EngineError::Embed(_)), "{err:?}");
    let text = err.to_string();
    assert!(
        text.contains("fetch-model.sh") && text.contains("no-model-here"),
        "{text}"
    );
    let help = miette::Diagnostic::help(&err)
        .map(|h| h.to_string())
        .unwrap_or_default();
    assert!(help.contains("scripts/fetch-model.sh"), "{help}");
}

#[test]
fn the_rule_file_chooses_the_default_matcher() {
    let text = std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap();
    assert!(text.contains("default_matcher: \"auto\""));
    let r = Rules::from_str(
        &text.replace("default_matcher: \"auto\"", "default_matcher: \"minilm\""),
        "t.ron",
    )
    .unwrap();
    assert_eq!(
        MatcherChoice::from_rules(&r),
        MatcherChoice::MiniLm {
            model_dir: None,
            cache_dir: None
        }
    );
    assert_eq!(
        MatcherChoice::from_rules(&rules()),
        MatcherChoice::Auto {
            model_dir: None,
            cache_dir: None
        }
    );

    let err = Rules::from_str(
        &text.replace("default_matcher: \"auto\"", "default_matcher: \"minlm\""),
        "t.ron",
    )
    .err()
    .expect("unknown matcher");
    assert!(err.to_string().contains("\"minlm\""), "{err}");
    let help = miette::Diagnostic::help(&err)
        .map(|h| h.to_string())
        .unwrap_or_default();
    assert!(help.contains("did you mean `minilm`?"), "{help}");
}

#[test]
fn auto_opens_the_model_when_it_is_there_and_says_why_not_otherwise() {
    let rules = rules();
    let cache = tempfile::tempdir().unwrap();
    let auto = |dir: Option<PathBuf>| {
        let choice = MatcherChoice::Auto {
            model_dir: dir,
            cache_dir: Some(cache.path().to_path_buf()),
        };
        Engine::build(office(&rules), rules.clone(), choice).unwrap()
    };
    let found = auto(None);
    assert_eq!(found.matcher.name(), "minilm");
    assert_eq!(found.matcher_note, None);
    let missing = auto(Some(cache.path().join("no-model-here")));
    assert_eq!(missing.matcher.name(), "lexical");
    let note = missing.matcher_note.expect("says why it matched lexically");
    assert!(
        note.contains("fetch-model.sh") && note.contains("no-model-here"),
        "{note}"
    );
}
