//! Input clean-up before parsing, keeping a map back to the user's byte offsets.
//!
//! People type curly apostrophes, quotes and sentence punctuation; the grammar only needs words,
//! spaces, hyphens, commas and semicolons. Every output byte remembers the input byte it came
//! from, so spans in errors and traces point into what the user actually wrote.

/// Normalised text plus the offset map.
pub struct Normalized {
    pub text: String,
    /// `origin[i]` is the input byte offset of output byte `i`; one extra entry for the end.
    origin: Vec<usize>,
}

impl Normalized {
    pub fn new(input: &str) -> Self {
        let mut text = String::with_capacity(input.len());
        let mut origin = Vec::with_capacity(input.len() + 1);
        let chars: Vec<(usize, char)> = input.char_indices().collect();
        for (k, &(at, c)) in chars.iter().enumerate() {
            let prev = k.checked_sub(1).map(|p| chars[p].1);
            let next = chars.get(k + 1).map(|n| n.1);
            let out = match c {
                // A hyphen inside a token with a digit ("c-n-1", "B3-2-117") is part of an id, not a
                // word break like the one in "north-east": keep it as a non-breaking hyphen.
                '-' if token_has_digit(&chars, k) => '\u{2011}',
                // A dash standing between words ("the west exit - the open area there") separates
                // clauses like a comma does; a hyphen inside a word ("north-east") does not.
                '-' if prev.is_some_and(char::is_whitespace)
                    && next.is_some_and(char::is_whitespace) =>
                {
                    ','
                }
                '\u{2013}' | '\u{2014}' => ',',
                '\u{2018}' | '\u{2019}' | '\u{02bc}' | '`' | '\u{00b4}' => '\'',
                // A dot inside a number ("100.1") is part of the word; elsewhere it ends a sentence.
                '.' if prev.is_some_and(|p| p.is_ascii_digit())
                    && next.is_some_and(|n| n.is_ascii_alphanumeric()) =>
                {
                    '.'
                }
                '.' | '!' | '?' | ':' | '(' | ')' | '[' | ']' | '{' | '}' | '"' | '\u{201c}'
                | '\u{201d}' | '\u{ab}' | '\u{bb}' => ' ',
                c if c.is_whitespace() => ' ',
                c => c,
            };
            let mut buf = [0u8; 4];
            for _ in 0..out.encode_utf8(&mut buf).len() {
                origin.push(at);
            }
            text.push(out);
        }
        origin.push(input.len());
        Normalized { text, origin }
    }

    /// Replaces the normalised bytes `start..end` (one word) by `word`, keeping the offset map:
    /// the new word's bytes point into the old word's, so spans still cover what was typed.
    pub fn replace(&mut self, start: usize, end: usize, word: &str) {
        let old: Vec<usize> = self.origin[start..end].to_vec();
        let mapped: Vec<usize> = (0..word.len())
            .map(|k| old[k.min(old.len().saturating_sub(1))])
            .collect();
        self.text.replace_range(start..end, word);
        self.origin.splice(start..end, mapped);
    }

    /// Maps a byte offset of the normalised text back to the input.
    /// Splits a number written against its unit ("3m", "1.5m", "2ft") into two words, for
    /// the units `is_unit` knows, unless `keep` says the word is a name on the map. The space
    /// inserted maps to the unit's first byte, so spans still point at what was typed.
    pub fn split_units(&mut self, is_unit: &dyn Fn(&str) -> bool, keep: &dyn Fn(&str) -> bool) {
        let mut at = Vec::new();
        let bytes = self.text.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            let start = i;
            while i < bytes.len() && !bytes[i].is_ascii_whitespace() {
                i += 1;
            }
            let word = &self.text[start..i];
            let digits = word
                .char_indices()
                .find(|&(_, c)| !(c.is_ascii_digit() || c == '.'))
                .map_or(word.len(), |(k, _)| k);
            let (number, rest) = word.split_at(digits);
            let unit = rest.trim_end_matches([',', '.', ';', '?', '!']);
            if digits > 0
                && number.chars().next().is_some_and(|c| c.is_ascii_digit())
                && !unit.is_empty()
                && is_unit(&unit.to_lowercase())
                && !keep(&word.to_lowercase())
            {
                at.push(start + digits);
            }
            i += 1;
        }
        for &k in at.iter().rev() {
            self.text.insert(k, ' ');
            self.origin.insert(k, self.origin[k]);
        }
    }

    /// The same text with everything before `upto` (a char boundary) blanked to spaces, byte
    /// for byte, so every offset and its origin stay as they were.
    pub fn blanked(&self, upto: usize) -> Normalized {
        let upto = upto.min(self.text.len());
        let mut text = " ".repeat(upto);
        text.push_str(&self.text[upto..]);
        Normalized {
            text,
            origin: self.origin.clone(),
        }
    }

    pub fn original(&self, offset: usize) -> usize {
        self.origin
            .get(offset)
            .copied()
            .unwrap_or_else(|| self.origin.last().copied().unwrap_or(0))
    }

    /// Maps the end of a span: the input offset just after the last byte of the span.
    pub fn original_end(&self, end: usize) -> usize {
        if end == 0 {
            return 0;
        }
        // The input character the last output byte came from, and its length in the input.
        let last = self.original(end - 1);
        let next = self.origin[end..].iter().copied().find(|&o| o > last);
        next.unwrap_or_else(|| self.origin.last().copied().unwrap_or(0))
    }

    /// Keeps a hyphen inside a word when the words on both sides of it make one of the
    /// compounds `is_compound` knows (given as "cut through", lower case): "cut-through",
    /// "check-in", "back-of-house" are one word, not a head and a relation; "north-east" still
    /// splits. The kept
    /// hyphen is the non-breaking one ids keep, so the words of the place split there again.
    pub fn join_compounds(&mut self, is_compound: &dyn Fn(&str) -> bool) {
        let mut tokens = Vec::new();
        let bytes = self.text.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            let start = i;
            while i < bytes.len() && !matches!(bytes[i], b' ' | b',' | b';') {
                i += 1;
            }
            if self.text[start..i].contains('-') {
                tokens.push((start, i));
            }
            i += 1;
        }
        // From the end, so the earlier tokens' offsets stay valid.
        for (start, end) in tokens.into_iter().rev() {
            let token = self.text[start..end].to_string();
            let parts: Vec<&str> = token.split('-').collect();
            // The whole token ("back-of-house") or two words of it ("cut-through").
            let whole = parts.len() > 2 && is_compound(&parts.join(" ").to_lowercase());
            let mut out = String::with_capacity(token.len() + 4);
            for (k, part) in parts.iter().enumerate() {
                if k > 0 {
                    let pair = format!("{} {}", parts[k - 1], part).to_lowercase();
                    out.push(if whole || is_compound(&pair) {
                        '\u{2011}'
                    } else {
                        '-'
                    });
                }
                out.push_str(part);
            }
            if out != token {
                self.replace(start, end, &out);
            }
        }
    }
}

/// Whether the whitespace-delimited token around `chars[k]` contains an ASCII digit.
fn token_has_digit(chars: &[(usize, char)], k: usize) -> bool {
    let breaks = |c: char| c.is_whitespace() || matches!(c, ',' | ';');
    let left = chars[..k].iter().rev().take_while(|x| !breaks(x.1));
    let right = chars[k + 1..].iter().take_while(|x| !breaks(x.1));
    left.chain(right).any(|x| x.1.is_ascii_digit())
}
