//! Parses a destination phrase: the lexer finds where each vocabulary class matches, the
//! structure (compiled at build time) runs over the input, and the [`Builder`] makes the
//! [`Command`] tree with spans into the user's input.

use std::sync::OnceLock;

use miette::NamedSource;
use pest::iterators::Pair;

use crate::ast::*;
use crate::error::{GrammarError, ParseError};
use crate::lexer::{is_word_char, Lexicon};
use crate::normalize::Normalized;
use crate::vm::{rule_index, Run};
use crate::vocabulary::{phrase_key, Vocabulary};

mod coordinate;
mod counting;
mod past;
mod relation;

/// The structural grammar, as written; build.rs compiles it into the tables `vm.rs` runs.
pub const STRUCTURE: &str = include_str!("phrase.pest");

/// The grammar for one vocabulary: the structure, shared by all, and the vocabulary's phrases.
#[derive(Debug, Clone)]
pub struct Grammar {
    lexicon: Lexicon,
    vocab: Vocabulary,
    normalised: crate::resolve::Normalised,
}

type P<'a> = Pair<'a, &'static str>;

impl Grammar {
    /// Builds the grammar for `vocab`, in time linear in its phrases. Fails on unusable phrases.
    pub fn compile(vocab: Vocabulary) -> Result<Self, GrammarError> {
        Ok(Grammar {
            lexicon: Lexicon::new(&vocab)?,
            normalised: crate::resolve::Normalised::new(&vocab),
            vocab,
        })
    }

    pub fn vocabulary(&self) -> &Vocabulary {
        &self.vocab
    }

