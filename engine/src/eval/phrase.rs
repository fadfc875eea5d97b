//! The evaluator's side of phrase-level kind matching (the kinds themselves, their
//! descriptions and the ranking are [`crate::kinds`]): which words of a description go to the
//! phrase match, which of the map's kinds it may pick from, how a decided kind covers the
//! words and relations it explains, and when a reading says less than its numbers: one whose
//! kind the head's matched words already name explains none of the others (it is not decided),
//! and one of generic heads only ("the space") is a guess (never sure, so never `ok`).

use beliefnav_grammar::{Description, NounPhrase, Relation, Span};

use crate::ctx::Ctx;
use crate::kinds::PhraseMatch;
use crate::matcher::is_numeric;
use crate::result::{Ignored, PhraseReading, StepKind, TraceStep, Unsure, WordMatch};
use crate::text::{normalize_word, words};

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
        d.constraints
            .iter()
            .filter(|c| match &c.relation {
                // "the open office with the phone booths carved out of it": a clause that names
                // a kind of place of this map says what the place holds or is by, not what it
                // is; read with the head, the model would take it for those places.
                Relation::Unknown {
                    landmark: Some(l), ..
                } => !only_whole_map(l) && !self.names_places(&l.head),
                Relation::Unknown { landmark: None, .. } => true,
                _ => false,
            })
            // A clause's own words, not the relations after them (eval/contents.rs).
            .map(|c| self.split_clause(c).0.span)
            .collect()
    }
}

impl Ctx<'_> {
    /// Whether a noun phrase names a kind of place this map has: a synonym concept of it
    /// ("phone booths") among its terms.
    fn names_places(&self, np: &NounPhrase) -> bool {
        let (required, _) = self.terms(np);
        required
            .iter()
            .any(|t| t.text.starts_with('@') && self.index.get(&t.text).is_some())
    }
}

/// The content words of a description and of the places its relations name.
/// Whether every noun phrase of `d` with words of its own is a `whole_map` phrase (the parser
/// marks them): "the middle of the building" names no kind.
fn only_whole_map(d: &Description) -> bool {
    (d.head.words.is_empty() || d.head.whole_map)
        && d.constraints
            .iter()
            .all(|c| c.relation.landmarks().into_iter().all(only_whole_map))
        && d.appositions.iter().all(only_whole_map)
}

/// What a phrase match adds to one precise update (paper Eq. 7): one more required term.
pub(crate) struct Fill {
    /// The term's weight in the coverage sum (an IDF over the areas it covers).
    pub weight: f64,
    /// `(area, similarity)`: 1 for each area of the decided kind, `p_j / p_1` for those of a
    /// runner-up kind within `kinds.runner_up_share`; none when undecided.
    pub areas: Vec<(usize, f64)>,
    /// The trace entry: the phrase and its best kinds with their cosines.
    pub word: WordMatch,
    pub note: String,
    pub decided: bool,
    /// No kind stood out (not merely one its words already name): the question names the
    /// nearest kinds.
    pub unclear: bool,
    /// The phrase with every kind it was ranked among, for calibration.
    pub reading: PhraseReading,
    /// Decided, but not surely enough for `ok`: the reading the answer must ask about.
    pub unsure: Option<Unsure>,
    /// The unknown relations the phrase read, to forgive when decided.
    relations: Vec<Span>,
    kind: String,
}

