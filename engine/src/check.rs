//! `beliefnav check`: validates a map or a rule file and reports every problem found, as miette
//! diagnostics pointing into the file, instead of stopping at the first one like the loaders do.
//!
//! A map check ([`check_map_file`]) reads the file once for spans and once through the normal
//! loader, then re-runs the per-area validation of [`Map::from_raw`](crate::map::Map::from_raw)
//! on the raw data so that all problems are listed: duplicate ids, broken polygons, overlaps,
//! doors to unknown or distant areas, unreachable areas, areas without words to match and
//! unknown categories. A rule check ([`check_rules_file`]) reports the load error of
//! [`Rules::load`](crate::rules::Rules::load) (with its span) or, when the file loads, phrases
//! claimed by two competing vocabulary classes and synonyms listed in two groups.
//!
//! Problems are [`Finding`]s with a [`Severity`]: an error means the engine would refuse the
//! file; a warning means it loads but probably does not do what its author meant.
//!
//! ```
//! use beliefnav_engine::check::{check_map_file, known_categories};
//! use beliefnav_engine::rules::MapParams;
//! let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
//! let map = format!("{root}/maps/office.ron");
//! let report = check_map_file(map.as_ref(), None, &MapParams::default(), &known_categories(None));
//! assert!(!report.has_errors(), "{}", report.summary());
//! ```

mod links;
mod locate;
mod map;
mod names;
mod overlap;
mod rules;

use std::fmt;
use std::sync::Arc;

use miette::{Diagnostic, LabeledSpan, NamedSource, SourceCode, SourceSpan};

pub use map::{check_map_file, check_map_file_with, check_raw_map};
pub use rules::{check_rules_file, check_rules_file_with};

use crate::rules::RuleFile;

/// Categories every map loader produces or documents; anything else is probably a typo.
pub const KNOWN_CATEGORIES: &[&str] = &[
    "room",
    "area",
    "corridor",
    "exit",
    "entrance",
    "stairs",
    "elevator",
    "escalator",
    "ramp",
    "restroom",
    "kitchen",
    "lab",
    "office",
    "lobby",
    "storage",
    "structure",
];

/// Findings of one kind beyond this many are folded into one ([`Report::fold`]).
pub const MAX_FINDINGS_PER_KIND: usize = 5;
/// Examples a folded finding names.
const FOLD_EXAMPLES: usize = 5;

/// Overlaps smaller than this many square metres are drawing noise, not a problem.
pub const OVERLAP_MIN_M2: f64 = 0.5;
/// ...and so are overlaps below this fraction of the smaller area.
pub const OVERLAP_MIN_FRACTION: f64 = 0.05;
/// A listed door may join areas at most this far apart (metres) before it is reported.
pub const DOOR_MAX_GAP_M: f64 = 0.5;

/// [`KNOWN_CATEGORIES`], the categories of the built-in IMDF table and, when given, the rule
/// file's `updates.corridor_categories`: the list to pass to [`check_map_file`].
pub fn known_categories(rules: Option<&RuleFile>) -> Vec<String> {
    let mut out: Vec<String> = KNOWN_CATEGORIES.iter().map(|c| c.to_string()).collect();
    let imdf = crate::map::imdf::ImdfCategories::default();
    out.extend(imdf.units.values().map(|c| c.category.clone()));
    let osm = crate::map::osm_tags::OsmTags::default();
    out.extend(osm.categories().map(str::to_string));
    if let Some(r) = rules {
        out.extend(r.updates.corridor_categories.iter().cloned());
    }
    let mut seen = std::collections::HashSet::new();
    out.retain(|c| seen.insert(c.to_lowercase()));
    out
}

/// How bad a finding is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// The engine refuses the file (or would misbehave on it).
    Error,
    /// The file loads, but probably not as meant.
    Warning,
}

/// One problem, renderable with miette's handlers (its label points into [`Finding::source`]).
#[derive(Debug, Clone)]
pub struct Finding {
    pub severity: Severity,
    /// Stable code, e.g. `beliefnav::check::duplicate_id`.
    pub code: &'static str,
    pub message: String,
    /// How to fix it.
    pub help: Option<String>,
    /// The area the finding is about, when there is one.
    pub area: Option<String>,
    /// Where in the file, when it could be located.
    pub span: Option<SourceSpan>,
    /// Text of the label at `span`.
    pub label: String,
    /// The file the span points into (shared by the findings of one report).
    pub source: Option<Arc<NamedSource<String>>>,
    /// How many problems it stands for: 1, or more for findings of one kind folded into one
    /// ([`Report::fold`]).
    pub count: usize,
}

