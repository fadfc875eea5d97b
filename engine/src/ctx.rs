//! What an evaluation reads: the rules, the world and the matcher, borrowed read-only.
//!
//! [`Ctx`] is the one context the layers below the engine take (the evaluator, the relations,
//! phrase-level kind matching, the decision), so none of them needs the [`crate::Engine`]:
//! like Cedar's evaluator over borrowed entities, grounding never changes what it reads.

use crate::belief::Belief;
use crate::matcher::Matcher;
use crate::result::round6;
use crate::result::Ranked;
use crate::rules::Rules;
use crate::world::World;

/// The rules, the world and the matcher of one grounding.
#[derive(Clone, Copy)]
pub(crate) struct Ctx<'a> {
    pub rules: &'a Rules,
    pub world: &'a World,
    pub matcher: &'a dyn Matcher,
}

impl std::ops::Deref for Ctx<'_> {
    type Target = World;

    fn deref(&self) -> &World {
        self.world
    }
}

impl Ctx<'_> {
    pub fn similar(&self, word: &str) -> Vec<(usize, f64)> {
        if word.starts_with('@') || word.starts_with(crate::index::NAME_PREFIX) {
            return self
                .index
                .get(word)
                .map(|t| vec![(t, 1.0)])
                .unwrap_or_default();
        }
        if self.relation_words.contains(word) {
            // Only the exact term: a relation word that also names an area still does.
            return self
                .index
                .get(word)
                .map(|t| vec![(t, 1.0)])
                .unwrap_or_default();
        }
        if self.place_words.contains(word) && self.index.get(word).is_none() {
            // A word the rules know ("mail" of "mail room") is that word, on a map without it
            // too: never corrected into another map term by its spelling ("main").
            return self.matcher.similar_in_meaning(word, &self.index);
        }
        self.matcher.similar(word, &self.index)
    }

    pub fn ranked(&self, b: &Belief, k: usize) -> Vec<Ranked> {
        b.ranked(k)
            .into_iter()
            .map(|(i, p)| Ranked {
                id: self.map.areas[i].id.clone(),
                label: self.map.areas[i].label(),
                p: round6(p),
            })
            .collect()
    }
}
