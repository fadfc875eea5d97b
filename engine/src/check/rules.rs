//! Rule-file checks: the load error of [`Rules::from_str`] with a span, or, for a file that
//! loads, phrases two competing vocabulary classes both claim and synonyms in two groups.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use beliefnav_grammar::{phrase_key, GrammarError};
use miette::NamedSource;

use super::{Finding, Report};
use crate::rules::spans::{
    item_span, key_span, literal_span, outline, token_at, value_span_in, Item, Kind,
};
use crate::rules::{Rules, RulesError};
use crate::text::words;

/// Checks a rule file. Never fails: a file that does not load gives one error finding.
pub fn check_rules_file(path: &Path) -> Report {
    check_rules_file_with(path, crate::limits::DEFAULT_MAX_FILE_BYTES)
}

/// [`check_rules_file`] for a file of at most `max_bytes`.
pub fn check_rules_file_with(path: &Path, max_bytes: u64) -> Report {
    let name = path.display().to_string();
    if let Err(e) = crate::limits::check_file(path, max_bytes, "rule file", "`--max-file-bytes`") {
        let mut report = Report::new(None);
        report.push(Finding::error("beliefnav::limit", e.message).maybe_help(e.help));
        return report;
    }
    let text = match crate::limits::read_regular_text(path, max_bytes) {
        Ok(t) => t,
        Err(e) => {
            let mut report = Report::new(None);
            let message = format!("cannot read rule file `{name}`: {e}");
            report.push(
                Finding::error("beliefnav::rules::io", message)
                    .help("check the path given to --rules"),
            );
            return report;
        }
    };
    let source = Arc::new(NamedSource::new(name.clone(), text.clone()));
    let mut report = Report::new(Some(source));
    let items = outline(&text);
    match Rules::from_str(&text, &name) {
        Err(e) => report.push(load_error(e, &text, &items)),
        Ok(rules) => {
            conflicts(&rules, &items, &mut report);
            synonym_groups(&rules, &items, &mut report);
        }
    }
    report.fold(super::MAX_FINDINGS_PER_KIND);
    report
}

fn load_error(e: RulesError, text: &str, items: &[Item]) -> Finding {
    let help = miette::Diagnostic::help(&e).map(|h| h.to_string());
    let message = super::lowercase_clauses(&e.to_string());
    let (code, span) = match &e {
        RulesError::Io { .. } => ("beliefnav::rules::io", None),
        RulesError::Syntax { span, .. } => (
            "beliefnav::rules::syntax",
            Some(token_at(text, span.offset()).unwrap_or(*span)),
        ),
        RulesError::Value { name, .. } => ("beliefnav::rules::value", value_span_in(items, name)),
        RulesError::Limit(_) => ("beliefnav::limit", None),
        RulesError::Matcher { .. } => (
            "beliefnav::rules::matcher",
            key_span(items, "matching.default_matcher"),
        ),
        RulesError::Grammar(GrammarError::BadPhrase { field, phrase, .. }) => (
            "beliefnav::rules::phrase",
            literal_span(items, &format!("vocabulary.{field}"), phrase),
        ),
        RulesError::Grammar(_) => ("beliefnav::grammar::compile", None),
    };
    Finding::error(code, message).maybe_help(help).at(span)
}

/// Phrases two classes competing for one grammar slot both list (`Vocabulary::conflicts`).
fn conflicts(rules: &Rules, items: &[Item], report: &mut Report) {
    for (phrase, a, b) in rules.file.vocabulary.conflicts() {
        let paths = [format!("vocabulary.{a}"), format!("vocabulary.{b}")];
        let later = items
            .iter()
            .filter(|i| {
                !i.key
                    && paths.contains(&i.path)
                    && matches!(&i.tok.kind, Kind::Str(s) if phrase_key(s) == phrase)
            })
            .max_by_key(|i| i.tok.start);
        let message = format!("phrase `{phrase}` is in both `vocabulary.{a}` and `vocabulary.{b}`");
        let help = format!("both classes can stand in the same place of a phrase, so one of the two readings never happens: keep `{phrase}` in only one of `{a}` and `{b}`");
        report.push(
            Finding::warning("beliefnav::check::phrase_conflict", message)
                .help(help)
                .at(later.map(item_span))
                .label(format!("also in `{a}`")),
        );
    }
}

/// Synonym phrases listed in two different groups: only the first group ever gets them.
fn synonym_groups(rules: &Rules, items: &[Item], report: &mut Report) {
    let groups = &rules.file.synonyms;
    let lits: Vec<&Item> = items
        .iter()
        .filter(|i| !i.key && i.path == "synonyms")
        .collect();
    let flat: Vec<(usize, &String)> = groups
        .iter()
        .enumerate()
        .flat_map(|(g, ps)| ps.iter().map(move |p| (g, p)))
        .collect();
    // Literals line up with the phrases when the file lists them plainly (it always does).
    let aligned = lits.len() == flat.len()
        && lits
            .iter()
            .zip(&flat)
            .all(|(i, (_, p))| i.tok.kind == Kind::Str(p.to_string()));
    let mut first: HashMap<String, usize> = HashMap::new();
    for (k, (g, phrase)) in flat.iter().enumerate() {
        let key = words(phrase).join(" ");
        if key.is_empty() {
            continue;
        }
        let owner = *first.entry(key.clone()).or_insert(*g);
        if owner == *g {
            continue;
        }
        let name = |g: usize| groups[g].first().map_or("?", String::as_str).to_string();
        let (mine, theirs) = (name(*g), name(owner));
        let message = format!("synonym `{phrase}` is in two groups, `{theirs}` and `{mine}`");
        let help = format!("a phrase names one kind of place: remove `{phrase}` from one group (as it is, it always means `{theirs}`)");
        let at = if aligned {
            Some(item_span(lits[k]))
        } else {
            lits.iter()
                .rev()
                .find(|i| i.tok.kind == Kind::Str(phrase.to_string()))
                .map(|i| item_span(i))
        };
        report.push(
            Finding::warning("beliefnav::check::synonym_twice", message)
                .help(help)
                .at(at)
                .label(format!("also in the `{theirs}` group")),
        );
    }
}
