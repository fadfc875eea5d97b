//! Places described by what is in them or what is done there: "the room with the foosball
//! table", "the room full of computer racks", "where people heat up their lunch", "somewhere
//! for making coffee".
//!
//! Such a clause is an unknown relation (RON `vocabulary.unknown_relations`) whose opener is one
//! of RON `kinds.clauses`. Its words are matched, lexically, against each kind's list in RON
//! `kinds.contents` (what such a place holds and what is done there): a listed phrase matches
//! when each of its tokens is among the clause's ([`crate::text::stems`]: normalised words,
//! synonym concepts, rough stems, so "making coffee" meets "make coffee"). A kind's score is the
//! clause's tokens its matched phrases cover, each by its IDF over the map's kinds' lists; the
//! areas of the kinds the head allows get one more required term in the head's precise update
//! (paper Eq. 7), weighted like a word by the IDF of the best kinds' areas, each area by its
//! kind's score over the best. So the clause restricts (a head with no words, or a generic
//! one) or ranks (a head naming several kinds) the head's candidates; a head naming an area by
//! its own name or id keeps it: the clause then only ranks among what those words matched. A clause matched this way is
//! understood (not `ignored`) and leaves the sentence model's phrase (`phrase.rs`), so the two
//! never count the same words twice; a clause no list matches, or only lists of kinds the head
//! excludes, stays an unknown relation, reported as not understood.

use beliefnav_grammar::{Constraint, Description, NounPhrase, Relation, Span};

use super::words::Words;
use super::Eval;
use crate::ctx::Ctx;
use crate::result::WordMatch;
use crate::text::{stems, words};

/// The prefix of a contents clause's term in the trace (`contents[with]`).
pub const CONTENTS_TERM: &str = "contents[";

/// A kind whose contents list matched: `(kind index, score, the listed phrases it matched)`.
type KindMatch = (usize, f64, Vec<String>);

/// A contents clause some kind's list matched, waiting for its head's precise update.
#[derive(Debug, Clone)]
pub(crate) struct Clause {
    /// The unknown relation it came from (reported as such when no allowed kind matched).
    constraint: Constraint,
    /// The clause's words as written ("the foosball table").
    text: String,
    /// `(kind, score, listed phrases it matched)`, by kind index.
    kinds: Vec<KindMatch>,
}

