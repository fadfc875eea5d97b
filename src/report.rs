//! How errors reach the terminal: miette's own handler, behind a wrapper that bounds what a
//! message can echo.
//!
//! Input comes from other tools: a minified GeoJSON file is one line of megabytes, a phrase can
//! be 100,000 characters. Shown as is, such a snippet floods the terminal, and miette's graphical
//! handler panics outright on a column past 65,535. So every source snippet is cut to a window
//! of a few dozen characters around each label (with the true line and column in its header),
//! and message, help and label texts are clipped.

use std::fmt;

use beliefnav_engine::limits::clip;
use miette::{
    Diagnostic, LabeledSpan, MietteError, MietteSpanContents, ReportHandler, Severity, SourceCode,
    SourceSpan, SpanContents,
};

/// Longest message, help or label text shown, in characters.
const MAX_TEXT: usize = 2000;
/// Characters of source shown before a label's start...
const BEFORE: usize = 40;
/// ...and at most this many from it on.
const AFTER: usize = 80;
/// Lines longer than this (in bytes) are windowed; shorter ones are shown whole.
const LONG_LINE: usize = 200;

/// Installs the bounded handler in front of miette's default one.
pub fn install() {
    let _ = miette::set_hook(Box::new(|_| {
        Box::new(Bounded {
            inner: miette::MietteHandlerOpts::new().build(),
        })
    }));
}

struct Bounded {
    inner: miette::MietteHandler,
}

impl ReportHandler for Bounded {
    fn debug(&self, error: &dyn Diagnostic, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.inner.debug(&Clipped::new(error), f)
    }
}

/// A diagnostic seen through the limits: clipped texts, windowed source, clipped labels.
struct Clipped<'a> {
    inner: &'a dyn Diagnostic,
    message: String,
    help: Option<String>,
    source: Option<Window<'a>>,
    labels: Option<Vec<LabeledSpan>>,
}

impl<'a> Clipped<'a> {
    fn new(inner: &'a dyn Diagnostic) -> Self {
        // Messages echo phrases and file contents: no terminal escape gets through.
        let message = crate::render::printable_lines(&clip(&inner.to_string(), MAX_TEXT));
        let help = inner
            .help()
            .map(|h| crate::render::printable_lines(&clip(&h.to_string(), MAX_TEXT)));
        let source = inner.source_code().map(|s| Window { inner: s });
        let labels = inner.labels().map(|ls| {
            ls.map(|l| {
                let (start, len) = (l.offset(), l.len());
                // The window shows at most AFTER characters (4 bytes each at most) of a label.
                let len = len.min(4 * AFTER);
                let len = match &source {
                    Some(w) => w.char_safe_len(start, len),
                    None => len,
                };
                let text = l.label().map(|t| crate::render::printable(t, 200));
                LabeledSpan::new_with_span(text, SourceSpan::from((start, len)))
            })
            .collect()
        });
        Clipped {
            inner,
            message,
            help,
            source,
            labels,
        }
    }
}

impl fmt::Debug for Clipped<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl fmt::Display for Clipped<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Clipped<'_> {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.inner.source()
    }
}

impl Diagnostic for Clipped<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.inner.code()
    }

    fn severity(&self) -> Option<Severity> {
        self.inner.severity()
    }

    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display + 'b>)
    }

    fn url<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.inner.url()
    }

    fn source_code(&self) -> Option<&dyn SourceCode> {
        self.source.as_ref().map(|s| s as &dyn SourceCode)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        self.labels
            .as_ref()
            .map(|l| Box::new(l.iter().cloned()) as Box<dyn Iterator<Item = LabeledSpan>>)
    }

    fn related<'b>(&'b self) -> Option<Box<dyn Iterator<Item = &'b dyn Diagnostic> + 'b>> {
        self.inner.related()
    }

    fn diagnostic_source(&self) -> Option<&dyn Diagnostic> {
        self.inner.diagnostic_source()
    }
}

/// Source code whose long lines are shown as a window around the span asked for.
struct Window<'a> {
    inner: &'a dyn SourceCode,
}

impl Window<'_> {
    /// `len` shortened so that `start + len` falls on a character boundary of the source.
    fn char_safe_len(&self, start: usize, len: usize) -> usize {
        let Ok(c) = self.inner.read_span(&SourceSpan::from((start, len)), 0, 0) else {
            return len;
        };
        let Ok(text) = std::str::from_utf8(c.data()) else {
            return len;
        };
        let mut end = (start - c.span().offset() + len).min(text.len());
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        (c.span().offset() + end).saturating_sub(start)
    }
}

impl SourceCode for Window<'_> {
    fn read_span<'b>(
        &'b self,
        span: &SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn SpanContents<'b> + 'b>, MietteError> {
        let whole = self.inner.read_span(span, before, after)?;
        let data = whole.data();
        let Ok(text) = std::str::from_utf8(data) else {
            return Ok(whole);
        };
        if text.lines().all(|l| l.len() <= LONG_LINE) {
            return Ok(whole);
        }
        // Only the line holding the span's start, cut around it.
        let base = whole.span().offset();
        let at = span.offset().saturating_sub(base).min(text.len());
        let at = floor_boundary(text, at);
        let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[at..].find('\n').map_or(text.len(), |i| at + i);
        // Asked for the span alone (the header's line:col), start at it exactly.
        let keep = if before == 0 && after == 0 { 0 } else { BEFORE };
        let from = match keep {
            0 => at,
            k => text[line_start..at]
                .char_indices()
                .rev()
                .nth(k - 1)
                .map_or(line_start, |(i, _)| line_start + i),
        };
        let to = text[at..line_end]
            .char_indices()
            .nth(AFTER.max(span.len().min(AFTER)))
            .map_or(line_end, |(i, _)| at + i);
        // A label at the end of the line sits on its newline: keep it.
        let to = if to == line_end && to < text.len() {
            to + 1
        } else {
            to
        };
        let line = whole.line() + text[..from].matches('\n').count();
        let column = if line == whole.line() {
            whole.column() + text[..from].chars().count()
        } else {
            text[line_start..from].chars().count()
        };
        Ok(Box::new(MietteSpanContents::new_named(
            whole.name().unwrap_or("input").to_string(),
            &data[from..to],
            SourceSpan::from((base + from, to - from)),
            line,
            column,
            1,
        )))
    }
}

fn floor_boundary(text: &str, mut at: usize) -> usize {
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}
