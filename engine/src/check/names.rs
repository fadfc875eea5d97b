//! Naming checks: areas with no words a phrase could match, and unknown categories.

use std::collections::HashSet;

use super::map::Ctx;
use super::{listed, Finding, Report};
use crate::map::geojson::did_you_mean;

/// An id people can say, which the term index keeps as one word: a room number ("124",
/// "B3-117", "p-1") or a short word ("kitchen"); not a UUID or a long generated id.
pub(super) fn sayable_id(id: &str) -> bool {
    let n = id.chars().count();
    let plain = id
        .chars()
        .all(|c| c.is_alphanumeric() || matches!(c, '-' | '.' | '_'));
    let digits = id.chars().any(|c| c.is_ascii_digit());
    plain && n > 0 && if digits { n <= 8 } else { n <= 16 }
}

pub(super) fn check_words(ctx: &Ctx, report: &mut Report) {
    for (i, a) in ctx.raw.areas.iter().enumerate() {
        let blank = |s: &Option<String>| s.as_deref().is_none_or(|x| x.trim().is_empty());
        if a.id.trim().is_empty()
            || sayable_id(&a.id)
            || !blank(&a.name)
            || a.aliases.iter().any(|x| !x.trim().is_empty())
            || !blank(&a.subcategory)
        {
            continue;
        }
        let message = format!("area `{}` has no name, aliases, subcategory or room-number id: it is only matchable by its category `{}`", a.id, a.category);
        let help = "add a `name`, `aliases` or a `subcategory` so that a phrase can single it out";
        report.push(
            ctx.about(
                Finding::warning("beliefnav::check::no_words", message)
                    .help(help)
                    .label("no words to match"),
                i,
            ),
        );
    }
}

pub(super) fn check_categories(ctx: &Ctx, known: &[String], report: &mut Report) {
    let known_lower: HashSet<String> = known.iter().map(|k| k.trim().to_lowercase()).collect();
    // category -> its areas, in order of first use
    let mut unknown: Vec<(&str, Vec<usize>)> = Vec::new();
    for (i, a) in ctx.raw.areas.iter().enumerate() {
        if known_lower.contains(&a.category.trim().to_lowercase()) {
            continue;
        }
        match unknown.iter_mut().find(|(c, _)| *c == a.category) {
            Some((_, v)) => v.push(i),
            None => unknown.push((&a.category, vec![i])),
        }
    }
    for (category, areas) in unknown {
        let first = &ctx.raw.areas[areas[0]].id;
        let what = match category.trim() {
            "" => "no category".to_string(),
            c => format!("unknown category `{c}`"),
        };
        let message = match areas.len() {
            1 => format!("area `{first}` has {what}"),
            k => format!(
                "{k} areas ({}) have {what}",
                listed(
                    areas
                        .iter()
                        .map(|&i| format!("`{}`", ctx.raw.areas[i].id))
                        .collect(),
                    5
                )
            ),
        };
        let list = known.join(", ");
        let help = match did_you_mean(category, known.iter().map(String::as_str)) {
            Some(d) => format!("{d} the known categories are: {list}"),
            None => format!(
                "use one of the known categories ({list}) and put the finer kind in `subcategory`"
            ),
        };
        report.push(
            ctx.about(
                Finding::warning("beliefnav::check::unknown_category", message)
                    .help(help)
                    .label(what.clone()),
                areas[0],
            ),
        );
    }
}
