//! Phrase-level kind matching: a head whose words name nothing on the map ("the copy machine",
//! "the spot with the microwaves") is embedded as one phrase and compared with a description
//! of each kind of place the map has.
//!
//! A kind is an area's subcategory (its category when it has none). Its description is the
//! kind's name, the gloss the rule file's `kinds.glosses` gives it (looked up by the name or by
//! any phrase of the same synonym group, so a gloss for "phone room" also describes a map's
//! "phone booth") and the alias words every area of the kind carries (the words IMDF and OSM
//! tag tables add, such as "fitness room" for a gym). Descriptions are embedded once per (map
//! kinds, model) through the matcher's disk cache, on the first phrase that needs them.
//!
//! The decision is a ranking among the map's own kinds, not an absolute cosine: with `c_k` the
//! cosine of the phrase and kind `k`, `p_k = softmax(c_k / T)`, and the first kind is decided
//! when `p_1 >= min_probability`, `p_1 - p_2 >= min_margin` and `c_1 >= min_similarity` (a floor
//! against phrases unrelated to any place). A decided kind covers the head's unmatched words and
//! the words of its unknown relations: they are used, no longer ignored. It is also *sure* when
//! `p_1 >= ok_probability` and `c_1 >= ok_similarity`; a decided reading that is not sure is a
//! best guess, and the answer resting on it is at most `partial` (the evaluator lists it in
//! `unsure`). The six numbers are one model's calibration ([`Calibration`], from
//! `kinds.models` by the matcher's model name, [`KindParams::calibration`]): `bench/calibrate.py`
//! fits T by the likelihood of the intended kind on the dev sets, so `p` says how often such a
//! reading is right, the decision gates by Top-1, and the `ok` gates by the share of sure
//! readings that name the intended kind. An undecided phrase adds nothing: its words stay
//! reported as not understood (`partial` or `no_match`), with the nearest kinds named in the
//! trace.
//! Words that are ids, numbers or synonym concepts never go to the phrase match: an unknown
//! number is unknown, and "the lift" on a map without elevators names a kind the map lacks.

use std::sync::OnceLock;

use crate::map::Map;
use crate::matcher::Matcher;
use crate::rules::{Calibration, KindParams};
use crate::text::{stems, words, Concepts};

/// One kind of place on a map.
#[derive(Debug, Clone, PartialEq)]
pub struct Kind {
    /// The subcategory (or category) as the map writes it.
    pub label: String,
    /// Areas of this kind.
    pub areas: Vec<usize>,
    /// The text that is embedded: name, gloss, shared alias words.
    pub description: String,
    /// What such a place holds or is for (the rule file's `kinds.contents`), each phrase with
    /// its tokens ([`crate::text::stems`]), for contents clauses ("the room with the fridge").
    pub contents: Vec<Listed>,
}

/// One phrase of a kind's contents list and the tokens it is matched by.
#[derive(Debug, Clone, PartialEq)]
pub struct Listed {
    pub text: String,
    pub tokens: Vec<String>,
}

/// The kinds of one map and, once a phrase needed them, their embeddings.
#[derive(Debug, Default)]
pub struct MapKinds {
    pub kinds: Vec<Kind>,
    /// The normalised words of every kind's contents list, and their stems: words the typo
    /// correction of relation words leaves alone ("racks" is not "backs" in "full of computer
    /// racks", nor "cooking" "looking").
    pub content_words: std::collections::HashSet<String>,
    vectors: OnceLock<Option<Vec<Vec<f32>>>>,
}

/// How a phrase ranks the map's kinds.
#[derive(Debug, Clone, PartialEq)]
pub struct PhraseMatch {
    /// The phrase as embedded.
    pub text: String,
    /// `(kind, cosine, probability)`, most probable first.
    pub ranked: Vec<(usize, f64, f64)>,
    /// Probability of the first kind minus that of the second (the first's when alone).
    pub margin: f64,
    /// Whether the first kind is clear enough to stand for the phrase's words.
    pub decided: bool,
    /// Whether it is also sure enough for an answer resting on it to be `ok`
    /// (`ok_probability`, `ok_similarity`); never without `decided`.
    pub sure: bool,
}

