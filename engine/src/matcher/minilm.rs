//! The learned matcher: all-MiniLM-L6-v2 word embeddings compared by cosine (paper Eq. 10).
//!
//! Ids, numbers and concepts match exactly only, as with [`Lexical`]; an exact term is the
//! whole answer. Any other word is embedded and compared with every word of the map, and the
//! terms with cosine `>= matching.lambda` match with that cosine as similarity, merged (max)
//! with the lexical typo matches. The map's words are embedded once per (map words, model): the
//! set goes through a [`DiskCache`], so building an engine on the same map again embeds nothing.
//! Query words are embedded once per process (kept in memory), and the model is only loaded
//! when some string is in no cache.

use std::collections::HashMap;
use std::path::Path;
use std::sync::{Mutex, PoisonError};

use beliefnav_embed::{cosine, CachedEmbedder, DiskCache, EmbedError, ModelDir, ModelSpec};

use super::{is_numeric, EmbedStats, Lexical, Matcher, MatcherFailure};
use crate::index::TermIndex;
use crate::rules::MatchParams;
use crate::text::words;

/// Embedding matcher for one [`TermIndex`] (the one given to [`MiniLmMatcher::open`]).
pub struct MiniLmMatcher {
    lexical: Lexical,
    lambda: f64,
    /// The model's name, for its calibration (`kinds.models` of the rule file).
    model: String,
    /// Vector of every map term compared by embedding.
    terms: HashMap<String, Vec<f32>>,
    map_embedded: usize,
    /// The embedder's count once the map was embedded.
    sent_after_map: usize,
    state: Mutex<State>,
}

struct State {
    embedder: CachedEmbedder,
    /// The first embedding failure after construction (query words then match lexically).
    failure: Option<EmbedError>,
}

/// Whether a term or query word is compared by embedding: a single plain word, not an id or
/// number ("124", "c-n-1"), not a concept ("@restroom"), not a whole id like "wc-m".
pub fn embeddable(term: &str) -> bool {
    !term.is_empty()
        && !is_numeric(term)
        && !term.starts_with('@')
        && !term.starts_with(crate::index::NAME_PREFIX)
        && words(term).len() == 1
        && words(term)[0] == term
}

impl MiniLmMatcher {
    /// Opens the model folder (`model_dir`, or [`ModelDir::locate`]'s default) and embeds the
    /// words of `index`, through the disk cache in `cache_dir` (default
    /// [`DiskCache::default_dir`]; no disk cache when that cannot be derived).
    pub fn open(
        p: &MatchParams,
        index: &TermIndex,
        model_dir: Option<&Path>,
        cache_dir: Option<&Path>,
    ) -> Result<Self, EmbedError> {
        let dir = match model_dir {
            Some(d) => ModelDir::open(d)?,
            None => ModelDir::locate()?,
        };
        let model = dir.spec().name.clone();
        let mut embedder = CachedEmbedder::new(dir);
        let cache = match cache_dir {
            Some(d) => Some(DiskCache::new(d)),
            None => DiskCache::at_default_dir().ok(),
        };
        if let Some(cache) = cache {
            embedder = embedder.with_disk_cache(cache);
        }
        let mut matcher = MiniLmMatcher::with_embedder(p, index, embedder)?;
        matcher.model = model;
        Ok(matcher)
    }

    /// As [`MiniLmMatcher::open`], with an embedder set up by the caller (taken to run
    /// all-MiniLM-L6-v2, [`ModelSpec::default`]'s model, for the calibration).
    pub fn with_embedder(
        p: &MatchParams,
        index: &TermIndex,
        mut embedder: CachedEmbedder,
    ) -> Result<Self, EmbedError> {
        let texts: Vec<&str> = index
            .terms
            .iter()
            .map(String::as_str)
            .filter(|t| embeddable(t))
            .collect();
        let before = embedder.embedded_count();
        let terms = if texts.is_empty() {
            HashMap::new()
        } else {
            embedder.embed_set(&texts)?
        };
        let sent_after_map = embedder.embedded_count();
        Ok(MiniLmMatcher {
            lexical: Lexical::new(p),
            lambda: p.lambda,
            model: ModelSpec::default().name,
            terms,
            map_embedded: sent_after_map - before,
            sent_after_map,
            state: Mutex::new(State {
                embedder,
                failure: None,
            }),
        })
    }

    /// Cosine of a word with each embedded term of `index` at or above lambda.
    fn embedded_matches(&self, word: &str, index: &TermIndex) -> Vec<(usize, f64)> {
        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        let v = match state.embedder.embed(&[word]) {
            Ok(mut v) => v.pop().unwrap_or_default(),
            Err(e) => {
                state.failure.get_or_insert(e);
                return Vec::new();
            }
        };
        drop(state);
        index
            .terms
            .iter()
            .enumerate()
            .filter_map(|(i, t)| {
                let s = f64::from(cosine(&v, self.terms.get(t)?));
                (s >= self.lambda && s > 0.0).then_some((i, s.min(1.0)))
            })
            .collect()
    }
}

impl Matcher for MiniLmMatcher {
    fn name(&self) -> &'static str {
        "minilm"
    }

    fn similar(&self, word: &str, index: &TermIndex) -> Vec<(usize, f64)> {
        if let Some(t) = index.get(word) {
            return vec![(t, 1.0)];
        }
        let mut out = self.lexical.similar(word, index);
        if !embeddable(word) {
            return out;
        }
        for (t, s) in self.embedded_matches(word, index) {
            match out.iter_mut().find(|m| m.0 == t) {
                Some(m) => m.1 = m.1.max(s),
                None => out.push((t, s)),
            }
        }
        out
    }

    fn similar_in_meaning(&self, word: &str, index: &TermIndex) -> Vec<(usize, f64)> {
        if !embeddable(word) {
            return Vec::new();
        }
        self.embedded_matches(word, index)
    }

    fn embed_stats(&self) -> EmbedStats {
        let state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        EmbedStats {
            map_terms: self.terms.len(),
            map_embedded: self.map_embedded,
            words_embedded: state.embedder.embedded_count() - self.sent_after_map,
        }
    }

    fn take_failure(&self) -> Option<MatcherFailure> {
        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        state.failure.take().map(|e| Box::new(e) as MatcherFailure)
    }

    fn embeds_phrases(&self) -> bool {
        true
    }

    fn model(&self) -> Option<&str> {
        Some(&self.model)
    }

    fn embed_phrases(&self, texts: &[&str], set: bool) -> Option<Vec<Vec<f32>>> {
        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        let got = if set {
            state.embedder.embed_set(texts).and_then(|all| {
                texts
                    .iter()
                    .map(|t| {
                        all.get(*t).cloned().ok_or_else(|| EmbedError::Model {
                            action: "embedding",
                            message: format!("no vector was produced for {t:?}"),
                        })
                    })
                    .collect()
            })
        } else {
            state.embedder.embed(texts)
        };
        match got {
            Ok(v) => Some(v),
            Err(e) => {
                state.failure.get_or_insert(e);
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::embeddable;

    #[test]
    fn only_plain_words_are_embedded() {
        assert!(embeddable("cafeteria"));
        assert!(!embeddable("124"));
        assert!(!embeddable("c-n-1"));
        assert!(!embeddable("wc-m"));
        assert!(!embeddable("@restroom"));
        assert!(!embeddable(""));
    }
}
