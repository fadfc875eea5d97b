//! Word normalisation and synonym concepts, shared by area descriptors and query words.
//!
//! Both sides go through the same steps, so "Men's Rooms" and "mens room" meet: lower case,
//! apostrophes dropped, a plural "s" dropped. A phrase from a RON synonym group adds a concept
//! term (`@meeting room`) that every phrase of the group produces.

use std::collections::HashMap;

/// Normalises one word: lower case, no apostrophes, no plural "s" (numbers kept verbatim).
pub fn normalize_word(w: &str) -> String {
    let mut s: String = w
        .to_lowercase()
        .chars()
        .filter(|c| !matches!(c, '\'' | '\u{2019}'))
        .map(|c| if c == '\u{2011}' { '-' } else { c })
        .collect();
    let has_digit = s.chars().any(|c| c.is_ascii_digit());
    if !has_digit
        && s.chars().count() > 3
        && s.ends_with('s')
        && !s.ends_with("ss")
        && !s.ends_with("us")
        && !s.ends_with("is")
    {
        s.pop();
    }
    s
}

/// Splits free text (a name, an alias, a subcategory) into normalised words.
/// A hyphen splits words ("north-east") except inside ids with digits ("c-n-1", "B3-2-117").
pub fn words(text: &str) -> Vec<String> {
    text.split(|c: char| {
        c.is_whitespace() || matches!(c, '/' | ',' | ';' | '(' | ')' | '"' | '_' | ':')
    })
    .flat_map(|piece| {
        let keep = piece.chars().any(|c| c.is_ascii_digit());
        piece
            .split(move |c: char| !keep && c == '-')
            .collect::<Vec<_>>()
    })
    .map(|w| w.trim_matches(|c: char| matches!(c, '.' | '\'' | '-' | '#')))
    .filter(|w| !w.is_empty())
    .map(normalize_word)
    .collect()
}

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
        let mut by_first: HashMap<String, Vec<(Vec<String>, String)>> = HashMap::new();
        for group in groups {
            let Some(first) = group.first() else { continue };
            let concept = format!("@{}", words(first).join(" "));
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
