//! Plain words for why an area won: one sentence per update of the trace, what was read
//! through a typo, what was ignored and why, and the decision. Built only from a
//! [`Grounding`] (and, when kept, each step's full belief), so it says nothing the trace does
//! not show: an auditor can check every sentence against `eval --format json`.

use std::fmt::Write;

use crate::map::Map;
use crate::result::StepBelief;
use crate::result::{Grounding, Ranked, Status, StepKind, TraceStep};

/// Below this an area's mass counts as gone: updates floor rather than zero what they rule out.
const KEPT: f64 = 1e-4;

/// The explanation of `g` on `map`, one sentence a line. `steps` are the full beliefs from
/// a query with [`crate::Query::keep_steps`]; without them (empty) counts of candidates are left out.
pub fn explain(map: &Map, g: &Grounding, steps: &[StepBelief]) -> String {
    let mut s = String::new();
    for t in &g.typos {
        let _ = writeln!(s, "read `{}` as `{}`.", t.written, t.read_as);
    }
    for t in &g.trace {
        let listed = g.ignored.iter().any(|i| i.span == t.chain.span);
        if t.chain.kind == StepKind::Ignored && listed {
            continue;
        }
        let kept = steps
            .get(t.step)
            .and_then(|b| b.as_ref())
            .map(|b| b.iter().filter(|x| x.1 >= KEPT).count());
        let line = match t.chain.kind {
            StepKind::Precise => precise(map, g, t, kept),
            StepKind::Ignored => format!("'{}' changed nothing", t.chain.text),
            k => relation(g, t, k),
        };
        let note = match &t.note {
            Some(n) if t.chain.kind != StepKind::Precise || t.top.is_empty() => {
                format!(" ({n})")
            }
            _ => String::new(),
        };
        let _ = writeln!(s, "{line}{note}.");
    }
    for i in &g.ignored {
        let _ = match i.reason.strip_prefix("contradicted: ") {
            Some(why) => writeln!(s, "'{}' is contradicted: {why}.", i.text),
            None => writeln!(s, "did not understand '{}': {}.", i.text, i.reason),
        };
    }
    if !g.unmatched.is_empty() {
        let words: Vec<String> = g.unmatched.iter().map(|w| format!("`{w}`")).collect();
        let _ = writeln!(s, "no area matches {}.", words.join(", "));
    }
    // Before the verdict, which stays the last line.
    if let Some(why) = &g.no_plan {
        let _ = writeln!(s, "{why}.");
    }
    let _ = writeln!(s, "{}", verdict(map, g));
    s
}

/// "'the meeting room' matched `meeting room` in 11 areas of what 'near' left; meeting room
/// yosemite (124) holds 99 %".
fn precise(map: &Map, g: &Grounding, t: &TraceStep, kept: Option<usize>) -> String {
    let Some(best) = t.top.first() else {
        return format!("'{}' matched nothing on the map", t.chain.text);
    };
    // The words as written: a concept (`@kitchen`) stands for what the user said ("break room").
    let written = |w: &crate::result::WordMatch| {
        g.input
            .get(w.span[0]..w.span[1])
            .unwrap_or(w.word.trim_start_matches('@'))
            .to_string()
    };
    // A concept's words as written (`break`, `room` of `@kitchen`) only rank the areas the
    // concept matched: shown in the trace, not here.
    let restates = |w: &crate::result::WordMatch| {
        w.optional
            && t.words.iter().any(|c| {
                c.term.starts_with('@') && c.span[0] <= w.span[0] && w.span[1] <= c.span[1]
            })
    };
    // A whole name ("=north exit") restates its words: shown in the trace, not here.
    let words: Vec<String> = t
        .words
        .iter()
        .filter(|w| !restates(w))
        .filter(|w| !w.matched.is_empty() && !w.term.starts_with(crate::index::NAME_PREFIX))
        .map(|w| match w.term.starts_with(crate::eval::CONTENTS_TERM) {
            // A contents clause: which kinds' lists held its words ("listed for `kitchen`
            // (`microwave`)").
            true => {
                let best = w.matched.iter().filter(|m| m.1 >= 1.0).take(3);
                let kinds: Vec<String> = best.map(|m| format!("`{}`", m.0)).collect();
                format!("`{}` as listed for {}", written(w), kinds.join(" or "))
            }
            false => format!("`{}`", written(w)),
        })
        .collect();
    let ranked: Vec<String> = t
        .words
        .iter()
        .filter(|w| w.optional && !w.matched.is_empty() && !restates(w))
        .map(|w| format!("`{}`", written(w)))
        .collect();
    let ranked = if ranked.is_empty() {
        String::new()
    } else {
        format!(", ranked by {}", ranked.join(", "))
    };
    let matched = if words.is_empty() {
        "matched".to_string()
    } else {
        format!("matched {}", words.join(", "))
    };
    let within = if t.inputs.is_empty() {
        String::new()
    } else {
        let of: Vec<String> = t.inputs.iter().map(|&i| left_by(g, i)).collect();
        format!(" of {}", of.join(" and "))
    };
    let count = match kept {
        Some(n) => format!(" in {}{within}", areas(n)),
        None if within.is_empty() => String::new(),
        None => format!(" within{}", within.trim_start_matches(" of")),
    };
    format!(
        "'{}' {matched}{count}{ranked}; {} holds {}",
        t.chain.text,
        label(map, best),
        pct(best.p)
    )
}

