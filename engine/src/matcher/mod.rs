//! Word matchers: how similar a query word is to each term of the map.
//!
//! The lexical matcher needs no files: exact terms, synonyms (via concepts), and typo tolerance.
//! Ids and numbers only ever match exactly, whatever the matcher: "270" is not "275".

pub mod lexical;

pub use lexical::Lexical;

use crate::index::TermIndex;

/// A matcher scores a normalised query word against the terms of one map.
pub trait Matcher: Send + Sync {
    /// Short name for traces: "lexical", "minilm".
    fn name(&self) -> &'static str;
    /// `(term, similarity)` for every term the word matches, similarity in `(0, 1]`.
    fn similar(&self, word: &str, index: &TermIndex) -> Vec<(usize, f64)>;
}

/// True for words that name ids or numbers, which only match exactly.
pub fn is_numeric(w: &str) -> bool {
    w.chars().any(|c| c.is_ascii_digit())
}
