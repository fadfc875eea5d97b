//! Where each vocabulary class matches in an input: the lexical half of the grammar.
//!
//! A [`Lexicon`] is every phrase of the vocabulary in one word trie, built in time linear in the
//! phrases when the rules load. For one input, the [`Lattice`] holds, for each word of it and
//! each class, where the longest phrase of that class starting there ends. A word may open
//! phrases of several classes (`in`, `from`), so it is a lattice, not one token per word.
//!
//! The matching is the one pest gave the `K_*` rules when the phrases were compiled into the
//! grammar: each word of a phrase matches a whole word of the input, ignoring ASCII case; the
//! words of a phrase are separated by spaces, hyphens, tabs or line breaks (not commas); the
//! phrase ends on a word boundary; the phrase with the most words wins.

use std::collections::HashMap;

use crate::classes::CLASSES;
use crate::error::GrammarError;
use crate::vm::CLASS_RULES;
use crate::vocabulary::{is_phrase_char, phrase_key, Vocabulary};

/// Characters that separate the words of one phrase.
fn is_sep(c: char) -> bool {
    matches!(c, ' ' | '-' | '\t' | '\n' | '\r')
}

/// Characters of a word: anything but a separator, a comma or a semicolon.
pub(crate) fn is_word_char(c: char) -> bool {
    !(is_sep(c) || matches!(c, ',' | ';'))
}

const ROOT: u32 = 0;

/// Every phrase of a vocabulary, in one trie over words.
#[derive(Debug, Clone)]
pub(crate) struct Lexicon {
    /// Each word of a phrase (ASCII-lowercased), numbered.
    words: HashMap<String, u32>,
    /// `(node, word) -> node`.
    edges: HashMap<(u32, u32), u32>,
    /// The classes (indices of [`CLASS_RULES`]) with a phrase ending at each node.
    finals: Vec<Vec<u16>>,
}

impl Lexicon {
    /// The phrases of every class the structure reads. Fails on a phrase that is empty or holds
    /// a character no phrase may hold, naming its field.
    pub fn new(vocab: &Vocabulary) -> Result<Self, GrammarError> {
        let mut lex = Lexicon {
            words: HashMap::new(),
            edges: HashMap::new(),
            finals: vec![Vec::new()],
        };
        // Phrases are checked in the class table's order, so that the first bad phrase of the
        // file is the one reported. A class the structure does not read is not matched (the
        // table and phrase.pest agree; tests/it/classes.rs checks it).
        for class in CLASSES {
            let Some(index) = CLASS_RULES.iter().position(|r| Some(*r) == class.rule) else {
                continue;
            };
            for phrase in (class.phrases)(vocab) {
                let key = phrase_key(phrase);
                let bad = |reason: String| GrammarError::BadPhrase {
                    field: class.field,
                    phrase: phrase.to_string(),
                    reason,
                };
                if key.is_empty() {
                    return Err(bad("it is empty".into()));
                }
                if let Some(c) = key.chars().find(|c| !is_phrase_char(*c)) {
                    return Err(bad(format!("character `{c}` cannot appear in a phrase")));
                }
                lex.insert(&key, index as u16);
            }
        }
        Ok(lex)
    }

    fn insert(&mut self, key: &str, class: u16) {
        let mut node = ROOT;
        for word in key.split(' ') {
            let next_word = self.words.len() as u32;
            let word = *self
                .words
                .entry(word.to_ascii_lowercase())
                .or_insert(next_word);
            let next_node = self.finals.len() as u32;
            node = *self.edges.entry((node, word)).or_insert(next_node);
            if node == next_node {
                self.finals.push(Vec::new());
            }
        }
        let finals = &mut self.finals[node as usize];
        if !finals.contains(&class) {
            finals.push(class);
        }
    }

