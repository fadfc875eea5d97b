//! The default matcher: exact terms and Damerau-Levenshtein typo tolerance.

use super::{is_numeric, Matcher};
use crate::index::TermIndex;
use crate::rules::MatchParams;

/// Exact and typo-tolerant matching of normalised words.
pub struct Lexical {
    typo1: f64,
    typo2: f64,
    min_len: usize,
}

impl Lexical {
    pub fn new(p: &MatchParams) -> Self {
        Lexical {
            typo1: p.typo_similarity,
            typo2: p.typo2_similarity,
            min_len: p.typo_min_len.max(1),
        }
    }

    /// Similarity of two normalised words by spelling alone.
    pub fn spelling(&self, a: &str, b: &str) -> f64 {
        if a == b {
            return 1.0;
        }
        let whole = |w: &str| w.starts_with('@') || w.starts_with(crate::index::NAME_PREFIX);
        if is_numeric(a) || is_numeric(b) || whole(a) || whole(b) {
            return 0.0;
        }
        let (la, lb) = (a.chars().count(), b.chars().count());
        let shorter = la.min(lb);
        if shorter < self.min_len || la.abs_diff(lb) > 2 {
            return 0.0;
        }
        match strsim::damerau_levenshtein(a, b) {
            1 => self.typo1,
            2 if shorter >= 2 * self.min_len => self.typo2,
            _ => 0.0,
        }
    }
}

impl Matcher for Lexical {
    fn name(&self) -> &'static str {
        "lexical"
    }

    fn similar(&self, word: &str, index: &TermIndex) -> Vec<(usize, f64)> {
        if let Some(t) = index.get(word) {
            // An exact hit is the answer: a typo neighbour of a real word is another word.
            return vec![(t, 1.0)];
        }
        index
            .terms
            .iter()
            .enumerate()
            .filter_map(|(i, t)| {
                let s = self.spelling(word, t);
                (s > 0.0).then_some((i, s))
            })
            .collect()
    }
}