    /// Runs the structure from `command` over normalised text.
    fn run<'i>(
        &self,
        text: &'i str,
    ) -> Result<pest::iterators::Pairs<'i, &'static str>, pest::error::Error<&'static str>> {
        static COMMAND: OnceLock<usize> = OnceLock::new();
        let start =
            *COMMAND.get_or_init(|| rule_index("command").expect("phrase.pest has `command`"));
        // pest reads the limit when a parse starts; it is one setting for the process, and every
        // grammar sets its own before each parse.
        pest::set_call_limit(std::num::NonZeroUsize::new(self.vocab.max_parse_calls));
        let lattice = self.lexicon.lattice(text);
        Run {
            text,
            lattice: &lattice,
        }
        .parse(start)
    }

    /// Parses a destination command.
    pub fn parse(&self, input: &str) -> Result<Command, ParseError> {
        self.parse_with(input, &|_: &str| false)
    }

    /// Parses a destination command; `is_place_word` says which words name something on the
    /// map, so they are never read as a typo of a relation word ("hood" stays "hood").
    pub fn parse_with(
        &self,
        input: &str,
        is_place_word: &dyn Fn(&str) -> bool,
    ) -> Result<Command, ParseError> {
        let err =
            |message: String, span: (usize, usize), label: &str, help: Option<String>| ParseError {
                message,
                src: NamedSource::new("phrase", shown(input)),
                span: span.into(),
                label: label.to_string(),
                help,
            };
        if !input.chars().any(is_word_char) {
            return Err(err(
                "the destination phrase is empty".into(),
                (0, input.len()),
                "nothing here",
                Some("say where to go, e.g. `the meeting room near the north exit`".into()),
            ));
        }
        let chars = input.chars().count();
        if chars > self.vocab.max_phrase_chars {
            return Err(err(
                format!("the phrase is {chars} characters long; at most {} are accepted", self.vocab.max_phrase_chars),
                (0, input.len()),
                "too long",
                Some("describe only the destination, or raise `vocabulary.max_phrase_chars` in the rule file".into()),
            ));
        }
        let mut norm = Normalized::new(input);
        norm.join_compounds(&|w| self.vocab.compounds.iter().any(|c| phrase_key(c) == w));
        norm.split_units(&|w| self.vocab.units.contains_key(w), is_place_word);
        let corrections = self.correct_typos(&mut norm, input, is_place_word);
        let relations = norm
            .text
            .split([' ', ',', ';', '-'])
            .filter(|w| self.vocab.relation_starts().contains(&w.to_lowercase()))
            .count();
        if relations > self.vocab.max_relations {
            return Err(err(
                format!(
                    "the phrase holds {relations} relation words; at most {} are accepted",
                    self.vocab.max_relations
                ),
                (0, input.len()),
                "too many relations",
                Some("describe the destination with fewer relations, or raise `vocabulary.max_relations` in the rule file".into()),
            ));
        }
        // A beginning no reading takes ("where are the gents' at the west end"): what follows
        // it is read, and the beginning is reported (see `readable_after_skipping`).
        let mut skipped: Option<Token> = None;
        let blank: Normalized;
        let (pairs, unread) = match self.run(&norm.text) {
            Ok(p) => (p, None),
            Err(e) if matches!(e.variant, pest::error::ErrorVariant::CustomError { .. }) => {
                // The call limit: no reading is tried again, each would hit it too.
                return Err(err(
                    format!(
                        "the phrase is too tangled to read: it took more than {} steps",
                        self.vocab.max_parse_calls
                    ),
                    (0, input.len()),
                    "this phrase",
                    Some("say the destination more simply (a place, then a few relations), or raise `vocabulary.max_parse_calls` in the rule file".into()),
                ));
            }
            Err(e) => {
                // Where reading stopped, and whether a place is all that is missing at the end:
                // both the fallback and the error need them.
                let stop = match e.location {
                    pest::error::InputLocation::Pos(p) => p,
                    pest::error::InputLocation::Span((s, _)) => s,
                };
                let missing_place = self.missing_place(&norm);
                let beginning = self.readable_beginning(&norm, stop);
                // A beginning of nothing but vocabulary ("please" of "please that's the
                // kitchen") names no place: reading on after a skipped word is tried first.
                let skipping = match &beginning {
                    Some((_, end, _)) if !self.names_something(&norm.text[..*end]) => {
                        self.readable_after_skipping(&norm)
                    }
                    Some(_) => None,
                    None if missing_place => {
                        return Err(self.explain(input, &norm, stop, missing_place))
                    }
                    None => self.readable_after_skipping(&norm),
                };
                match (skipping, beginning) {
                    (Some((upto, tail)), _) => {
                        skipped = Some(token_of(input, 0, norm.original(upto)));
                        blank = norm.blanked(upto);
                        let end = tail.map_or(blank.text.len(), |t| t.0);
                        let unread = tail.map(|t| token_of(input, norm.original(t.1), input.len()));
                        match self.run(&blank.text[..end]) {
                            Ok(pairs) => (pairs, unread),
                            Err(_) => return Err(self.explain(input, &norm, stop, false)),
                        }
                    }
                    (None, Some((pairs, _, rest))) => {
                        let span = Span::new(norm.original(rest), input.len());
                        let token = Token {
                            text: span.text(input).trim().to_string(),
                            span,
                        };
                        // Only punctuation after the readable part: nothing was left unread.
                        let read_on = token.text.chars().any(is_word_char);
                        (pairs, read_on.then_some(token))
                    }
                    (None, None) => return Err(self.explain(input, &norm, stop, missing_place)),
                }
            }
        };
        let b = Builder {
            vocab: &self.vocab,
            norm: &norm,
            input,
        };
        let command = pairs.into_iter().next().ok_or_else(|| {
            err(
                "the phrase could not be read".into(),
                (0, input.len()),
                "here",
                None,
            )
        })?;
        let mut command = b.command(command, input);
        crate::resolve::resolve(&mut command, &self.vocab, &self.normalised);
        command.corrections = corrections;
        command.unread = unread;
        command.skipped = skipped;
        Ok(command)
    }

    /// A sentence whose first words no reading takes ("where are the gents' toilets at the
    /// west end", "right, so, the kitchen") is not an error either: the first word from which
    /// the rest reads (whole, or its readable beginning) starts the destination, and the words
    /// before it are reported as not understood. At most a few words are skipped, so a phrase
    /// that reads nowhere stays the error that names what was expected. Returns where the
    /// reading starts and, when the end is not read either, where the unread rest starts.
    fn readable_after_skipping(
        &self,
        norm: &Normalized,
    ) -> Option<(usize, Option<(usize, usize)>)> {
        // Each try is one parse: a reading of the whole rest after each of up to `SKIPS`
        // words, and after the first `BEGINNINGS` also a readable beginning of the rest (up to
        // eight parses more each). A phrase that reads nowhere costs a bounded number of parses.
        const SKIPS: usize = 16;
        const BEGINNINGS: usize = 6;
        let text = &norm.text;
        let is_break = |c: char| !is_word_char(c);
        // Starts of words after the first, in order.
        let starts = text
            .char_indices()
            .filter(|&(i, c)| !is_break(c) && i > 0 && text[..i].ends_with(is_break))
            .map(|(i, _)| i)
            .take(SKIPS);
        // The earliest start that reads wins, so the most of the sentence is kept.
        for (k, start) in starts.enumerate() {
            let blank = norm.blanked(start);
            let stop = match self.run(&blank.text) {
                Ok(_) => return Some((start, None)),
                Err(e) => match e.location {
                    pest::error::InputLocation::Pos(p) => p,
                    pest::error::InputLocation::Span((s, _)) => s,
                },
            };
            if k < BEGINNINGS && stop > start {
                if let Some((_, end, rest)) = self.readable_beginning(&blank, stop) {
                    if self.names_something(&blank.text[..end]) {
                        return Some((start, Some((end, rest))));
                    }
                }
            }
        }
        None
    }

    /// A sentence that reads well up to a point and then goes on in words the structure does
    /// not know ("the printer, the one my colleague mentioned yesterday") is not an error: its
    /// longest readable beginning, ending on a word before the point where reading stopped, is
    /// the destination, and the rest is reported as not understood. So is a phrase cut short
    /// after a word that is no relation ("the kitchen that's"; a relation cut short is a
    /// relation with no place, grammar `dangling`). Returns the pairs, where the readable part ends and where the unread rest starts, in the
    /// normalised text.
    fn readable_beginning<'n>(
        &self,
        norm: &'n Normalized,
        stop: usize,
    ) -> Option<(pest::iterators::Pairs<'n, &'static str>, usize, usize)> {
        // Each try is one parse; a handful of words back from the failure is where the
        // readable part ends, if anywhere.
        const TRIES: usize = 8;
        let text = &norm.text;
        let stop = stop.min(text.len());
        // The lexer's word boundary: normalised text has no other whitespace than spaces.
        let is_break = |c: char| !is_word_char(c);
        // Ends of words at or before the stop, nearest first.
        let ends = text[..stop]
            .char_indices()
            .rev()
            .filter(|&(i, c)| !is_break(c) && text[i + c.len_utf8()..].starts_with(is_break))
            .map(|(i, c)| i + c.len_utf8());
        for end in ends.take(TRIES) {
            if let Ok(pairs) = self.run(&text[..end]) {
                let rest = end + text[end..].len() - text[end..].trim_start_matches(is_break).len();
                return Some((pairs, end, rest));
            }
        }
        None
    }

    /// Whether `text` holds a word that does more than open the sentence ("please", "that's",
    /// "go to the"): something that may name or place a place.
    fn names_something(&self, text: &str) -> bool {
        text.split(|c: char| !is_word_char(c))
            .filter(|w| !w.is_empty())
            .any(|w| !self.vocab.is_opener_word(&w.to_lowercase()))
    }

    /// Whether appending a place makes the phrase parse: then a place is what is missing at
    /// the end ("the room next to"), whatever word the parser happened to stop at.
    fn missing_place(&self, norm: &Normalized) -> bool {
        self.run(&format!("{} kitchen", norm.text.trim_end()))
            .is_ok()
    }

    /// Reads a word one edit away from exactly one relation or filler word as that word
    /// ("betwen", "accross", "nxt to"), by the edit-distance rule area words follow. Words the
    /// vocabulary or the map already know are left alone.
    fn correct_typos(
        &self,
        norm: &mut Normalized,
        input: &str,
        is_place_word: &dyn Fn(&str) -> bool,
    ) -> Vec<Correction> {
        let mut out = Vec::new();
        let mut words: Vec<(usize, usize)> = Vec::new();
        let mut start = None;
        for (i, c) in norm
            .text
            .char_indices()
            .chain(std::iter::once((norm.text.len(), ' ')))
        {
            let letter = c.is_alphabetic() || c == '\'';
            match (letter, start) {
                (true, None) => start = Some(i),
                (false, Some(s)) => {
                    words.push((s, i));
                    start = None;
                }
                _ => {}
            }
        }
        // Right to left, so earlier offsets stay valid while words change length.
        for (s, e) in words.into_iter().rev() {
            let written = norm.text[s..e].to_lowercase();
            let len = written.chars().count();
            if len < 3 || self.vocab.is_word(&written) || is_place_word(&written) {
                continue;
            }
            let mut close = self
                .vocab
                .typo_targets()
                .iter()
                // A four-letter target only takes a dropped letter ("nxt" for "next"): "booth"
                // must not read as "both", nor "rest" as "west".
                // Nor is a real four-letter word read as a longer one ("long" is not "along").
                // Nor a three-letter word that is the target less its last letter: that is
                // usually a real word ("sit" for "sits"), not a slip of the hand.
                .filter(|t| {
                    let n = t.chars().count();
                    // One edit changes the length by one at most: the cheap test first, as the
                    // distance is computed for every word of every phrase.
                    n.abs_diff(len) <= 1
                        && ((n >= 5 && len >= 5)
                            || (n == 4 && len == 3 && !t.starts_with(&written)))
                })
                .filter(|t| strsim::damerau_levenshtein(&written, t) == 1);
            let (Some(target), None) = (close.next(), close.next()) else {
                continue;
            };
            let span = Span::new(norm.original(s), norm.original_end(e));
            out.push(Correction {
                span,
                written: span.text(input).to_string(),
                read_as: target.clone(),
            });
            norm.replace(s, e, target);
        }
        out.reverse();
        out
    }

    fn explain(
        &self,
        input: &str,
        norm: &Normalized,
        pos: usize,
        missing_place: bool,
    ) -> ParseError {
        let at = norm.original(pos);
        // The word at the failure point and the vocabulary phrase just before it tell the user
        // the most: "`next to` needs a place after it".
        let rest = &norm.text[pos.min(norm.text.len())..];
        let word: String = rest
            .trim_start()
            .split([' ', ',', ';'])
            .next()
            .unwrap_or("")
            .to_string();
        let before = norm.text[..pos.min(norm.text.len())].trim_end();
        let last_word = before.rsplit([' ', ',', ';']).next().unwrap_or("");
        let (word, pos, before) = if missing_place {
            (String::new(), norm.text.len(), norm.text.trim_end())
        } else {
            (word, pos, before)
        };
        let last_word = if missing_place {
            before.rsplit([' ', ',', ';']).next().unwrap_or("")
        } else {
            last_word
        };
        let at = if missing_place {
            input.trim_end().len()
        } else {
            at
        };
        let rest = if missing_place { "" } else { rest };
        let (message, label, help) = if word.is_empty() {
            (
                format!(
                    "the phrase ends after `{}` but a place was expected",
                    shown(last_word)
                ),
                "a place is missing here".to_string(),
                Some(format!(
                    "finish the description, e.g. `{} the kitchen`",
                    shown(before.rsplit(',').next().unwrap_or(before).trim())
                )),
            )
        } else {
            (
                format!("cannot read `{}` here", shown(&word)),
                "unexpected word".to_string(),
                Some("a destination is a place (`the kitchen`), optionally followed by relations such as `near X`, `north of X`, `between X and Y`".into()),
            )
        };
        let end = if word.is_empty() {
            input.len()
        } else {
            norm.original_end(pos + rest.len() - rest.trim_start().len() + word.len())
        };
        ParseError {
            message,
            src: NamedSource::new("phrase", shown(input)),
            span: (at, end.saturating_sub(at)).into(),
            label,
            help,
        }
    }
}