impl Ctx<'_> {
    /// The clause `c` when it is a contents clause (its opener in RON `kinds.clauses`, with a
    /// place) whose words some kind's list of this map holds.
    pub(crate) fn contents_clause(&self, input: &str, c: &Constraint) -> Option<Clause> {
        let Relation::Unknown {
            landmark: Some(l), ..
        } = &c.relation
        else {
            return None;
        };
        if !self.clause_opener(c) {
            return None;
        }
        let text = clause_text(input, l);
        // The opener's words after its first say who is there ("where visitors check in").
        let opener = words(&c.phrase.text);
        let said = format!("{} {text}", opener.get(1..).unwrap_or_default().join(" "));
        let (kinds, _) = self.listing(&stems(&said, &self.concepts));
        (!kinds.is_empty()).then(|| Clause {
            constraint: c.clone(),
            text,
            kinds,
        })
    }

    /// Whether `c`'s phrase opens a contents clause (RON `kinds.clauses`).
    fn clause_opener(&self, c: &Constraint) -> bool {
        let opener = words(&c.phrase.text);
        self.rules
            .file
            .kinds
            .clauses
            .iter()
            .any(|o| words(o) == opener)
    }

    /// The kinds whose contents lists hold some of `tokens`, by kind index, and which of the
    /// tokens some kind's list covered.
    fn listing(&self, tokens: &[String]) -> (Vec<KindMatch>, Vec<bool>) {
        // A word many kinds list ("up" of "heat up", "wash up", "go up") says less than one
        // only a kind lists ("cyclist"): each covered word counts by its IDF over the map's
        // kinds' lists.
        let listing = |t: &String| {
            self.kinds
                .kinds
                .iter()
                .filter(|k| k.contents.iter().any(|l| l.tokens.contains(t)))
                .count()
        };
        let n_kinds = self.kinds.kinds.len() as f64;
        // A particle ("up" of "wash up", "in" of "check in") completes a listed phrase but
        // says nothing of the place by itself.
        let particles = &self.rules.file.vocabulary.particles;
        let particle = |t: &String| particles.iter().any(|p| p == t);
        let idf: Vec<f64> = tokens
            .iter()
            .map(|t| {
                if particle(t) {
                    0.0
                } else {
                    (1.0 + n_kinds / listing(t).max(1) as f64).ln()
                }
            })
            .collect();
        let mut any = vec![false; tokens.len()];
        let mut kinds = Vec::new();
        for (k, kind) in self.kinds.kinds.iter().enumerate() {
            let mut covered = vec![false; tokens.len()];
            let mut hits = Vec::new();
            for listed in &kind.contents {
                let at: Option<Vec<usize>> = listed
                    .tokens
                    .iter()
                    .map(|t| tokens.iter().position(|x| x == t))
                    .collect();
                if let Some(at) = at {
                    at.into_iter().for_each(|i| covered[i] = true);
                    hits.push(listed.text.clone());
                }
            }
            let score: f64 = covered
                .iter()
                .zip(&idf)
                .filter(|(&c, _)| c)
                .map(|(_, w)| w)
                .sum();
            if score > 0.0 {
                any.iter_mut().zip(&covered).for_each(|(a, c)| *a |= c);
                kinds.push((k, score, hits));
            }
        }
        (kinds, any)
    }

    /// A contents clause cut where the relations after its words begin, and those relations:
    /// they are the head's, not the contents' ("the room for classes on the north side of the
    /// passage", "the room with the whiteboard north of the stairs"). A particle that ends the
    /// sentence stays the clause's ("where visitors check in"). Any other constraint is
    /// returned whole, with nothing carried.
    pub(crate) fn split_clause<'d>(&self, c: &'d Constraint) -> (Constraint, Vec<&'d Constraint>) {
        self.cut_clause(c)
            .unwrap_or_else(|| (c.clone(), Vec::new()))
    }

    /// [`Ctx::split_clause`] for a contents clause with relations after its words.
    fn cut_clause<'d>(&self, c: &'d Constraint) -> Option<(Constraint, Vec<&'d Constraint>)> {
        let Relation::Unknown {
            landmark: Some(l),
            why,
        } = &c.relation
        else {
            return None;
        };
        let head = l.head.span.filter(|_| self.clause_opener(c))?;
        // A particle ending the sentence is the clause's verb's ("where visitors check in"),
        // not a relation of the head: it stays in the clause's words.
        let particle = |r: &Constraint| {
            matches!(r.relation, Relation::Unknown { landmark: None, .. })
                && words(&r.phrase.text).len() == 1
        };
        let carried: Vec<&Constraint> = l
            .constraints
            .iter()
            .filter(|r| r.span.start >= head.end && !particle(r))
            .collect();
        let cut = carried.iter().map(|r| r.span.start).min()?;
        let mut inner = (**l).clone();
        inner.constraints.retain(|r| r.span.start < head.end);
        inner.appositions.retain(|a| a.span.end <= cut);
        inner.span = Span::new(inner.span.start, cut.max(inner.span.start));
        let mut clause = c.clone();
        clause.span = Span::new(c.span.start, cut.max(c.span.start));
        clause.relation = Relation::Unknown {
            landmark: Some(Box::new(inner)),
            why: *why,
        };
        Some((clause, carried))
    }
}

/// The words of a clause's place as written, trimmed.
fn clause_text(input: &str, l: &Description) -> String {
    l.span.text(input).trim().to_string()
}

