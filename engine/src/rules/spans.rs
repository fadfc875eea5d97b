//! Where things are in rule-file text, for spans in diagnostics: a small tokenizer shared by
//! RON and JSON (strings, identifiers, numbers, punctuation; comments skipped), the outline of a
//! RON file (every key and string with its dotted path) and the lookups of a parameter in it.
//!
//! It never fails: text it does not understand becomes punctuation, and a lookup that finds
//! nothing just leaves the diagnostic without a span. The map check (`check::locate`) reads map
//! files with the same tokenizer.

use miette::SourceSpan;

#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Kind {
    /// A string literal, unescaped.
    Str(String),
    Ident(String),
    Num(String),
    Punct(char),
}

#[derive(Debug, Clone)]
pub(crate) struct Tok {
    pub kind: Kind,
    pub start: usize,
    pub end: usize,
}

impl Tok {
    /// The text of a string, identifier or number token.
    pub fn word(&self) -> Option<&str> {
        match &self.kind {
            Kind::Str(s) | Kind::Ident(s) | Kind::Num(s) => Some(s),
            Kind::Punct(_) => None,
        }
    }

    pub fn is(&self, c: char) -> bool {
        self.kind == Kind::Punct(c)
    }
}

pub(crate) fn span(start: usize, end: usize) -> SourceSpan {
    (start, end.saturating_sub(start)).into()
}

/// Splits RON or JSON text into tokens.
pub(crate) fn tokens(text: &str) -> Vec<Tok> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let next = b.get(i + 1).copied();
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c == b'/' && next == Some(b'/') {
            i = text[i..].find('\n').map_or(b.len(), |n| i + n);
        } else if c == b'/' && next == Some(b'*') {
            i = text[i + 2..].find("*/").map_or(b.len(), |n| i + 2 + n + 2);
        } else if c == b'"' {
            let (s, end) = string(text, i);
            out.push(Tok {
                kind: Kind::Str(s),
                start: i,
                end,
            });
            i = end;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let end = run(b, i, |c| c.is_ascii_alphanumeric() || c == b'_');
            out.push(Tok {
                kind: Kind::Ident(text[i..end].to_string()),
                start: i,
                end,
            });
            i = end;
        } else if c.is_ascii_digit()
            || (matches!(c, b'-' | b'+') && next.is_some_and(|n| n.is_ascii_digit()))
        {
            let end = run(b, i + 1, |c| {
                c.is_ascii_alphanumeric() || matches!(c, b'.' | b'_' | b'+' | b'-')
            });
            out.push(Tok {
                kind: Kind::Num(text[i..end].to_string()),
                start: i,
                end,
            });
            i = end;
        } else {
            let ch = text[i..].chars().next().unwrap_or('?');
            let end = i + ch.len_utf8();
            out.push(Tok {
                kind: Kind::Punct(ch),
                start: i,
                end,
            });
            i = end;
        }
    }
    out
}

fn run(b: &[u8], from: usize, ok: impl Fn(u8) -> bool) -> usize {
    let mut j = from;
    while j < b.len() && ok(b[j]) {
        j += 1;
    }
    j
}

/// The string literal opening at `start`: its unescaped text and the offset after its closing
/// quote (the end of the text when it is never closed).
fn string(text: &str, start: usize) -> (String, usize) {
    let mut s = String::new();
    let mut chars = text[start + 1..].char_indices();
    while let Some((k, c)) = chars.next() {
        match c {
            '"' => return (s, start + 1 + k + 1),
            '\\' => match chars.next().map(|(_, e)| e) {
                Some('n') => s.push('\n'),
                Some('t') => s.push('\t'),
                Some('r') => s.push('\r'),
                Some('u') => {
                    // JSON `\uXXXX` or RON `\u{X..}`; best effort, the text is only for lookups.
                    let rest = &text[start + 1 + k + 2..];
                    let (hex, consumed) = match rest.strip_prefix('{') {
                        Some(r) => {
                            let h = r.split('}').next().unwrap_or("");
                            (h, h.chars().count() + 2)
                        }
                        None => {
                            let h = rest.get(..4).unwrap_or("");
                            (h, h.chars().count())
                        }
                    };
                    if let Some(ch) = u32::from_str_radix(hex, 16).ok().and_then(char::from_u32) {
                        s.push(ch);
                    }
                    for _ in 0..consumed {
                        chars.next();
                    }
                }
                Some(other) => s.push(other),
                None => break,
            },
            c => s.push(c),
        }
    }
    (s, text.len())
}