struct Builder<'a> {
    vocab: &'a Vocabulary,
    norm: &'a Normalized,
    input: &'a str,
}

impl<'a> Builder<'a> {
    fn span(&self, p: &P) -> Span {
        let s = p.as_span();
        Span::new(
            self.norm.original(s.start()),
            self.norm.original_end(s.end()),
        )
    }

    fn input_text(&self, start: usize, end: usize) -> &str {
        self.input.get(start..end).unwrap_or("")
    }

    fn token(&self, p: &P) -> Token {
        Token {
            text: phrase_key(p.as_str()),
            span: self.span(p),
        }
    }

    fn command(&self, p: P, input: &str) -> Command {
        let mut opener = None;
        let mut destination = None;
        let mut origin = None;
        for c in p.into_inner() {
            match c.as_rule() {
                // The relation of "coming from X, go to ..." is one of the destination's.
                "origin_lead" => {
                    let wrapped = c.into_inner().next().expect("grammar: an origin");
                    origin = Some(self.constraint_of(wrapped));
                }
                "lead" => opener = Some(self.token(&c)),
                "destination" => destination = Some(self.destination(c)),
                _ => {}
            }
        }
        let mut destination = destination.unwrap_or_else(|| Description {
            span: Span::new(0, input.len()),
            head: NounPhrase::default(),
            constraints: vec![],
            appositions: vec![],
        });
        destination.constraints.extend(origin);
        Command {
            input: input.to_string(),
            corrections: Vec::new(),
            opener,
            destination,
            unread: None,
            skipped: None,
            door: false,
            whole_map: false,
        }
    }