impl Eval<'_> {
    /// An unknown relation of a description being sorted: a contents clause, returned, waits
    /// for the head's precise update; any other is reported as not understood.
    pub(super) fn clause_or_unknown(&mut self, c: &Constraint) -> Option<Clause> {
        match self.e.contents_clause(self.rec.input(), c) {
            Some(clause) => {
                self.dummies(&c.dummies, "dummies");
                Some(clause)
            }
            None => {
                self.unknown_relation(c);
                None
            }
        }
    }

    /// The unknown relations of a description that are not contents clauses: they go with the
    /// head's words to the sentence model's phrase (none with the lexical matcher).
    pub(super) fn head_relations(&self, d: &Description, clauses: &[Clause]) -> Vec<Span> {
        let mut relations = self.e.phrase_relations(d);
        relations.retain(|s| !clauses.iter().any(|c| c.constraint.span == *s));
        relations
    }

    /// The head's contents clauses as required terms of its precise update: the areas of the
    /// kinds whose lists hold the clause's words, among the kinds the head allows.
    pub(super) fn fill_contents(
        &mut self,
        np: &NounPhrase,
        words: &mut Words,
        record: bool,
        clauses: Vec<Clause>,
    ) {
        if !record || clauses.is_empty() {
            return;
        }
        let allowed = self.e.phrase_candidates(np);
        // Areas the head's words matched (a kind named loosely, "the room" for a game room
        // named so), and whether a word among them is a name or an id, which then decides.
        let matched: Vec<bool> = words.req_score.iter().map(|&s| s > 0.0).collect();
        let by_name = words
            .info
            .words
            .iter()
            .filter(|w| !w.optional && !w.matched.is_empty())
            .any(|w| self.names_areas(&w.term));
        let mut notes = Vec::new();
        let mut used = false;
        for clause in clauses {
            let scores = self.clause_scores(&clause.kinds, &allowed, &matched, by_name);
            let best = scores.iter().copied().fold(0.0, f64::max);
            if best <= 0.0 {
                self.unknown_relation(&clause.constraint);
                continue;
            }
            used = true;
            let weight = add_listed_term(words, &scores, best);
            let said = format!("{} {}", clause.constraint.phrase.text.trim(), clause.text);
            let (shown, note) = self.clause_note(&said, &clause.kinds, &scores, best);
            notes.push(note);
            // From the opener: a dummy before it ("the spot with ...") is the head's.
            let c = &clause.constraint;
            let from = if c.span.start <= c.phrase.span.start && c.phrase.span.end <= c.span.end {
                c.phrase.span.start
            } else {
                c.span.start
            };
            let span = Span::new(from, c.span.end);
            let opener = clause.constraint.phrase.text.trim().to_lowercase();
            words.info.words.push(WordMatch {
                word: self.text(span),
                term: format!("{CONTENTS_TERM}{opener}]"),
                span: [span.start, span.end],
                weight: round3(weight),
                matched: shown,
                optional: false,
            });
        }
        if used {
            // A generic head ("the spot", "somewhere") says a place; the clause says which.
            let keep: Vec<bool> = words
                .unmatched_terms
                .iter()
                .map(|t| !self.is_generic(t))
                .collect();
            retain_unmatched(words, &keep);
        }
        if !notes.is_empty() {
            add_note(words, notes.join("; "));
        }
    }

    /// Head words no area matched, read against the kinds' contents lists as a clause's words
    /// are: "the sofa nook" is where the sofas are, "the tea and snack nook" where tea is made.
    /// The words a list covers are understood (one more required term, weighted as a clause's);
    /// the others stay unmatched.
    pub(super) fn fill_head_contents(&mut self, np: &NounPhrase, words: &mut Words, record: bool) {
        if !record || words.unmatched_terms.is_empty() {
            return;
        }
        // A head that is one word in "-ing" is how the sentence goes on ("walking along the
        // south corridor, ..."), not a thing the place holds: it is not read so ("the teaching
        // space" is).
        let alone = np.words.len() == 1;
        let per_word: Vec<Vec<String>> = words
            .unmatched_terms
            .iter()
            .map(|t| {
                if alone && t.len() > 5 && t.ends_with("ing") {
                    Vec::new()
                } else {
                    stems(t, &self.e.concepts)
                }
            })
            .collect();
        let tokens = per_word.concat();
        let (kinds, covered) = self.e.listing(&tokens);
        if kinds.is_empty() {
            return;
        }
        let allowed = self.e.phrase_candidates(np);
        let matched: Vec<bool> = words.req_score.iter().map(|&s| s > 0.0).collect();
        let scores = self.clause_scores(&kinds, &allowed, &matched, false);
        let best = scores.iter().copied().fold(0.0, f64::max);
        if best <= 0.0 {
            return;
        }
        // Which unmatched words some list covered (each word's tokens in turn).
        let mut at = 0;
        let understood: Vec<bool> = per_word
            .iter()
            .map(|w| {
                let hit = covered[at..at + w.len()].contains(&true);
                at += w.len();
                hit
            })
            .collect();
        let said: String = words
            .info
            .unmatched
            .iter()
            .zip(&understood)
            .filter(|(_, &u)| u)
            .map(|(w, _)| w.as_str())
            .collect::<Vec<_>>()
            .join(" ");
        let span = words
            .unmatched_spans
            .iter()
            .zip(&understood)
            .filter(|(_, &u)| u)
            .map(|(s, _)| *s)
            .reduce(|a, b| Span::new(a.start.min(b.start), a.end.max(b.end)))
            .unwrap_or(Span::new(0, 0));
        let (shown, note) = self.clause_note(&said, &kinds, &scores, best);
        let weight = add_listed_term(words, &scores, best);
        words.info.words.push(WordMatch {
            word: said,
            term: format!("{CONTENTS_TERM}head]"),
            span: [span.start, span.end],
            weight: round3(weight),
            matched: shown,
            optional: false,
        });
        let keep: Vec<bool> = understood.iter().map(|u| !u).collect();
        retain_unmatched(words, &keep);
        add_note(words, note);
    }

    /// Per area, the score of its kind for the clause (0 outside the kinds it matched), kept
    /// to the kinds the head allows or the areas its words matched, and to the latter alone
    /// when the head names a place by name or id.
    fn clause_scores(
        &self,
        kinds: &[KindMatch],
        allowed: &[usize],
        matched: &[bool],
        by_name: bool,
    ) -> Vec<f64> {
        let mut scores = vec![0.0; self.e.map.len()];
        for &(k, score, _) in kinds {
            let kind_allowed = allowed.contains(&k) && !by_name;
            for &a in &self.e.kinds.kinds[k].areas {
                if kind_allowed || matched[a] {
                    scores[a] = f64::max(scores[a], score);
                }
            }
        }
        scores
    }

    /// What the trace shows for a clause: the kinds it matched with their listed phrases, and
    /// the note naming the clause, each kind and what its list held.
    fn clause_note(
        &self,
        said_text: &str,
        kinds: &[KindMatch],
        scores: &[f64],
        best: f64,
    ) -> (Vec<(String, f64)>, String) {
        let mut kinds: Vec<&KindMatch> = kinds
            .iter()
            .filter(|(k, _, _)| {
                self.e.kinds.kinds[*k]
                    .areas
                    .iter()
                    .any(|&a| scores[a] > 0.0)
            })
            .collect();
        kinds.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        let label = |k: usize| self.e.kinds.kinds[k].label.clone();
        let shown = kinds
            .iter()
            .take(4)
            .map(|(k, s, hits)| {
                (
                    format!("{} ({})", label(*k), hits.join(", ")),
                    round3(s / best),
                )
            })
            .collect();
        let said: Vec<String> = kinds
            .iter()
            .map(|(k, _, hits)| {
                let hits: Vec<String> = hits.iter().map(|h| format!("`{h}`")).collect();
                format!("`{}` ({})", label(*k), hits.join(", "))
            })
            .collect();
        let note = format!(
            "`{said_text}` says what the place holds or is for: listed for {}",
            said.join(", ")
        );
        (shown, note)
    }

    /// Whether a head word names a few areas by their own names or ids (at most
    /// [`NAMED_AREAS`]), not a kind of place (a confident match of an area's category or
    /// subcategory) nor a word many names share ("room" of "team room", "game room").
    fn names_areas(&self, term: &str) -> bool {
        if self.is_generic(term) {
            return false;
        }
        let idx = &self.e.index;
        let matches = self.e.similar(term);
        let kind = matches
            .iter()
            .any(|&(t, s)| s >= 0.8 && !idx.kind_postings[t].is_empty());
        let mut areas: Vec<usize> = matches
            .iter()
            .flat_map(|&(t, _)| idx.postings[t].iter().copied())
            .collect();
        areas.sort_unstable();
        areas.dedup();
        !kind && !areas.is_empty() && areas.len() <= NAMED_AREAS
    }
}

