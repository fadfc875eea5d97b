//! What the matcher searches: every area's descriptor terms, their document frequencies and an
//! inverted index, built once per (map, rules).
//!
//! A term is a normalised word of the id, category, subcategory, name or aliases, or a concept
//! (`@restroom`) from a synonym group. IDF weights make a specific word ("yosemite", "124")
//! count far more than a word most areas share ("room").

use std::collections::HashMap;

use crate::map::Map;
use crate::text::{normalize_word, words, Concepts};

/// What begins the term of a whole name ("=north corridor"); like a concept's `@`, such a
/// term only matches exactly.
pub const NAME_PREFIX: char = '=';

/// The term of a whole name of several normalised words.
pub fn name_term<S: AsRef<str>>(ws: &[S]) -> String {
    let joined: Vec<&str> = ws.iter().map(AsRef::as_ref).collect();
    format!("{NAME_PREFIX}{}", joined.join(" "))
}

/// The terms of a map.
pub struct TermIndex {
    pub terms: Vec<String>,
    pub idf: Vec<f64>,
    /// term -> areas having it
    pub postings: Vec<Vec<usize>>,
    /// area -> its terms
    pub area_terms: Vec<Vec<usize>>,
    /// term -> areas whose *kind* (category or subcategory) has it: "phone room" names the
    /// kind of 102, "whitney" only names 209.
    pub kind_postings: Vec<Vec<usize>>,
    by_text: HashMap<String, usize>,
    /// Whether any term is a whole name.
    names: bool,
}

impl TermIndex {
    /// `locatives` are the words that, inside a name, start where the area is rather than what
    /// it is ("Stairs in reading hall" is stairs, not a hall): the words after one give no
    /// concept term (their plain words stay, for the name as written).
    /// `concepts` are the synonym groups and then the senses: a sense is one more term of the
    /// areas named with it, never a kind term (a kind is what its synonym group says).
    pub fn build(map: &Map, [concepts, senses]: [&Concepts; 2], locatives: &[String]) -> Self {
        let mut by_text: HashMap<String, usize> = HashMap::new();
        let mut terms: Vec<String> = Vec::new();
        let mut area_terms = Vec::with_capacity(map.len());
        let mut area_kinds: Vec<Vec<usize>> = Vec::with_capacity(map.len());
        for a in &map.areas {
            let mut mine: Vec<usize> = Vec::new();
            let mut add = |t: String, mine: &mut Vec<usize>| -> usize {
                let n = terms.len();
                let id = *by_text.entry(t.clone()).or_insert_with(|| {
                    terms.push(t);
                    n
                });
                if !mine.contains(&id) {
                    mine.push(id);
                }
                id
            };
            // The whole id is one term: "c-n-1" must not make "1" match a corridor.
            add(normalize_word(&a.id), &mut mine);
            // ...and its words, so "exit-n" can be said as written ("exit-n" reads "exit n").
            for w in words(&a.id) {
                add(w, &mut mine);
            }
            // An id the importer gave a level ("w870541268@1": an OSM way on level 1) is said
            // without it, as the plan labels the way.
            if let Some((base, _)) = a.id.split_once('@').filter(|(b, _)| !b.is_empty()) {
                add(normalize_word(base), &mut mine);
            }
            let mut kinds: Vec<usize> = Vec::new();
            let fields = std::iter::once(a.category.as_str())
                .chain(a.subcategory.as_deref())
                .chain(a.name.as_deref())
                .chain(a.aliases.iter().map(String::as_str));
            for (k, field) in fields.enumerate() {
                let ws = words(field);
                let is_kind = k < 1 + usize::from(a.subcategory.is_some());
                // A name of several words is also one term (eval/named.rs): "north corridor"
                // names c-n-1 as a whole, which "north entrance hall" does not.
                if !is_kind && ws.len() >= 2 {
                    add(name_term(&ws), &mut mine);
                }
                let what = if is_kind {
                    ws.len()
                } else {
                    ws.iter()
                        .skip(1)
                        .position(|w| locatives.contains(w))
                        .map_or(ws.len(), |i| i + 1)
                };
                for hit in concepts.find(&ws[..what]) {
                    let t = add(hit.concept, &mut mine);
                    if is_kind {
                        kinds.push(t);
                    }
                }
                for hit in senses.find(&ws[..what]) {
                    add(hit.concept, &mut mine);
                }
                for w in ws {
                    let t = add(w, &mut mine);
                    if is_kind {
                        kinds.push(t);
                    }
                }
            }
            area_terms.push(mine);
            area_kinds.push(kinds);
        }
        let mut postings = vec![Vec::new(); terms.len()];
        for (a, ts) in area_terms.iter().enumerate() {
            for &t in ts {
                postings[t].push(a);
            }
        }
        let mut kind_postings = vec![Vec::new(); terms.len()];
        for (a, ts) in area_kinds.iter().enumerate() {
            for &t in ts {
                if kind_postings[t].last() != Some(&a) {
                    kind_postings[t].push(a);
                }
            }
        }
        let n = map.len() as f64;
        let idf = postings
            .iter()
            .map(|p| (1.0 + n / p.len().max(1) as f64).ln())
            .collect();
        TermIndex {
            names: terms.iter().any(|t| t.starts_with(NAME_PREFIX)),
            terms,
            idf,
            postings,
            area_terms,
            kind_postings,
            by_text,
        }
    }

    /// Whether some area's name or alias has two words or more.
    pub fn has_names(&self) -> bool {
        self.names
    }

    /// Whether `ws` (normalised words) is the whole name or an alias of some area.
    pub fn is_name<S: AsRef<str>>(&self, ws: &[S]) -> bool {
        self.get(&name_term(ws)).is_some()
    }

    pub fn get(&self, term: &str) -> Option<usize> {
        self.by_text.get(term).copied()
    }

    pub fn len(&self) -> usize {
        self.terms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
}