    fn destination(&self, p: P) -> Description {
        let mut head: Option<Description> = None;
        let mut appositions: Vec<Description> = Vec::new();
        let mut last_end = p.as_span().start();
        for c in p.into_inner() {
            // The link's words (the conjunction, a clause opener) are pairs of their own.
            let (start, end) = (c.as_span().start(), c.as_span().end());
            let link = c.as_span().get_input().get(last_end..start).unwrap_or("");
            if matches!(c.as_rule(), "description" | "attachment") {
                last_end = end;
            }
            match c.as_rule() {
                "description" => head = Some(self.description(c)),
                "attachment" => {
                    if let Some(d) = c.into_inner().find(|d| d.as_rule() == "description") {
                        let a = self.clause_landmark(self.description(d));
                        let a = match appositions.last_mut().or(head.as_mut()) {
                            Some(part) if self.only_conjunction(link) => {
                                coordinate::coordinate(part, a).err()
                            }
                            _ => Some(a),
                        };
                        appositions.extend(a);
                    }
                }
                _ => {}
            }
        }
        let mut d = head.expect("grammar: destination starts with a description");
        d.appositions = appositions;
        counting::attach_orders(&mut d);
        d
    }

    fn description(&self, p: P) -> Description {
        let span = self.span(&p);
        let mut head = NounPhrase::default();
        let mut constraints = Vec::new();
        let mut ways = Vec::new();
        for c in p.into_inner() {
            match c.as_rule() {
                "np" | "side_np" | "way_np" | "joined_np" => head = self.np(c),
                "constraint" => match self.run_way(&c) {
                    // The way is the head's: "the corridor that runs north-south" is "the
                    // north-south corridor"; what it runs past stays a relation.
                    Some((way, past)) => {
                        ways.push(way);
                        if past {
                            constraints.push(self.constraint(c));
                        }
                    }
                    None => constraints.push(self.constraint(c)),
                },
                _ => {}
            }
        }
        head.orientations.extend(ways);
        Description {
            span,
            head,
            constraints,
            appositions: vec![],
        }
    }

