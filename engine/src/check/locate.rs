//! Finding things in file text for spans: a small tokenizer shared by RON and JSON (strings,
//! identifiers, numbers, punctuation; comments skipped), and what the checks look up with it.
//!
//! It never fails: text it does not understand becomes punctuation, and a lookup that finds
//! nothing just leaves the finding without a span.

use std::collections::HashMap;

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

    fn is(&self, c: char) -> bool {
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
fn key_at(toks: &[Tok], i: usize) -> Option<&str> {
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

/// Where a map file names its areas, doors and start.
#[derive(Debug, Default)]
pub(crate) struct MapSpans {
    /// id -> each `id: "X"` in file order.
    ids: HashMap<String, Vec<SourceSpan>>,
    /// (area, other) as written: a RON door tuple or a GeoJSON `doors` entry of `area`.
    doors: HashMap<(String, String), SourceSpan>,
    start: Option<SourceSpan>,
}

impl MapSpans {
    pub fn scan(text: &str) -> Self {
        let toks = tokens(text);
        let mut spans = MapSpans::default();
        let mut owner: Option<String> = None;
        let mut i = 0;
        while i < toks.len() {
            match key_at(&toks, i) {
                Some("id") => {
                    if let Some(v) = toks
                        .get(i + 2)
                        .filter(|t| !matches!(t.kind, Kind::Punct(_)))
                    {
                        let id = v.word().unwrap_or_default().to_string();
                        spans
                            .ids
                            .entry(id.clone())
                            .or_default()
                            .push(span(toks[i].start, v.end));
                        owner = Some(id);
                    }
                }
                Some("start") => {
                    let v = toks[i + 2..]
                        .iter()
                        .take(3)
                        .find(|t| matches!(t.kind, Kind::Str(_)));
                    spans.start = v.map(|t| span(t.start, t.end));
                }
                Some("doors") if toks.get(i + 2).is_some_and(|t| t.is('[')) => {
                    i = spans.scan_doors(&toks, i + 2, owner.as_deref());
                    continue;
                }
                _ => {}
            }
            i += 1;
        }
        spans
    }

    /// Reads the door list opening at token `open`; returns the token after it.
    fn scan_doors(&mut self, toks: &[Tok], open: usize, owner: Option<&str>) -> usize {
        let mut depth = 0;
        let mut i = open;
        while i < toks.len() {
            let t = &toks[i];
            match &t.kind {
                Kind::Punct('[' | '(' | '{') => depth += 1,
                Kind::Punct(']' | ')' | '}') => {
                    depth -= 1;
                    if depth == 0 {
                        return i + 1;
                    }
                }
                Kind::Str(a) if i > 0 && toks[i - 1].is('(') => {
                    // RON: ("a", "b")
                    if let (Some(Kind::Str(b)), Some(close)) =
                        (toks.get(i + 2).map(|t| &t.kind), toks.get(i + 3))
                    {
                        if toks[i + 1].is(',') && close.is(')') {
                            self.doors
                                .entry((a.clone(), b.clone()))
                                .or_insert(span(toks[i - 1].start, close.end));
                        }
                    }
                }
                Kind::Str(b) if depth == 1 => {
                    // GeoJSON: "doors": ["b", ...] in the properties of `owner`.
                    if let Some(a) = owner {
                        self.doors
                            .entry((a.to_string(), b.clone()))
                            .or_insert(span(t.start, t.end));
                    }
                }
                _ => {}
            }
            i += 1;
        }
        i
    }

    /// The `nth` (0-based) `id: "X"` of area `id`, or its last one.
    pub fn id(&self, id: &str, nth: usize) -> Option<SourceSpan> {
        let all = self.ids.get(id)?;
        all.get(nth).or(all.last()).copied()
    }

    /// The door joining `a` and `b`, in either order.
    pub fn door(&self, a: &str, b: &str) -> Option<SourceSpan> {
        let key = |x: &str, y: &str| (x.to_string(), y.to_string());
        self.doors
            .get(&key(a, b))
            .or_else(|| self.doors.get(&key(b, a)))
            .copied()
    }

    pub fn start(&self) -> Option<SourceSpan> {
        self.start
    }
}

/// Whether the text has a line too long to show in a diagnostic (minified JSON).
pub(crate) fn has_long_lines(text: &str) -> bool {
    text.lines().any(|l| l.len() > 1000)
}

/// Re-indents minified JSON, keeping every token and its order, so that a diagnostic shows one
/// feature's line instead of the whole file. Arrays of numbers stay on one line.
pub(crate) fn reindent(text: &str) -> String {
    let toks = tokens(text);
    let mut out = String::with_capacity(text.len() + text.len() / 4);
    // one entry per open bracket: does it break lines?
    let mut open: Vec<bool> = Vec::new();
    let newline = |out: &mut String, depth: usize| {
        out.push('\n');
        out.push_str(&"  ".repeat(depth));
    };
    for (i, t) in toks.iter().enumerate() {
        let raw = &text[t.start..t.end];
        match t.kind {
            Kind::Punct('{' | '[') => {
                let inline = t.is('[')
                    && toks
                        .get(i + 1)
                        .is_some_and(|n| matches!(n.kind, Kind::Num(_) | Kind::Punct(']')));
                out.push_str(raw);
                open.push(!inline);
                if !inline {
                    newline(&mut out, open.len());
                }
            }
            Kind::Punct('}' | ']') => {
                if open.pop().unwrap_or(false) {
                    newline(&mut out, open.len());
                }
                out.push_str(raw);
            }
            Kind::Punct(',') if open.last().copied().unwrap_or(false) => {
                out.push(',');
                newline(&mut out, open.len());
            }
            Kind::Punct(',') => out.push_str(", "),
            Kind::Punct(':') => out.push_str(": "),
            _ => out.push_str(raw),
        }
    }
    out.push('\n');
    out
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
    fn finds_ids_doors_and_start_in_ron_and_json() {
        let ron =
            r#"(start: Some("a"), areas: [(id: "a"), (id: "b"), (id: "a")], doors: [("a", "b")])"#;
        let s = MapSpans::scan(ron);
        let at = |sp: SourceSpan| &ron[sp.offset()..sp.offset() + sp.len()];
        assert_eq!(at(s.id("a", 1).unwrap()), r#"id: "a""#);
        assert!(s.id("a", 1).unwrap().offset() > s.id("b", 0).unwrap().offset());
        assert_eq!(at(s.door("b", "a").unwrap()), r#"("a", "b")"#);
        assert_eq!(at(s.start().unwrap()), r#""a""#);
        let json = r#"{"features": [{"properties": {"id": 7, "doors": ["x"]}}, {"id":"x"}]}"#;
        let s = MapSpans::scan(json);
        assert_eq!(&json[s.id("7", 0).unwrap().offset()..][..7], r#""id": 7"#);
        assert!(s.door("x", "7").is_some() && s.id("x", 0).is_some());
        assert!(MapSpans::scan("\"unterminated").id("x", 0).is_none());
    }

    #[test]
    fn reindent_keeps_tokens_and_breaks_objects() {
        let text = r#"{"a":[{"id":"x","c":[[1,2],[3,4]]},{"id":"y, z"}],"b":[]}"#;
        let pretty = reindent(text);
        assert!(
            pretty.lines().any(|l| l.trim() == r#""id": "x","#),
            "{pretty}"
        );
        assert!(
            pretty.contains("[1, 2]") && pretty.contains(r#""y, z""#),
            "{pretty}"
        );
        let words = |t: &str| tokens(t).into_iter().map(|t| t.kind).collect::<Vec<_>>();
        assert_eq!(words(&pretty), words(text));
        assert!(!has_long_lines(&pretty) && has_long_lines(&"x".repeat(2000)));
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