    /// The class matches of `text`.
    pub fn lattice<'l>(&'l self, text: &str) -> Lattice<'l> {
        let lower = text.to_ascii_lowercase();
        let mut words = Vec::new();
        let mut start = None;
        for (i, c) in text
            .char_indices()
            .chain(std::iter::once((text.len(), ' ')))
        {
            match (is_word_char(c) && i < text.len(), start) {
                (true, None) => start = Some(i),
                (false, Some(s)) => {
                    words.push(Word {
                        start: s,
                        end: i,
                        id: self.words.get(&lower[s..i]).copied(),
                    });
                    start = None;
                }
                _ => {}
            }
        }
        let classes = CLASS_RULES.len();
        let mut lattice = Lattice {
            lexicon: self,
            lower,
            word_at: vec![u32::MAX; text.len() + 1],
            ends: vec![0; words.len() * classes],
            words,
        };
        for w in 0..lattice.words.len() {
            lattice.word_at[lattice.words[w].start] = w as u32;
            let (first, end) = (lattice.words[w].id, lattice.words[w].end);
            let mut found = Vec::new();
            lattice.walk(first, end, w + 1, text, |class, end| {
                found.push((class, end))
            });
            for (class, end) in found {
                lattice.ends[w * classes + class] = end as u32;
            }
        }
        lattice
    }
}

struct Word {
    start: usize,
    end: usize,
    id: Option<u32>,
}

/// The class matches of one input.
pub(crate) struct Lattice<'l> {
    lexicon: &'l Lexicon,
    lower: String,
    words: Vec<Word>,
    /// The word starting at each byte offset, or `u32::MAX`.
    word_at: Vec<u32>,
    /// `ends[word * classes + class]`: where the longest phrase of the class starting at that
    /// word ends, or 0 for none (a phrase is never empty, so it never ends at 0).
    ends: Vec<u32>,
}

impl Lattice<'_> {
    /// Where the longest phrase of `class` that starts at byte `pos` of `text` ends.
    pub fn end(&self, class: usize, pos: usize, text: &str) -> Option<usize> {
        match self.word_at.get(pos) {
            Some(&w) if w != u32::MAX => {
                let end = self.ends[w as usize * CLASS_RULES.len() + class];
                (end != 0).then_some(end as usize)
            }
            _ => self.end_within_word(class, pos, text),
        }
    }

    /// A class asked for inside a word (no rule of the structure does this today, but the
    /// matching must not depend on it): the first word of the phrase is the rest of that word.
    fn end_within_word(&self, class: usize, pos: usize, text: &str) -> Option<usize> {
        let rest = text.get(pos..)?;
        let len = rest.find(|c| !is_word_char(c)).unwrap_or(rest.len());
        if len == 0 {
            return None;
        }
        let first = self.lexicon.words.get(&self.lower[pos..pos + len]).copied();
        let next = self.words.partition_point(|w| w.start < pos + len);
        let mut best = None;
        self.walk(first, pos + len, next, text, |c, end| {
            if c == class {
                best = Some(end);
            }
        });
        best
    }

    /// Follows the trie from a first word (its id and end) through the words from index
    /// `next` on, calling `found(class, end)` for each phrase end, shortest first.
    fn walk(
        &self,
        first: Option<u32>,
        first_end: usize,
        next: usize,
        text: &str,
        mut found: impl FnMut(usize, usize),
    ) {
        let (mut id, mut end, mut next) = (first, first_end, next);
        let mut node = ROOT;
        while let Some(word) = id {
            let Some(&child) = self.lexicon.edges.get(&(node, word)) else {
                return;
            };
            node = child;
            for &class in &self.lexicon.finals[node as usize] {
                found(class as usize, end);
            }
            // The next word of a phrase follows after separators only: a comma ends it.
            let Some(w) = self.words.get(next) else {
                return;
            };
            if !text[end..w.start].chars().all(is_sep) {
                return;
            }
            (id, end, next) = (w.id, w.end, next + 1);
        }
    }
}