impl Finding {
    pub(crate) fn new(severity: Severity, code: &'static str, message: impl Into<String>) -> Self {
        Finding {
            severity,
            code,
            message: message.into(),
            help: None,
            area: None,
            span: None,
            label: "here".into(),
            source: None,
            count: 1,
        }
    }

    pub(crate) fn error(code: &'static str, message: impl Into<String>) -> Self {
        Finding::new(Severity::Error, code, message)
    }

    pub(crate) fn warning(code: &'static str, message: impl Into<String>) -> Self {
        Finding::new(Severity::Warning, code, message)
    }

    pub(crate) fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    pub(crate) fn maybe_help(mut self, help: Option<String>) -> Self {
        self.help = help;
        self
    }

    pub(crate) fn area(mut self, id: &str) -> Self {
        self.area = Some(id.to_string());
        self
    }

    pub(crate) fn at(mut self, span: Option<SourceSpan>) -> Self {
        if span.is_some() {
            self.span = span;
        }
        self
    }

    pub(crate) fn label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// The text the span covers, when both are known (handy in tests).
    pub fn spanned_text(&self) -> Option<&str> {
        let (span, src) = (self.span?, self.source.as_deref()?);
        src.inner().get(span.offset()..span.offset() + span.len())
    }
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Finding {}

impl Diagnostic for Finding {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(self.code))
    }

    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display + 'a>)
    }

    fn source_code(&self) -> Option<&dyn SourceCode> {
        self.span?;
        self.source.as_deref().map(|s| s as &dyn SourceCode)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let span = self.span?;
        self.source.as_ref()?;
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(
            Some(self.label.clone()),
            span,
        ))))
    }
}

/// Everything a check found, in file order of the checks (map level, areas, overlaps, doors,
/// reachability, words, categories).
#[derive(Debug, Clone, Default)]
pub struct Report {
    pub findings: Vec<Finding>,
    /// The checked file's text (for an IMDF folder, its `unit.geojson`).
    pub source: Option<Arc<NamedSource<String>>>,
    /// Per kind, the findings kept in `findings` and the problems counted past them: a kind
    /// is folded anyway, so 2,000 copies of one square (two million overlapping pairs) keep
    /// six findings, not two million (900 MB).
    kinds: std::collections::HashMap<&'static str, (usize, usize)>,
}

/// Findings of one kind kept before the rest are only counted: more than
/// [`MAX_FINDINGS_PER_KIND`], so that the kind is folded, and enough for [`FOLD_EXAMPLES`]
/// examples. Every producer of a report calls [`Report::fold`], which adds the counted rest.
const KEEP_PER_KIND: usize = MAX_FINDINGS_PER_KIND + 1 + FOLD_EXAMPLES;

impl Report {
    pub(crate) fn new(source: Option<Arc<NamedSource<String>>>) -> Self {
        Report {
            findings: Vec::new(),
            source,
            kinds: Default::default(),
        }
    }

    /// Adds a finding; it points into the report's file unless it brought its own.
    pub(crate) fn push(&mut self, mut f: Finding) {
        let (kept, past) = self.kinds.entry(f.code).or_default();
        if *kept >= KEEP_PER_KIND {
            *past += f.count;
            return;
        }
        *kept += 1;
        if f.source.is_none() {
            f.source = self.source.clone();
        }
        self.findings.push(f);
    }

    pub fn errors(&self) -> impl Iterator<Item = &Finding> {
        self.findings
            .iter()
            .filter(|f| f.severity == Severity::Error)
    }

    pub fn warnings(&self) -> impl Iterator<Item = &Finding> {
        self.findings
            .iter()
            .filter(|f| f.severity == Severity::Warning)
    }

    pub fn has_errors(&self) -> bool {
        self.errors().next().is_some()
    }

    /// Problems found that make the file unusable, folded ones counted one by one.
    pub fn error_count(&self) -> usize {
        self.errors().map(|f| f.count).sum()
    }