impl MapKinds {
    /// The kinds of `map`, described with the glosses of `params`.
    pub fn build(
        map: &Map,
        params: &KindParams,
        groups: &[Vec<String>],
        concepts: &Concepts,
    ) -> MapKinds {
        let mut kinds: Vec<Kind> = Vec::new();
        for (i, a) in map.areas.iter().enumerate() {
            let label = a.subcategory.as_deref().unwrap_or(&a.category).trim();
            if label.is_empty() {
                continue;
            }
            match kinds.iter_mut().find(|k| k.label == label) {
                Some(k) => k.areas.push(i),
                None => kinds.push(Kind {
                    label: label.to_string(),
                    areas: vec![i],
                    description: String::new(),
                    contents: Vec::new(),
                }),
            }
        }
        for k in &mut kinds {
            let mut text = k.label.clone();
            let same = synonyms(&k.label, groups, concepts);
            if !same.is_empty() {
                text = format!("{text} ({})", same.join(", "));
            }
            if let Some(g) = gloss(&k.label, params, concepts) {
                text = format!("{text}: {g}");
            }
            let shared = shared_aliases(map, k);
            if !shared.is_empty() {
                text = format!("{text}; also called {}", shared.join(", "));
            }
            k.description = text;
            k.contents = listed(&k.label, &params.contents, concepts)
                .into_iter()
                .flatten()
                .map(|p| Listed {
                    text: p.trim().to_string(),
                    tokens: stems(p, concepts),
                })
                .filter(|l| !l.tokens.is_empty())
                .collect();
        }
        // Their stems too: "cooking" is the "cook" of a kitchen's list, not "looking".
        let content_words = kinds
            .iter()
            .flat_map(|k| &k.contents)
            .flat_map(|l| words(&l.text))
            .flat_map(|w| [crate::text::stem(&w), w])
            .collect();
        MapKinds {
            kinds,
            content_words,
            vectors: OnceLock::new(),
        }
    }

    /// The kind descriptions' vectors, embedded (or read from the disk cache) on first need.
    fn vectors(&self, matcher: &dyn Matcher) -> Option<&[Vec<f32>]> {
        self.vectors
            .get_or_init(|| {
                let texts: Vec<&str> = self.kinds.iter().map(|k| k.description.as_str()).collect();
                matcher
                    .embed_phrases(&texts, true)
                    .filter(|v| v.len() == texts.len())
            })
            .as_deref()
    }

    /// Ranks the kinds `among` (indices into [`MapKinds::kinds`]) for `phrase`, judged with
    /// the calibration `params` (the matcher's model's: [`KindParams::calibration`]); `None`
    /// without an embedding matcher or candidates.
    pub fn rank(
        &self,
        phrase: &str,
        among: &[usize],
        matcher: &dyn Matcher,
        params: &Calibration,
    ) -> Option<PhraseMatch> {
        if among.is_empty() || phrase.trim().is_empty() {
            return None;
        }
        let kinds = self.vectors(matcher)?;
        let v = matcher.embed_phrases(&[phrase], false)?.pop()?;
        let cos: Vec<f64> = among
            .iter()
            .map(|&k| Some(f64::from(beliefnav_embed_cosine(&v, kinds.get(k)?))))
            .collect::<Option<_>>()?;
        let best = cos.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let exp: Vec<f64> = cos
            .iter()
            .map(|c| ((c - best) / params.temperature).exp())
            .collect();
        let total: f64 = exp.iter().sum();
        let mut ranked: Vec<(usize, f64, f64)> = (0..cos.len())
            .map(|i| (among[i], cos[i], exp[i] / total))
            .collect();
        ranked.sort_by(|a, b| b.2.total_cmp(&a.2).then(a.0.cmp(&b.0)));
        let margin = ranked[0].2 - ranked.get(1).map_or(0.0, |r| r.2);
        let (p1, c1) = (ranked[0].2, ranked[0].1);
        let decided = p1 >= params.min_probability
            && margin >= params.min_margin
            && c1 >= params.min_similarity;
        let sure = decided && p1 >= params.ok_probability && c1 >= params.ok_similarity;
        Some(PhraseMatch {
            text: phrase.to_string(),
            ranked,
            margin,
            decided,
            sure,
        })
    }
}

