//! The query terms of a noun phrase: its content words, with synonym concepts ("meeting room")
//! found over several words, and the direction and size words that some area is also named
//! with ("west" of "west wing"), which only boost what the required terms match.

use beliefnav_grammar::{NounPhrase, Span, Token};

use crate::ctx::Ctx;
use crate::text::{normalize_word, words};

/// A query term: a word, or a synonym concept covering several words.
pub(crate) struct Term {
    pub text: String,
    pub span: Span,
}

impl Ctx<'_> {
    /// Required terms (content words, concepts) and optional ones (direction and size words
    /// that some area is named with, such as "west" in "west wing").
    pub(crate) fn terms(&self, np: &NounPhrase) -> (Vec<Term>, Vec<Term>) {
        let mut ws: Vec<(String, Span)> = Vec::new();
        let mut soft = Vec::new();
        for (t, door) in self.head_tokens(np) {
            for w in words(&t.text) {
                ws.push((w, t.span));
                soft.push(door);
            }
        }
        let mut plain: Vec<String> = ws.iter().map(|w| w.0.clone()).collect();
        let mut required = Vec::new();
        let mut covered = vec![false; ws.len()];
        for hit in self.concepts.find(&plain) {
            let span = Span::new(ws[hit.start].1.start, ws[hit.start + hit.len - 1].1.end);
            required.push(Term {
                text: hit.concept,
                span,
            });
            covered[hit.start..hit.start + hit.len]
                .iter_mut()
                .for_each(|c| *c = true);
        }
        // A door word no synonym took ("the kitchen door", "the third door on the left") asks
        // for a door (door.rs) or counts areas: no word of the place.
        if soft.contains(&true) {
            (ws, covered) = ws
                .into_iter()
                .zip(covered)
                .zip(&soft)
                .filter(|((_, c), s)| *c || !**s)
                .map(|(kept, _)| kept)
                .unzip();
            plain = ws.iter().map(|w| w.0.clone()).collect();
        }
        // "aufzug 1", "tr 03": a word and the number after it that an id or name writes as
        // one token ("Aufzug1", "TR03") are that token.
        for k in 0..ws.len().saturating_sub(1) {
            let (a, b) = (&ws[k].0, &ws[k + 1].0);
            if covered[k] || covered[k + 1] || !b.chars().all(|c| c.is_ascii_digit()) {
                continue;
            }
            let joined = format!("{a}{b}");
            if a.chars().any(char::is_alphabetic) && self.index.get(&joined).is_some() {
                required.push(Term {
                    text: joined,
                    span: Span::new(ws[k].1.start, ws[k + 1].1.end),
                });
                covered[k] = true;
                covered[k + 1] = true;
            }
        }
        // "the big corner room down in the bottom left": a particle ending a head of several
        // words, naming nothing on the map, is how the sentence goes on, not a word of the place.
        // After a count only a RON `count_directions` word: "the second office down from Elbe"
        // says the way the count goes (eval/select.rs).
        let counted = np.ordinal.is_some() || np.count.is_some();
        let counts = ws.last().is_some_and(|(w, _)| self.count_way(w).is_some());
        if let (true, [.., (last, _)]) = (!counted || counts, &ws[..]) {
            let k = ws.len() - 1;
            // Compared as normalised words, as the head's words are.
            let particle = self
                .rules
                .file
                .vocabulary
                .particles
                .iter()
                .any(|p| crate::text::normalize_word(p) == *last);
            if k > 0 && !covered[k] && particle && self.index.get(last).is_none() {
                covered[k] = true;
            }
        }
        for (k, (w, span)) in ws.iter().enumerate() {
            if !covered[k] {
                required.push(Term {
                    text: w.clone(),
                    span: *span,
                });
            }
        }
        // The words as a whole name (eval/named.rs): one more term, held by the areas named so.
        let whole = crate::index::name_term(&plain);
        if plain.len() >= 2 && self.index.get(&whole).is_some() {
            required.push(Term {
                text: whole,
                span: Span::new(ws[0].1.start, ws[ws.len() - 1].1.end),
            });
        }
        required.sort_by_key(|t| t.span.start);
        // The words the required terms covered (a synonym concept's, an id's written in two
        // tokens), as written, boost the areas that carry them too: "the janitor's closet" is a
        // storage room, and most of all the one labelled so. A dropped particle names no map
        // term, so it boosts nothing.
        // A narrower sense of those words (RON `senses`: "front door" is most of all the main
        // entrance) boosts the areas named with another phrase of it.
        let written: Vec<(String, Span)> = ws
            .iter()
            .zip(&covered)
            .filter(|(_, &c)| c)
            .map(|(w, _)| w.clone())
            .chain(self.senses.find(&plain).into_iter().map(|h| {
                let span = Span::new(ws[h.start].1.start, ws[h.start + h.len - 1].1.end);
                (h.concept, span)
            }))
            .collect();
        let optional = np
            .directions
            .iter()
            .map(|d| &d.token)
            .chain(np.sizes.iter().map(|s| &s.token))
            .chain(np.depths.iter().map(|d| &d.0))
            .flat_map(|t| words(&t.text).into_iter().map(move |w| (w, t.span)))
            .chain(written)
            .filter(|(w, _)| self.index.get(w).is_some())
            .map(|(text, span)| Term { text, span })
            .collect();
        (required, optional)
    }
}

impl Ctx<'_> {
    /// The way (compass degrees) a normalised word ending a counted head says the count goes
    /// (RON `count_directions`: "up", "down"), if it is one.
    pub(crate) fn count_way(&self, word: &str) -> Option<f64> {
        let ways = &self.rules.file.vocabulary.count_directions;
        ways.iter()
            .find(|(p, _)| normalize_word(p) == word)
            .map(|(_, &a)| a)
    }

    /// The head's words in the order written, with its door words (RON `door_words`, which
    /// the grammar reads as dummies) marked `true`: "the front doors", "the alarm door" are
    /// synonyms of a kind where the rules list them so.
    pub(crate) fn head_tokens<'n>(&self, np: &'n NounPhrase) -> Vec<(&'n Token, bool)> {
        let doors = &self.rules.file.vocabulary.door_words;
        let is_door = |t: &Token| {
            let w = normalize_word(&t.text);
            doors.iter().any(|d| normalize_word(d) == w)
        };
        // "the third door up": counted doors are the rooms behind them, no kind of place; but
        // "the two alarm doors" counts alarm doors, a door word right after a word of the head
        // (which a synonym may take with it).
        let counted = np.ordinal.is_some() || np.count.is_some();
        let after_word = |t: &Token| {
            np.words
                .iter()
                .any(|w| w.span.end < t.span.start && t.span.start <= w.span.end + 1)
        };
        let mut out: Vec<(&Token, bool)> = np
            .words
            .iter()
            .map(|t| (t, false))
            .chain(
                np.dummies
                    .iter()
                    .filter(|t| is_door(t) && (!counted || after_word(t)))
                    .map(|t| (t, true)),
            )
            .collect();
        out.sort_by_key(|(t, _)| t.span.start);
        out
    }
}
