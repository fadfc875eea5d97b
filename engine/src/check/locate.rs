//! Finding things in map text for spans: where a map file names its areas, doors and start,
//! read with the rule file's tokenizer ([`crate::rules::spans`]), and re-indenting minified JSON
//! so that a diagnostic shows one line of it.
//!
//! It never fails: a lookup that finds nothing just leaves the finding without a span.

use std::collections::HashMap;

use miette::SourceSpan;

use crate::rules::spans::{key_at, span, tokens, Kind, Tok};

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

#[cfg(test)]
mod tests {
    use super::*;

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
}
