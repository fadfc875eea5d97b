//! Word normalisation and synonym concepts, shared by area descriptors and query words.
//!
//! Both sides go through the same steps, so "Men's Rooms" and "mens room" meet: lower case,
//! apostrophes dropped, a plural "s" dropped. A phrase from a RON synonym group adds a concept
//! term (`@meeting room`) that every phrase of the group produces.

use std::collections::HashMap;

pub use beliefnav_grammar::words::{normalize_word, words};

/// The RON synonym groups, ready for longest-first phrase lookup.
#[derive(Debug, Clone, Default)]
pub struct Concepts {
    /// first word -> (phrase words, concept name), longest phrases first
    by_first: HashMap<String, Vec<(Vec<String>, String)>>,
}

/// A concept found in a word sequence: words `[start, start + len)` name `concept`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConceptHit {
    pub start: usize,
    pub len: usize,
    pub concept: String,
}

impl Concepts {
    pub fn new(groups: &[Vec<String>]) -> Self {
        Self::with_prefix(groups, "@")
    }

    /// Concepts named `prefix` + the group's first phrase: the rule file's `senses` (narrower
    /// meanings inside a synonym group) take `~`, so no sense is mistaken for a group.
    pub fn with_prefix(groups: &[Vec<String>], prefix: &str) -> Self {
        let mut by_first: HashMap<String, Vec<(Vec<String>, String)>> = HashMap::new();
        for group in groups {
            let Some(first) = group.first() else { continue };
            let concept = format!("{prefix}{}", words(first).join(" "));
            for phrase in group {
                let w = words(phrase);
                if let Some(head) = w.first() {
                    by_first
                        .entry(head.clone())
                        .or_default()
                        .push((w.clone(), concept.clone()));
                }
            }
        }
        for v in by_first.values_mut() {
            v.sort_by(|a, b| b.0.len().cmp(&a.0.len()).then(a.0.cmp(&b.0)));
            v.dedup();
        }
        Concepts { by_first }
    }

    /// Concept phrases in `ws`, greedily longest first, left to right, not overlapping.
    pub fn find(&self, ws: &[String]) -> Vec<ConceptHit> {
        let mut hits = Vec::new();
        let mut i = 0;
        while i < ws.len() {
            let found = self.by_first.get(&ws[i]).and_then(|cands| {
                cands
                    .iter()
                    .find(|(p, _)| ws.len() >= i + p.len() && ws[i..i + p.len()] == p[..])
            });
            match found {
                Some((p, c)) => {
                    hits.push(ConceptHit {
                        start: i,
                        len: p.len(),
                        concept: c.clone(),
                    });
                    i += p.len();
                }
                None => i += 1,
            }
        }
        hits
    }
}

/// A rough stem of a normalised word, so that the forms of one word meet: "making" and "make",
/// "heating" and "heat", "printing" and "printer", "copies" and "copy". It strips one ending
/// ("ing", "ed", "es", "er", "e") when at least three letters stay, undoubles a final consonant
/// ("sitting" -> "sit") and writes a final "y" as "i". Crude on purpose: both sides of a match
/// go through it, and it only ever compares a clause with the rule file's own lists.
pub fn stem(word: &str) -> String {
    let mut w = word.to_string();
    if w.chars().any(|c| !c.is_ascii_alphabetic()) {
        return w;
    }
    for end in ["ing", "ed", "es", "er", "e"] {
        if w.len() >= end.len() + 3 && w.ends_with(end) {
            w.truncate(w.len() - end.len());
            break;
        }
    }
    let b = w.as_bytes();
    if b.len() >= 4 && b[b.len() - 1] == b[b.len() - 2] && !b"aeiouls".contains(&b[b.len() - 1]) {
        w.pop();
    }
    if w.len() >= 3 && w.ends_with('y') {
        w.pop();
        w.push('i');
    }
    w
}

/// The tokens a phrase is compared by in lists of words (a kind's contents): its normalised
/// words, each phrase of a synonym group as its concept (`@elevator`), the rest as [`stem`]s.
pub fn stems(text: &str, concepts: &Concepts) -> Vec<String> {
    let ws = words(text);
    let hits = concepts.find(&ws);
    let mut out = Vec::with_capacity(ws.len());
    let mut i = 0;
    for h in &hits {
        out.extend(ws[i..h.start].iter().map(|w| stem(w)));
        out.push(h.concept.clone());
        i = h.start + h.len;
    }
    out.extend(ws[i..].iter().map(|w| stem(w)));
    out
}

#[cfg(test)]
mod tests {
    use super::{stem, stems, Concepts};

    #[test]
    fn forms_of_one_word_share_a_stem() {
        for (a, b) in [
            ("making", "make"),
            ("heating", "heat"),
            ("printing", "printer"),
            ("copying", "copy"),
            ("sitting", "sit"),
            ("stored", "store"),
        ] {
            assert_eq!(stem(a), stem(b), "{a} / {b}");
        }
        assert_ne!(stem("sink"), stem("sing"));
        assert_eq!(stem("b3-117"), "b3-117");
    }

    #[test]
    fn synonym_phrases_become_their_concept() {
        let c = Concepts::new(&[vec!["elevator".into(), "lift".into()]]);
        assert_eq!(stems("the lift doors", &c), ["the", "@elevator", "door"]);
    }
}