/// Whether token `i` is a key: an identifier or string followed by `:` (not `::`).
pub(crate) fn key_at(toks: &[Tok], i: usize) -> Option<&str> {
    let colon = toks.get(i + 1)?;
    let after = toks.get(i + 2);
    if !colon.is(':') || after.is_some_and(|t| t.is(':') && t.start == colon.end) {
        return None;
    }
    match &toks[i].kind {
        Kind::Ident(k) | Kind::Str(k) => Some(k),
        _ => None,
    }
}

/// A token of a RON file with the dotted path of keys it sits under (`updates.rho`).
#[derive(Debug, Clone)]
pub(crate) struct Item {
    pub path: String,
    pub tok: Tok,
    /// The token is a key (`rho:`); the span then runs to the end of its value.
    pub key: bool,
    pub end: usize,
}

/// Every key and string literal of a RON file, with its path.
pub(crate) fn outline(text: &str) -> Vec<Item> {
    let toks = tokens(text);
    let mut stack: Vec<Option<String>> = vec![None];
    let mut out = Vec::new();
    let joined = |stack: &[Option<String>]| {
        stack
            .iter()
            .flatten()
            .cloned()
            .collect::<Vec<_>>()
            .join(".")
    };
    for (i, t) in toks.iter().enumerate() {
        match &t.kind {
            Kind::Punct('(' | '[' | '{') => stack.push(None),
            Kind::Punct(')' | ']' | '}') if stack.len() > 1 => {
                stack.pop();
            }
            Kind::Ident(k) if key_at(&toks, i).is_some() => {
                if let Some(last) = stack.last_mut() {
                    *last = Some(k.clone());
                }
                let value = toks
                    .get(i + 2)
                    .filter(|v| !matches!(v.kind, Kind::Punct(_)));
                let end = value.map_or(toks[i + 1].end, |v| v.end);
                out.push(Item {
                    path: joined(&stack),
                    tok: t.clone(),
                    key: true,
                    end,
                });
            }
            Kind::Str(_) => out.push(Item {
                path: joined(&stack),
                tok: t.clone(),
                key: false,
                end: t.end,
            }),
            _ => {}
        }
    }
    out
}

/// The token at or around byte `offset`, for widening a one-character error span.
pub(crate) fn token_at(text: &str, offset: usize) -> Option<SourceSpan> {
    let toks = tokens(text);
    let hit = toks.iter().find(|t| t.start <= offset && offset < t.end)?;
    hit.word().map(|_| span(hit.start, hit.end))
}

/// The span of an outline item: a key through the end of its value, or a string literal.
pub(crate) fn item_span(i: &Item) -> SourceSpan {
    span(i.tok.start, i.end)
}

/// The key `path` (`updates.rho`), through the end of its value.
pub(crate) fn key_span(items: &[Item], path: &str) -> Option<SourceSpan> {
    items
        .iter()
        .find(|i| i.key && i.path == path)
        .map(item_span)
}

/// The string literal `text` under `path`.
pub(crate) fn literal_span(items: &[Item], path: &str, text: &str) -> Option<SourceSpan> {
    items
        .iter()
        .find(|i| !i.key && i.path == path && i.tok.kind == Kind::Str(text.to_string()))
        .map(item_span)
}

/// Where the parameter `name` is set: `updates.rho`, or `vocabulary.proximity["near"]` for an
/// entry of a map (its key literal).
pub(crate) fn value_span(text: &str, name: &str) -> Option<SourceSpan> {
    value_span_in(&outline(text), name)
}

/// [`value_span`] in an outline already made.
pub(crate) fn value_span_in(items: &[Item], name: &str) -> Option<SourceSpan> {
    match name.split_once('[') {
        Some((base, key)) => literal_span(items, base, key.trim_end_matches(']').trim_matches('"')),
        None => key_span(items, name),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_skip_comments_and_unescape() {
        let t =
            tokens("// c \"x\"\n(id: \"a\\\"b\", /* \"y\" */ n: -1.5e3, u: \"\\u00e9\\u{e9}\")");
        let words: Vec<&str> = t.iter().filter_map(Tok::word).collect();
        assert_eq!(words, ["id", "a\"b", "n", "-1.5e3", "u", "éé"]);
    }

    #[test]
    fn outline_gives_key_paths() {
        let items = outline("(updates: (rho: -1.0, cats: [\"a\"]), map: (rho: 2))");
        let keys: Vec<&str> = items.iter().map(|i| i.path.as_str()).collect();
        assert_eq!(
            keys,
            [
                "updates",
                "updates.rho",
                "updates.cats",
                "updates.cats",
                "map",
                "map.rho"
            ]
        );
    }
}
