//! Word matchers: how similar a query word is to each term of the map.
//!
//! The lexical matcher needs no files: exact terms, synonyms (via concepts), and typo tolerance.
//! The minilm matcher (feature `minilm`, on by default) adds word embeddings on top of it.
//! Ids and numbers only ever match exactly, whatever the matcher: "270" is not "275".

pub mod lexical;
#[cfg(feature = "minilm")]
pub mod minilm;

pub use lexical::Lexical;
#[cfg(feature = "minilm")]
pub use minilm::MiniLmMatcher;

use crate::index::TermIndex;

/// The matcher names `matching.default_matcher` and `--embedder` accept (the rule file's list).
pub use crate::rules::MATCHERS;

/// An error a matcher met after it was built (e.g. the model failed to load on the first
/// word that needed it); the words concerned were matched lexically.
pub type MatcherFailure = Box<dyn miette::Diagnostic + Send + Sync + 'static>;

/// What an embedding matcher has sent to its model (all zero for the lexical matcher).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EmbedStats {
    /// Map terms compared by embedding.
    pub map_terms: usize,
    /// Of those, how many were embedded when the matcher was built (0 on a disk-cache hit).
    pub map_embedded: usize,
    /// Query words embedded since (each distinct word once).
    pub words_embedded: usize,
}

/// A matcher scores a normalised query word against the terms of one map.
pub trait Matcher: Send + Sync {
    /// Short name for traces: "lexical", "minilm".
    fn name(&self) -> &'static str;
    /// `(term, similarity)` for every term the word matches, similarity in `(0, 1]`.
    fn similar(&self, word: &str, index: &TermIndex) -> Vec<(usize, f64)>;
    /// The terms `word` matches by meaning alone, not by spelling: for a word the rules know as
    /// a place word ("mail"), which is no misspelling of another map term ("main"). None for a
    /// matcher without a model.
    fn similar_in_meaning(&self, word: &str, index: &TermIndex) -> Vec<(usize, f64)> {
        let _ = (word, index);
        Vec::new()
    }
    /// Embedding counters, for tests and diagnostics.
    fn embed_stats(&self) -> EmbedStats {
        EmbedStats::default()
    }
    /// The first failure since the last call, if any.
    fn take_failure(&self) -> Option<MatcherFailure> {
        None
    }
    /// Unit vectors of whole phrases, in order, for phrase-level kind matching
    /// ([`crate::kinds`]); `None` for a matcher without a model or when embedding failed (see
    /// [`Matcher::take_failure`]). A `set` (e.g. the kind descriptions of a map) goes through
    /// the disk cache as a whole; other texts are kept in memory only.
    fn embed_phrases(&self, texts: &[&str], set: bool) -> Option<Vec<Vec<f32>>> {
        let _ = (texts, set);
        None
    }
    /// Whether [`Matcher::embed_phrases`] can return vectors at all.
    fn embeds_phrases(&self) -> bool {
        false
    }
    /// The name of the sentence model behind the matcher (`beliefnav-model.json`'s `name`),
    /// which picks its calibration in the rule file's `kinds.models`; `None` without a model.
    fn model(&self) -> Option<&str> {
        None
    }
}

/// True for words that name ids or numbers, which only match exactly.
pub fn is_numeric(w: &str) -> bool {
    w.chars().any(|c| c.is_ascii_digit())
}