impl Ctx<'_> {
    /// The phrase match of a head whose required words `unmatched` (at `spans`) matched
    /// nothing, with the unknown relations `relations` of its description. `None` when there
    /// is nothing to read, a word is an id or number, or the matcher has no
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
        // A synonym concept this map has no area of ("the staff lounge": a lounge) names a kind
        // the map lacks: the phrase is read, to find the kind of this map it means.
        let reads = !spans.is_empty() || (np.words.is_empty() && !relations.is_empty());
        if !reads || unmatched.iter().any(|w| is_numeric(w)) {
            return None;
        }
        // "the alarm door": the door words the grammar set aside say what kind of place it is.
        let mut parts: Vec<&str> = self
            .head_tokens(np)
            .into_iter()
            .map(|(t, _)| t.text.as_str())
            .collect();
        parts.extend(relations.iter().map(|s| s.text(input).trim()));
        let phrase = parts.join(" ");
        let among = self.phrase_candidates(np);
        if among.len() < 2 {
            // The head's own words already name the one kind left: nothing to choose.
            return None;
        }
        let p = self.rules.file.kinds.calibration(self.matcher.model());
        let mut m = self.kinds.rank(&phrase, &among, self.matcher, &p)?;
        let doubt = self.doubt(np, relations, unmatched, &m);
        match doubt {
            Some(Doubt::Redundant) => (m.decided, m.sure) = (false, false),
            Some(Doubt::Generic) => m.sure = false,
            None => {}
        }
        // "the crew room" where the map has no team room: the rules know the kind named, and
        // the map lacks it, so the nearest kind here is a guess to ask about, never `ok`.
        if unmatched.iter().any(|w| w.starts_with('@')) {
            m.sure = false;
        }
        let (first, c1, p1) = m.ranked[0];
        // Only a decided kind counts: an unclear phrase keeps its words unmatched (the answer
        // is then partial or no_match, as without the phrase), with the nearest kinds in the
        // trace; spreading it over several kinds would turn "the building" into exits.
        let areas: Vec<(usize, f64)> = if m.decided {
            // One score per area: the decided kind's areas in full, the runners-up's by how
            // probable the model found them against it, so that what the other words say can
            // still prefer a runner-up ("the group-work room between the first collaboration
            // room and 212" is a project room there, though the phrase reads more like a team
            // room).
            m.ranked
                .iter()
                .filter(|r| r.2 >= self.rules.file.kinds.runner_up_share * p1)
                .flat_map(|&(k, _, p)| self.kinds.kinds[k].areas.iter().map(move |&a| (a, p / p1)))
                .collect()
        } else {
            Vec::new()
        };
        let n = self.map.len() as f64;
        let weight = if areas.is_empty() {
            0.0
        } else {
            (1.0 + n / self.kinds.kinds[first].areas.len() as f64).ln()
        };
        let label = |k: usize| self.kinds.kinds[k].label.clone();
        let start = np
            .span
            .or(spans.first().copied())
            .or(relations.first().copied())?;
        let span = relations.iter().fold(start, |a, r| {
            Span::new(a.start.min(r.start), a.end.max(r.end))
        });
        let note = self.phrase_note(&phrase, &m, doubt);
        let matched = m
            .ranked
            .iter()
            .take(4)
            .map(|r| (label(r.0), round3(r.1)))
            .collect();
        let reading = PhraseReading {
            text: phrase.clone(),
            span: [span.start, span.end],
            destination: false,
            ranked: m.ranked.iter().map(|r| (label(r.0), r.1)).collect(),
            decided: m.decided,
            sure: m.sure,
        };
        let unsure = (m.decided && !m.sure).then(|| Unsure {
            text: span.text(input).trim().to_string(),
            span: [span.start, span.end],
            read_as: label(first),
            p: round3(p1),
            cosine: round3(c1),
        });
        Some(Fill {
            reading,
            unsure,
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
            unclear: !m.decided && doubt.is_none(),
            relations: relations.to_vec(),
            kind: label(first),
        })
    }

    /// Why a reading the calibration would accept says less than it seems: its kind is the one
    /// the head's matched words already name (it explains none of the other words), or its
    /// words are only generic heads (the model's kind is then a guess).
    fn doubt(
        &self,
        np: &NounPhrase,
        relations: &[Span],
        unmatched: &[String],
        m: &PhraseMatch,
    ) -> Option<Doubt> {
        if !m.decided {
            return None;
        }
        let (required, _) = self.terms(np);
        let said: Vec<&str> = required
            .iter()
            .map(|t| t.text.as_str())
            .filter(|t| !unmatched.iter().any(|u| u == t))
            .collect();
        let label = &self.kinds.kinds[m.ranked[0].0].label;
        let kind_words = words(label);
        let concept = self.concepts.find(&kind_words);
        let named = match concept.as_slice() {
            [hit] if hit.start == 0 && hit.len == kind_words.len() => {
                said.contains(&hit.concept.as_str())
            }
            _ => false,
        };
        if !said.is_empty() && (named || kind_words.iter().all(|w| said.contains(&w.as_str()))) {
            return Some(Doubt::Redundant);
        }
        let generic = &self.rules.file.matching.generic_heads;
        let only_generic = relations.is_empty()
            && np
                .words
                .iter()
                .flat_map(|t| words(&t.text))
                .all(|w| generic.iter().any(|g| normalize_word(g) == w));
        only_generic.then_some(Doubt::Generic)
    }

    /// The trace note of a phrase match: the kind it was read as, or why not.
    fn phrase_note(&self, phrase: &str, m: &PhraseMatch, doubt: Option<Doubt>) -> String {
        let label = |k: usize| self.kinds.kinds[k].label.clone();
        let (first, c1, p1) = m.ranked[0];
        if doubt == Some(Doubt::Redundant) {
            return format!(
                "phrase `{phrase}` reads as the kind `{}` (cosine {c1:.3}, p {p1:.3}) that its \
                 matched words already name: the other words stay unmatched",
                label(first)
            );
        }
        if !m.decided {
            let near: Vec<String> = m
                .ranked
                .iter()
                .take(3)
                .map(|r| format!("`{}` (cosine {:.3}, p {:.3})", label(r.0), r.1, r.2))
                .collect();
            return format!(
                "phrase `{phrase}` names no kind clearly (p {p1:.3}, margin {:.3}): its words stay \
                 unmatched; nearest kinds: {}",
                m.margin,
                near.join(", ")
            );
        }
        let runner = m
            .ranked
            .get(1)
            .map(|r| format!(" over `{}`", label(r.0)))
            .unwrap_or_default();
        let unsure = match (m.sure, doubt) {
            (true, _) => "",
            (false, Some(Doubt::Generic)) => {
                "; its words are generic, so the kind is a guess: not sure enough to answer `ok` on"
            }
            (false, _) => "; not sure enough to answer `ok` on",
        };
        format!(
            "phrase `{phrase}` read as the kind `{}` (cosine {c1:.3}, p {p1:.3}, margin {:.3}{runner}){unsure}",
            label(first),
            m.margin
        )
    }
}

/// See [`Ctx::doubt`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Doubt {
    Redundant,
    Generic,
}

impl Ctx<'_> {
    /// The kinds the head's matched words leave possible: those inside the areas that every
    /// matched kind word names ("room" of "the rack room" leaves the kinds of rooms); every
    /// kind when no word names one. Generic heads ("spot", "area") name no kind.
    pub(super) fn phrase_candidates(&self, np: &NounPhrase) -> Vec<usize> {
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