    /// The words between two parts of a destination are one conjunction ("1086 and 1087",
    /// not "1086, the one that" nor "1086, and that").
    fn only_conjunction(&self, link: &str) -> bool {
        let mut words = link
            .split(|ch: char| !is_word_char(ch))
            .filter(|w| !w.is_empty());
        matches!((words.next(), words.next()), (Some(w), None) if self.vocab.conjunctions.iter().any(|c| c == w))
    }

    /// "(the space) that the main entrance opens into": a clause that is a noun phrase and an
    /// adjacency phrase with no place after it says the head stands in that relation to the
    /// noun phrase. These relations are symmetric (a shared door, a shared wall, facing each
    /// other), so it is the relation with the noun phrase as its landmark.
    fn clause_landmark(&self, d: Description) -> Description {
        let trailing = match d.constraints.as_slice() {
            [c] if matches!(c.relation, Relation::Unknown { landmark: None, .. }) => {
                self.vocab.adjacency.get(&c.phrase.text).copied()
            }
            _ => None,
        };
        let (Some(kind), false) = (trailing, d.head.is_empty()) else {
            return d;
        };
        let mut d = d;
        let mut c = d.constraints.pop().expect("one constraint");
        let head = std::mem::take(&mut d.head);
        let span = head.span.unwrap_or(d.span);
        c.relation = Relation::Adjacency {
            kind,
            landmark: Box::new(Description {
                span,
                head,
                constraints: vec![],
                appositions: vec![],
            }),
        };
        d.constraints.push(c);
        d
    }