    /// Problems found that let the file load, folded ones counted one by one.
    pub fn warning_count(&self) -> usize {
        self.warnings().map(|f| f.count).sum()
    }

    /// Folds the findings of each kind (code) with more than `max` of them into one, at the
    /// place of the first: its message, then how many more there are and the first few areas
    /// (or messages) they are about. 40,000 unconnected squares gave 40,000 warnings, and each
    /// one printed re-read the whole file to find its line: a kind is said once, with a count.
    pub fn fold(&mut self, max: usize) {
        let mut per_code: std::collections::HashMap<&'static str, usize> = Default::default();
        for f in &self.findings {
            *per_code.entry(f.code).or_default() += 1;
        }
        // Problems counted but not kept (see `push`) belong to their kind's folded finding.
        let past: Vec<(&'static str, usize)> = self
            .kinds
            .iter_mut()
            .map(|(code, (_, past))| (*code, std::mem::take(past)))
            .filter(|(_, n)| *n > 0)
            .collect();
        for (code, n) in &past {
            *per_code.entry(code).or_default() += n;
        }
        if per_code.values().all(|&n| n <= max) {
            return;
        }
        let mut kept: Vec<Finding> = Vec::new();
        // kind -> (index of its folded finding in `kept`, examples of the others)
        let mut folded: std::collections::HashMap<&'static str, (usize, Vec<String>)> =
            Default::default();
        for f in std::mem::take(&mut self.findings) {
            if per_code[f.code] <= max {
                kept.push(f);
                continue;
            }
            match folded.get_mut(f.code) {
                None => {
                    folded.insert(f.code, (kept.len(), Vec::new()));
                    kept.push(f);
                }
                Some((at, examples)) => {
                    kept[*at].count += f.count;
                    if examples.len() < FOLD_EXAMPLES {
                        examples.push(match &f.area {
                            Some(a) => format!("`{a}`"),
                            None => f.message.clone(),
                        });
                    }
                }
            }
        }
        for (code, n) in past {
            if let Some((at, _)) = folded.get(code) {
                kept[*at].count += n;
            }
        }
        for (at, examples) in folded.into_values() {
            let f = &mut kept[at];
            let more = f.count - 1;
            let shown = examples.len();
            let rest = if more > shown {
                format!(" and {} more", more - shown)
            } else {
                String::new()
            };
            f.message = format!(
                "{}; and {more} more like it: {}{rest}",
                f.message,
                examples.join(", ")
            );
        }
        self.findings = kept;
    }

    /// "2 errors, 1 warning".
    pub fn summary(&self) -> String {
        let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
        format!(
            "{}, {}",
            plural(self.error_count(), "error"),
            plural(self.warning_count(), "warning")
        )
    }
}

/// Lower-cases a capitalised word after `: ` ("invalid: Unexpected field" from ron), leaving
/// acronyms ("RON") and quoted text alone.
pub(crate) fn lowercase_clauses(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut quoted = false;
    let mut chars = message.chars().peekable();
    let mut after_colon = false;
    while let Some(c) = chars.next() {
        let next_lower = chars.peek().is_some_and(|n| n.is_lowercase());
        if after_colon && !quoted && c.is_uppercase() && next_lower {
            out.extend(c.to_lowercase());
        } else {
            out.push(c);
        }
        after_colon =
            (!quoted && c == ':' && chars.peek() == Some(&' ')) || (after_colon && c == ' ');
        if c == '`' {
            quoted = !quoted;
        }
    }
    out
}

/// "`a`, `b`, `c` and 4 more", from items already quoted.
pub(crate) fn listed(items: Vec<String>, max: usize) -> String {
    let mut out = items
        .iter()
        .take(max)
        .cloned()
        .collect::<Vec<_>>()
        .join(", ");
    if items.len() > max {
        out.push_str(&format!(" and {} more", items.len() - max));
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn clauses_are_lowercased_but_not_acronyms_or_quotes() {
        let m =
            super::lowercase_clauses("map `A: Bc` is not valid RON: Unexpected field: Xy (at 1:2)");
        assert_eq!(
            m,
            "map `A: Bc` is not valid RON: unexpected field: xy (at 1:2)"
        );
    }
}
