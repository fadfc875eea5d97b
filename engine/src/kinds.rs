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
//! cosine of the phrase and kind `k`, `p_k = softmax(c_k / kinds.temperature)`, and the first
//! kind is decided when `p_1 >= kinds.min_probability`, `p_1 - p_2 >= kinds.min_margin` and
//! `c_1 >= kinds.min_similarity` (a floor against phrases unrelated to any place). A decided
//! kind covers the head's unmatched words and the words of its unknown relations: they are
//! used, no longer ignored. An undecided phrase adds nothing: its words stay reported as not
//! understood (`partial` or `no_match`), with the nearest kinds named in the trace.
//! Words that are ids, numbers or synonym concepts never go to the phrase match: an unknown
//! number is unknown, and "the lift" on a map without elevators names a kind the map lacks.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use beliefnav_grammar::{Description, NounPhrase, Relation, Span};
use serde::Deserialize;

use crate::ctx::Ctx;
use crate::map::Map;
use crate::matcher::{is_numeric, Matcher};
use crate::result::{Ignored, StepKind, TraceStep, WordMatch};
use crate::text::{normalize_word, words, Concepts};

/// The rule file's `kinds:` section.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KindParams {
    /// Softmax temperature over the cosines of a phrase with each kind of the map.
    pub temperature: f64,
    /// Probability the first kind needs to be decided.
    pub min_probability: f64,
    /// Lead in probability over the runner-up the first kind needs to be decided.
    pub min_margin: f64,
    /// Cosine the first kind needs at least (phrases about no place at all stay unmatched).
    pub min_similarity: f64,
    /// Kind name -> a short description of that kind of place, in everyday words.
    pub glosses: BTreeMap<String, String>,
}

impl Default for KindParams {
    fn default() -> Self {
        KindParams {
            temperature: 0.05,
            min_probability: 0.5,
            min_margin: 0.3,
            min_similarity: 0.3,
            glosses: BTreeMap::new(),
        }
    }
}

/// One kind of place on a map.
#[derive(Debug, Clone, PartialEq)]
pub struct Kind {
    /// The subcategory (or category) as the map writes it.
    pub label: String,
    /// Areas of this kind.
    pub areas: Vec<usize>,
    /// The text that is embedded: name, gloss, shared alias words.
    pub description: String,
}