    /// The axis a `runs` clause gives its head ("that runs north-south"; "running east" runs
    /// east-west), and whether it names what the head runs past.
    fn run_way(&self, c: &P) -> Option<(DirWord, bool)> {
        let runs = c.clone().into_inner().find(|k| k.as_rule() == "runs")?;
        let mut parts = runs.into_inner();
        let way = parts.find(|k| matches!(k.as_rule(), "K_ORIENT" | "K_DIR"))?;
        let token = self.token(&way);
        let angle = if way.as_rule() == "K_ORIENT" {
            self.vocab.orientations.get(&token.text).copied()
        } else {
            self.vocab
                .directions
                .get(&token.text)
                .map(|a| a.rem_euclid(180.0))
        }
        .unwrap_or(0.0);
        let past = parts.any(|k| k.as_rule() == "landmark");
        Some((DirWord { token, angle }, past))
    }

    fn np(&self, p: P) -> NounPhrase {
        let mut np = NounPhrase {
            span: Some(self.span(&p)),
            ..Default::default()
        };
        for c in p.into_inner() {
            match c.as_rule() {
                "head_word" => np.words.push(Token {
                    text: c.as_str().to_lowercase(),
                    span: self.span(&c),
                }),
                "dir_adj" => {
                    if let Some(k) = c.into_inner().next() {
                        np.directions.push(self.dir_word(&k));
                    }
                }
                "K_SIZE" => {
                    let token = self.token(&c);
                    let order = self
                        .vocab
                        .sizes
                        .get(&token.text)
                        .copied()
                        .unwrap_or(SizeOrder::Larger);
                    np.sizes.push(SizeWord {
                        token,
                        order,
                        compares: false,
                        extreme: false,
                    });
                }
                "K_ORIENT" => {
                    let token = self.token(&c);
                    let angle = self
                        .vocab
                        .orientations
                        .get(&token.text)
                        .copied()
                        .unwrap_or(0.0);
                    np.orientations.push(DirWord { token, angle });
                }
                "K_SHAPE" => {
                    let token = self.token(&c);
                    let order = self
                        .vocab
                        .shapes
                        .get(&token.text)
                        .copied()
                        .unwrap_or(ShapeOrder::Elongated);
                    np.shapes.push((token, order));
                }
                "K_DEPTH" => {
                    let token = self.token(&c);
                    let order = self
                        .vocab
                        .depths
                        .get(&token.text)
                        .copied()
                        .unwrap_or(DepthOrder::Inner);
                    np.depths.push((token, order));
                }
                "near_adj" => {
                    np.farthest = c.clone().into_inner().any(|k| k.as_rule() == "K_FAR");
                    np.nearest = Some(self.token(&c));
                }
                "K_OTHER" => np.other = Some(self.token(&c)),
                "together" => np.together = Some(self.token(&c)),
                "K_ORDINAL" => {
                    let token = self.token(&c);
                    let rank = self.vocab.ordinals.get(&token.text).copied().unwrap_or(1);
                    np.ordinal = Some((token, rank));
                }
                "K_NUMBER" => {
                    let token = self.token(&c);
                    let n = self
                        .vocab
                        .group_counts
                        .get(&token.text)
                        .copied()
                        .unwrap_or(1);
                    np.count = Some((token, n));
                }
                _ => np.dummies.push(self.token(&c)),
            }
        }
        np
    }