#[cfg(feature = "minilm")]
fn beliefnav_embed_cosine(a: &[f32], b: &[f32]) -> f32 {
    beliefnav_embed::cosine(a, b)
}

// Without the model no matcher returns vectors, so this is never reached with real ones.
#[cfg(not(feature = "minilm"))]
fn beliefnav_embed_cosine(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The gloss of a kind: under its own name, or under a phrase of the same synonym group.
fn gloss<'p>(label: &str, params: &'p KindParams, concepts: &Concepts) -> Option<&'p str> {
    listed(label, &params.glosses, concepts)
        .map(|g| g.trim())
        .filter(|g| !g.is_empty())
}

/// The entry of a table keyed by kind (`kinds.glosses`, `kinds.contents`) for a kind: under
/// its own name, or under a phrase of the same synonym group.
/// Not found so, a label ending in "room" or "area" is looked up without it: a map's "first aid
/// room", "shower room" or "locker area" is the table's "first aid", "shower", "locker".
fn listed<'p, V>(
    label: &str,
    table: &'p std::collections::BTreeMap<String, V>,
    concepts: &Concepts,
) -> Option<&'p V> {
    let ws = words(label);
    let find = |ws: &[String]| {
        let concept = whole_concept(ws, concepts);
        table
            .iter()
            .find(|(key, _)| words(key) == ws)
            .or_else(|| {
                // Under the group's own name first ("kitchen" for a "staff kitchen"), else
                // under any other phrase of the group.
                let c = concept.as_ref()?;
                let head = c.trim_start_matches('@');
                table
                    .iter()
                    .find(|(key, _)| words(key).join(" ") == head)
                    .or_else(|| {
                        table.iter().find(|(key, _)| {
                            whole_concept(&words(key), concepts).as_ref() == Some(c)
                        })
                    })
            })
            .map(|(_, v)| v)
    };
    find(&ws).or_else(|| match ws.split_last() {
        Some((last, rest)) if !rest.is_empty() && KIND_SUFFIXES.contains(&last.as_str()) => {
            find(rest)
        }
        _ => None,
    })
}

/// Words a kind's label may end with that say only that it is a place.
const KIND_SUFFIXES: [&str; 2] = ["room", "area"];

/// The other phrases of the synonym group `label` belongs to, as the rule file writes them.
fn synonyms(label: &str, groups: &[Vec<String>], concepts: &Concepts) -> Vec<String> {
    let ws = words(label);
    let Some(concept) = whole_concept(&ws, concepts) else {
        return Vec::new();
    };
    groups
        .iter()
        .find(|g| {
            g.first()
                .is_some_and(|f| format!("@{}", words(f).join(" ")) == concept)
        })
        .map(|g| g.iter().filter(|p| words(p) != ws).cloned().collect())
        .unwrap_or_default()
}

/// The synonym concept that `ws` is, as a whole.
fn whole_concept(ws: &[String], concepts: &Concepts) -> Option<String> {
    match concepts.find(ws).as_slice() {
        [hit] if hit.start == 0 && hit.len == ws.len() => Some(hit.concept.clone()),
        _ => None,
    }
}

/// Aliases every area of a kind carries (tag-table words), for kinds of two areas or more: a
/// single area's aliases are its own names, not the kind's.
fn shared_aliases(map: &Map, k: &Kind) -> Vec<String> {
    if k.areas.len() < 2 {
        return Vec::new();
    }
    let first = &map.areas[k.areas[0]];
    let label = words(&k.label);
    let mut out: Vec<String> = Vec::new();
    for alias in &first.aliases {
        let norm = words(alias);
        let everywhere = k.areas[1..]
            .iter()
            .all(|&a| map.areas[a].aliases.iter().any(|b| words(b) == norm));
        if everywhere
            && !norm.is_empty()
            && norm != label
            && !alias.chars().any(|c| c.is_ascii_digit())
            && !out.iter().any(|o| words(o) == norm)
        {
            out.push(alias.clone());
        }
    }
    out
}