/// The kinds of one map and, once a phrase needed them, their embeddings.
#[derive(Debug, Default)]
pub struct MapKinds {
    pub kinds: Vec<Kind>,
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
        }
        MapKinds {
            kinds,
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

    /// Ranks the kinds `among` (indices into [`MapKinds::kinds`]) for `phrase`; `None` without
    /// an embedding matcher or candidates.
    pub fn rank(
        &self,
        phrase: &str,
        among: &[usize],
        matcher: &dyn Matcher,
        params: &KindParams,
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
        let decided = ranked[0].2 >= params.min_probability
            && margin >= params.min_margin
            && ranked[0].1 >= params.min_similarity;
        Some(PhraseMatch {
            text: phrase.to_string(),
            ranked,
            margin,
            decided,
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
    let ws = words(label);
    let concept = whole_concept(&ws, concepts);
    params
        .glosses
        .iter()
        .find(|(key, _)| words(key) == ws)
        .or_else(|| {
            let c = concept.as_ref()?;
            params
                .glosses
                .iter()
                .find(|(key, _)| whole_concept(&words(key), concepts).as_ref() == Some(c))
        })
        .map(|(_, g)| g.trim())
        .filter(|g| !g.is_empty())
}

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

impl Ctx<'_> {
    /// The spans of a description's unknown relations ("with the microwaves"), whose words
    /// join the head's phrase; none when the matcher reads no phrases (lexical), so the
    /// evaluation is then exactly what it was without phrase matching.
    pub(crate) fn phrase_relations(&self, d: &Description) -> Vec<Span> {
        if !self.matcher.embeds_phrases() {
            return Vec::new();
        }
        // A relation whose place is only the whole map ("through the middle of the building")
        // says where, not what kind: its words would only pull towards kinds whose glosses
        // mention a building (an exit).
        let whole: Vec<String> = self
            .rules
            .file
            .vocabulary
            .whole_map
            .iter()
            .flat_map(|w| words(w))
            .collect();
        d.constraints
            .iter()
            .filter(|c| match &c.relation {
                Relation::Unknown { landmark: Some(l) } => {
                    let mut said = Vec::new();
                    content_words(l, &mut said);
                    !said.iter().all(|w| whole.contains(w))
                }
                Relation::Unknown { landmark: None } => true,
                _ => false,
            })
            .map(|c| c.span)
            .collect()
    }
}

/// The content words of a description and of the places its relations name.
fn content_words(d: &Description, out: &mut Vec<String>) {
    out.extend(d.head.words.iter().flat_map(|t| words(&t.text)));
    for c in &d.constraints {
        for l in c.relation.landmarks() {
            content_words(l, out);
        }
    }
    for a in &d.appositions {
        content_words(a, out);
    }
}

/// What a phrase match adds to one precise update (paper Eq. 7): one more required term.
pub(crate) struct Fill {
    /// The term's weight in the coverage sum (an IDF over the areas it covers).
    pub weight: f64,
    /// `(area, similarity)`: 1 for each area of the decided kind; none when undecided.
    pub areas: Vec<(usize, f64)>,
    /// The trace entry: the phrase and its best kinds with their cosines.
    pub word: WordMatch,
    pub note: String,
    pub decided: bool,
    /// The unknown relations the phrase read, to forgive when decided.
    relations: Vec<Span>,
    kind: String,
}

impl Ctx<'_> {
    /// The phrase match of a head whose required words `unmatched` (at `spans`) matched
    /// nothing, with the unknown relations `relations` of its description. `None` when there
    /// is nothing to read, a word is an id, number or synonym concept, or the matcher has no
    /// model.
    pub(crate) fn phrase_fill(
        &self,
        input: &str,
        np: &NounPhrase,
        relations: &[Span],
        unmatched: &[String],
        spans: &[Span],
    ) -> Option<Fill> {
        // A head with no words ("the one with the pool table") is read from its relations.
        let reads = !spans.is_empty() || (np.words.is_empty() && !relations.is_empty());
        if !reads
            || unmatched
                .iter()
                .any(|w| w.starts_with('@') || is_numeric(w))
        {
            return None;
        }
        let mut parts: Vec<&str> = np.words.iter().map(|t| t.text.as_str()).collect();
        parts.extend(relations.iter().map(|s| s.text(input).trim()));
        let phrase = parts.join(" ");
        let among = self.phrase_candidates(np);
        if among.len() < 2 {
            // The head's own words already name the one kind left: nothing to choose.
            return None;
        }
        let p = &self.rules.file.kinds;
        let m = self.kinds.rank(&phrase, &among, self.matcher, p)?;
        let (first, c1, p1) = m.ranked[0];
        // Only a decided kind counts: an unclear phrase keeps its words unmatched (the answer
        // is then partial or no_match, as without the phrase), with the nearest kinds in the
        // trace; spreading it over several kinds would turn "the building" into exits.
        let areas: Vec<(usize, f64)> = if m.decided {
            self.kinds.kinds[first]
                .areas
                .iter()
                .map(|&a| (a, 1.0))
                .collect()
        } else {
            Vec::new()
        };
        let n = self.map.len() as f64;
        let weight = if areas.is_empty() {
            0.0
        } else {
            (1.0 + n / areas.len() as f64).ln()
        };
        let label = |k: usize| self.kinds.kinds[k].label.clone();
        let start = np
            .span
            .or(spans.first().copied())
            .or(relations.first().copied())?;
        let span = relations.iter().fold(start, |a, r| {
            Span::new(a.start.min(r.start), a.end.max(r.end))
        });
        let note = if m.decided {
            let runner = m
                .ranked
                .get(1)
                .map(|r| format!(" over `{}`", label(r.0)))
                .unwrap_or_default();
            format!(
                "phrase `{phrase}` read as the kind `{}` (cosine {:.3}, p {:.3}, margin {:.3}{runner})",
                label(first),
                c1,
                p1,
                m.margin
            )
        } else {
            let near: Vec<String> = m
                .ranked
                .iter()
                .take(3)
                .map(|r| format!("`{}` (cosine {:.3}, p {:.3})", label(r.0), r.1, r.2))
                .collect();
            format!(
                "phrase `{phrase}` names no kind clearly (p {p1:.3}, margin {:.3}): its words stay \
                 unmatched; nearest kinds: {}",
                m.margin,
                near.join(", ")
            )
        };
        let matched = m
            .ranked
            .iter()
            .take(4)
            .map(|r| (label(r.0), round3(r.1)))
            .collect();
        Some(Fill {
            weight,
            areas,
            word: WordMatch {
                term: phrase.clone(),
                word: phrase,
                span: [span.start, span.end],
                weight: round3(weight),
                matched,
                optional: false,
            },
            note,
            decided: m.decided,
            relations: relations.to_vec(),
            kind: label(first),
        })
    }
}

impl Ctx<'_> {
    /// The kinds the head's matched words leave possible: those inside the areas that every
    /// matched kind word names ("room" of "the rack room" leaves the kinds of rooms); every
    /// kind when no word names one. Generic heads ("spot", "area") name no kind.
    fn phrase_candidates(&self, np: &NounPhrase) -> Vec<usize> {
        let n = self.map.len();
        let mut allowed = vec![true; n];
        let generic: Vec<String> = self
            .rules
            .file
            .matching
            .generic_heads
            .iter()
            .map(|g| normalize_word(g))
            .collect();
        for term in self.terms(np).0 {
            if generic.contains(&term.text) {
                continue;
            }
            let mut named = vec![false; n];
            // Confident matches only, as for the head's kind (relations/kind.rs).
            for (t, _) in self.similar(&term.text).into_iter().filter(|m| m.1 >= 0.8) {
                for &a in &self.index.kind_postings[t] {
                    named[a] = true;
                }
            }
            if named.contains(&true) {
                allowed.iter_mut().zip(&named).for_each(|(x, y)| *x &= *y);
            }
        }
        (0..self.kinds.kinds.len())
            .filter(|&k| self.kinds.kinds[k].areas.iter().all(|&a| allowed[a]))
            .collect()
    }
}

impl Fill {
    /// The unknown relations the decided phrase read were used: they leave `ignored`, and
    /// their trace steps say where they went.
    pub(crate) fn forgive(&self, ignored: &mut Vec<Ignored>, trace: &mut [TraceStep]) {
        if !self.decided {
            return;
        }
        let inside = |span: [usize; 2]| {
            self.relations
                .iter()
                .any(|r| r.start <= span[0] && span[1] <= r.end)
        };
        ignored.retain(|i| !inside(i.span));
        for t in trace.iter_mut() {
            if t.chain.kind == StepKind::Ignored && inside(t.chain.span) {
                t.note = Some(format!(
                    "read with the head as one phrase: the kind `{}`",
                    self.kind
                ));
            }
        }
    }
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}