    fn dir_word(&self, k: &P) -> DirWord {
        let token = self.token(k);
        let angle = self
            .vocab
            .directions
            .get(&token.text)
            .copied()
            .unwrap_or(0.0);
        DirWord { token, angle }
    }

    fn landmark(&self, p: P) -> Box<Description> {
        let d = p
            .into_inner()
            .next()
            .expect("grammar: landmark holds a description");
        Box::new(self.description(d))
    }

    fn constraint(&self, p: P) -> Constraint {
        let span = self.span(&p);
        let mut dummies = Vec::new();
        let mut tight = 1.0;
        let mut rel = None;
        for c in p.into_inner() {
            match c.as_rule() {
                "K_DUMMY" => dummies.push(self.token(&c)),
                "K_TIGHT" => {
                    let t = self.token(&c);
                    tight *= self.vocab.tighteners.get(&t.text).copied().unwrap_or(1.0);
                    dummies.push(t);
                }
                _ => rel = Some(c),
            }
        }
        let rel = rel.expect("grammar: a constraint holds a relation");
        self.build_constraint(span, dummies, tight, rel)
    }

    /// A relation written with no dummies or tighteners in front ("coming from X, ...").
    fn constraint_of(&self, rel: P) -> Constraint {
        self.build_constraint(self.span(&rel), Vec::new(), 1.0, rel)
    }
}

/// The phrase as an error shows it under its labels: control and bidi characters become `?`,
/// one per byte, so that nothing typed can drive the terminal and every span still points at
/// the same bytes.
fn shown(input: &str) -> String {
    let hidden = |c: char| {
        (c.is_control() && c != '\t' && c != '\n')
            || matches!(c, '\u{200e}' | '\u{200f}' | '\u{061c}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
    };
    input
        .chars()
        .map(|c| {
            if hidden(c) {
                "?".repeat(c.len_utf8())
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// The token of `input[start..end]` (input byte offsets), without the spaces around it.
fn token_of(input: &str, start: usize, end: usize) -> Token {
    let raw = &input[start..end];
    let lead = raw.len() - raw.trim_start().len();
    let text = raw.trim();
    let span = Span::new(start + lead, start + lead + text.len());
    Token {
        text: text.to_string(),
        span,
    }
}