/// "'near' spread the belief around exit-n: c-nh 34 %, 124 32 %, kitchen 31 %".
fn relation(g: &Grounding, t: &TraceStep, k: StepKind) -> String {
    let near = || joined(g, &t.inputs, " and ");
    // Selectors start from the candidates and, when they have one, a landmark.
    let (cands, landmark) = match t.inputs.as_slice() {
        [c, l, ..] => (Some(*c), Some(*l)),
        [x] if k == StepKind::Group => (Some(*x), None),
        [l] => (None, Some(*l)),
        [] => (None, None),
    };
    let within = cands
        .map(|c| format!(" among {}", left_by(g, c)))
        .unwrap_or_default();
    let lm = landmark
        .map(|l| joined(g, &[l], ""))
        .unwrap_or_else(|| "the reference".into());
    let what = match k {
        StepKind::Proximity => format!("spread the belief around {}", near()),
        StepKind::Directional => format!("moved the belief to that side of {}", near()),
        StepKind::Inside => format!("kept what lies inside {}", near()),
        StepKind::Between => format!("put the belief between {}", near()),
        StepKind::Across => format!("put the belief across from {}", near()),
        StepKind::OpensOnto => format!("kept what shares a door with {}", near()),
        StepKind::BacksOnto => format!("kept what shares a wall but no door with {}", near()),
        StepKind::Faces => format!("put the belief on what faces {}", near()),
        StepKind::Containment => format!("kept what lies within {}", near()),
        StepKind::End => format!("put the belief at the end of {}", near()),
        StepKind::Middle if t.inputs.is_empty() => "put the belief in the middle of the map".into(),
        StepKind::Middle => format!("put the belief in the middle of {}", near()),
        StepKind::On => format!("kept what lies along {}", near()),
        StepKind::Exclusion => format!("took {lm} out{within}"),
        StepKind::Superlative => format!("ranked by distance to {lm}{within}"),
        StepKind::Order => format!("counted from {lm}{within}"),
        // The level is one factor among others (off-level areas keep `epsilon`): "kept only"
        // would be untrue when the head's kind is on no area of that level.
        StepKind::Level if contradicted(g, t) => {
            "found no area of the kind asked for on that level".to_string()
        }
        StepKind::Level => "put the belief on the areas of that level".to_string(),
        StepKind::Group => format!("picked one out of the group{within}"),
        StepKind::Kind => format!("kept only areas of the head's kind{within}"),
        StepKind::Combine => {
            let parts: Vec<String> = t.inputs.iter().map(|&i| left_by(g, i)).collect();
            format!("multiplied {}", parts.join(" by "))
        }
        StepKind::Relation(r) => r.did.replace("{}", &near()),
        StepKind::Dummy | StepKind::Precise | StepKind::Ignored => "changed nothing".into(),
    };
    let now = if t.top.is_empty() {
        ", which restricted nothing".to_string()
    } else {
        format!(": {}", tops(&t.top))
    };
    format!("'{}' {what}{now}", t.chain.text)
}

/// Whether the step's part of the phrase was reported as contradicting the head.
fn contradicted(g: &Grounding, t: &TraceStep) -> bool {
    g.ignored
        .iter()
        .any(|i| i.span == t.chain.span && i.reason.starts_with("contradicted: "))
}

/// Steps named by their top areas: "kitchen and lobby".
fn joined(g: &Grounding, steps: &[usize], sep: &str) -> String {
    let names: Vec<String> = steps
        .iter()
        .map(|&i| match g.trace.get(i).and_then(|s| s.top.first()) {
            Some(r) => r.id.clone(),
            None => format!("step #{i}"),
        })
        .collect();
    names.join(sep)
}

/// A step named by its text: "what 'near' left".
fn left_by(g: &Grounding, step: usize) -> String {
    match g.trace.get(step) {
        Some(s) => format!("what '{}' left", s.chain.text),
        None => format!("step #{step}"),
    }
}

fn verdict(map: &Map, g: &Grounding) -> String {
    let second = g.top.get(1);
    match (g.status, &g.goal) {
        (Status::Ok, Some(goal)) => {
            let ahead = match second {
                Some(r) => format!(", {:.0} points ahead of {}", 100.0 * (goal.p - r.p), r.id),
                None => String::new(),
            };
            format!(
                "so: ok, {} with {}{ahead}.",
                label_of(map, &goal.id, &goal.label),
                pct(goal.p)
            )
        }
        (Status::NoMatch, _) => format!(
            "so: no match: {}.",
            g.question.as_deref().unwrap_or("nothing matched")
        ),
        (status, goal) => {
            let word = if status == Status::Partial {
                "partial (a best guess)"
            } else {
                "ambiguous"
            };
            let best = goal
                .as_ref()
                .map(|goal| format!(", best {} with {}", goal.id, pct(goal.p)))
                .unwrap_or_default();
            match &g.question {
                Some(q) => format!("so: {word}{best}; ask: {q}"),
                None => format!("so: {word}{best}."),
            }
        }
    }
}

fn label(map: &Map, r: &Ranked) -> String {
    label_of(map, &r.id, &r.label)
}

/// The label, which already carries the id on most maps; else "label [id]".
fn label_of(map: &Map, id: &str, label: &str) -> String {
    if label.contains(id) || map.index_of(id).is_none() {
        label.to_string()
    } else {
        format!("{label} [{id}]")
    }
}

fn areas(n: usize) -> String {
    if n == 1 {
        "1 area".into()
    } else {
        format!("{n} areas")
    }
}

fn tops(t: &[Ranked]) -> String {
    t.iter()
        .map(|r| format!("{} {}", r.id, pct(r.p)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A probability as a whole percent; never "100 %" or "0 %" for what is not certain.
pub(crate) fn pct(p: f64) -> String {
    let x = 100.0 * p;
    if x > 99.5 && p < 1.0 {
        ">99 %".into()
    } else if x < 0.5 && p > 0.0 {
        "<1 %".into()
    } else {
        format!("{x:.0} %")
    }
}