/// A head word matching at most this many areas, and no kind, names them (an id, a name):
/// a contents clause then only ranks among them.
const NAMED_AREAS: usize = 3;

/// The spans of the contents clauses among a precise step's words: the step covers them.
pub(super) fn spans(words: &[WordMatch]) -> impl Iterator<Item = Span> + '_ {
    words
        .iter()
        .filter(|w| w.term.starts_with(CONTENTS_TERM))
        .map(|w| Span::new(w.span[0], w.span[1]))
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// Keeps the unmatched words of `words` whose `keep` is true (the three lists stay aligned).
fn retain_unmatched(words: &mut Words, keep: &[bool]) {
    let mut k = keep.iter();
    words.unmatched_spans.retain(|_| *k.next().unwrap_or(&true));
    let mut k = keep.iter();
    words.info.unmatched.retain(|_| *k.next().unwrap_or(&true));
    let mut k = keep.iter();
    words.unmatched_terms.retain(|_| *k.next().unwrap_or(&true));
}

/// Adds the areas' scores for a matched list (`best` the highest) as one required term of the
/// head, weighted like a word by the IDF of the best-scoring areas; returns that weight.
fn add_listed_term(words: &mut Words, scores: &[f64], best: f64) -> f64 {
    let top = scores.iter().filter(|&&s| s >= best).count();
    let weight = (1.0 + scores.len() as f64 / top as f64).ln();
    words.req_weight += weight;
    for (a, s) in scores.iter().enumerate() {
        words.req_score[a] += weight * s / best;
    }
    weight
}

/// Appends `note` to the step's note.
fn add_note(words: &mut Words, note: String) {
    words.info.note = Some(match words.info.note.take() {
        Some(n) => format!("{n}; {note}"),
        None => note,
    });
}
