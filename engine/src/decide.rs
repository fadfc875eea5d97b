//! Decide: from the final belief to an answer a robot may act on.
//!
//! The evaluator ([`crate::eval`]) leaves a belief and what it could not use; this layer turns
//! them into a [`Grounding`]: the status (`ok`, `ambiguous`, `partial`, `no_match`), the
//! question to ask when the phrase fits several areas about equally or named something the map
//! lacks, and the goal point (the area's interior point, or its door when a door was asked for).
//! Nothing here changes the belief: every status can be read back from the trace.

use beliefnav_grammar::{Command, Span};

use crate::belief::Belief;
use crate::ctx::Ctx;
use crate::eval::Evaluated;
use crate::question;
use crate::relations::Placed;
use crate::result::round6;
use crate::result::*;

mod point;

/// The most options a question names: more than a person can take in is no question.
pub const MAX_OPTIONS: usize = 5;

/// The grounding of `cmd` from what the evaluator found, ranking `k` areas; `start` is the
/// area the robot starts from (for a door goal and the reason there is no plan).
pub(crate) fn decide(
    e: &Ctx,
    cmd: &Command,
    ev: Evaluated,
    k: usize,
    start: Option<usize>,
) -> Grounding {
    let steps = ev
        .chain
        .iter()
        .filter(|c| {
            !matches!(
                c.kind,
                StepKind::Dummy | StepKind::Combine | StepKind::Kind | StepKind::Ignored
            )
        })
        .count();
    let mut unmatched = ev.unmatched.clone();
    unmatched.dedup();
    let verdict = verdict(e, cmd, &ev, &unmatched, k);
    let Verdict {
        status,
        top,
        question,
        options,
    } = verdict;
    // A phrase that named no kind clearly: say which kinds it came closest to.
    let question = match (question, ev.nearest_kinds.is_empty()) {
        (Some(q), false) if status != Status::Ok => {
            let near: Vec<String> = ev.nearest_kinds.iter().map(|k| format!("`{k}`")).collect();
            Some(format!(
                "{q} (closest kinds of place here: {})",
                near.join(", ")
            ))
        }
        (q, _) => q,
    };
    let goal = top
        .first()
        .filter(|_| status != Status::NoMatch)
        .map(|t| goal(e, cmd, t, start, &ev.points));
    let no_plan = goal.as_ref().and_then(|g| e.no_plan_reason(start, &g.id));
    let margin = match top.as_slice() {
        [a, b, ..] => a.p - b.p,
        [a] => a.p,
        [] => 0.0,
    };
    Grounding {
        input: cmd.input.clone(),
        status,
        goal,
        top,
        margin: round6(margin),
        question,
        unmatched,
        ignored: ev.ignored,
        unsure: ev.unsure,
        readings: ev.readings,
        options,
        typos: cmd
            .corrections
            .iter()
            .map(|c| TypoFix {
                written: c.written.clone(),
                read_as: c.read_as.clone(),
                span: [c.span.start, c.span.end],
            })
            .collect(),
        steps,
        matcher: e.matcher.name().to_string(),
        chain: ev.chain,
        trace: ev.trace,
        plan: None,
        no_plan,
        belief: ev
            .belief
            .as_ref()
            .map(Belief::with_mass)
            .unwrap_or_default(),
        step_beliefs: ev.step_beliefs,
    }
}

/// The status, the ranked areas, the question and the ids it offers.
struct Verdict {
    status: Status,
    top: Vec<Ranked>,
    question: Option<String>,
    options: Vec<String>,
}

impl Verdict {
    fn no_match(top: Vec<Ranked>, question: String) -> Self {
        Verdict {
            status: Status::NoMatch,
            top,
            question: Some(question),
            options: Vec::new(),
        }
    }
}

fn verdict(e: &Ctx, cmd: &Command, ev: &Evaluated, unmatched: &[String], k: usize) -> Verdict {
    let r = &e.rules.file.result;
    let Some(b) = &ev.belief else {
        let q = if unmatched.is_empty() {
            "nothing in the phrase names a place on this map".to_string()
        } else {
            format!("no area matches {}", ticked(unmatched.iter()))
        };
        return Verdict::no_match(Vec::new(), q);
    };
    // The kind of place asked for is unknown on this map ("the stairs in the west wing" on a
    // floor without stairs): grounding the constraints alone would be a confident wrong answer.
    // Appositions describe the same place ("west wing, the classroom ..."): one known head
    // among them is enough.
    let head_words = || ticked(ev.heads.unmatched.iter().map(|s| s.text(&cmd.input)));
    if !ev.heads.matched && !ev.heads.unmatched.is_empty() {
        let near: Vec<String> = e.ranked(b, 3).into_iter().map(|t| t.label).collect();
        let q = format!(
            "no area matches {}; the rest of the phrase points near {}",
            head_words(),
            near.join(", ")
        );
        return Verdict::no_match(e.ranked(b, k), q);
    }
    let n_close = close_count(b, r.ambiguity_ratio);
    if hopeless(&ev.heads.unmatched, &cmd.input, n_close) {
        // "room 999" on a map without it: the head's other words ("room") fit many areas
        // about equally, and asking which of them is not an answer to the question asked.
        let shown: Vec<String> = e
            .ranked(b, n_close.min(MAX_OPTIONS))
            .into_iter()
            .map(|t| t.label)
            .collect();
        let rest = if n_close > shown.len() {
            format!(" and {} more", n_close - shown.len())
        } else {
            String::new()
        };
        let q = format!(
            "no area matches {}; without it the phrase fits {n_close} areas about equally ({}{rest})",
            head_words(),
            shown.join(", ")
        );
        return Verdict::no_match(e.ranked(b, k), q);
    }
    ask_or_answer(e, ev, b, k, n_close)
}

/// An answer, or a question when several areas fit about equally or parts of the phrase were
/// not understood.
fn ask_or_answer(e: &Ctx, ev: &Evaluated, b: &Belief, k: usize, n_close: usize) -> Verdict {
    let top = e.ranked(b, k);
    // The options come from the whole belief, not from the top `k`: a tie wider than `k` must
    // not leave out the area meant. A question names at most MAX_OPTIONS of them and says how
    // many more there are.
    let close = e.ranked(b, n_close.clamp(1, MAX_OPTIONS));
    let not_understood = not_understood(ev);
    if close.len() > 1 {
        let ids: Vec<usize> = close.iter().filter_map(|t| e.map.index_of(&t.id)).collect();
        let corridors = &e.rules.file.updates.corridor_categories;
        let hints = question::hints(&e.map, &ids, corridors);
        let mut names: Vec<String> = close
            .iter()
            .zip(&hints)
            .map(|(t, h)| match h {
                Some(h) => format!("{}, {h}", t.label),
                None => t.label.clone(),
            })
            .collect();
        let options = close.iter().map(|t| t.id.clone()).collect();
        let q = if n_close > close.len() {
            names.push(match n_close - close.len() {
                1 => "the one other".to_string(),
                rest => format!("one of the {rest} others"),
            });
            format!(
                "{not_understood}did you mean {}? ({n_close} areas fit about equally)",
                or_list(&names)
            )
        } else {
            format!("{not_understood}did you mean {}?", or_list(&names))
        };
        Verdict {
            status: Status::Ambiguous,
            top,
            question: Some(q),
            options,
        }
    } else if !ev.ignored.is_empty()
        || !ev.unsure.is_empty()
        || top[0].p < e.rules.file.result.ok_min_probability
    {
        // A part not understood, a kind the sentence model read without being sure, or a
        // belief spread so that its best area holds little of it: a best guess to confirm, not
        // an answer to drive to.
        let spread = if ev.ignored.is_empty() && ev.unsure.is_empty() {
            format!(
                " (it holds {:.0} % of the belief; the rest is spread over other areas)",
                top[0].p * 100.0
            )
        } else {
            String::new()
        };
        let q = format!("{not_understood}is it {}?{spread}", top[0].label);
        Verdict {
            status: Status::Partial,
            top,
            question: Some(q),
            options: Vec::new(),
        }
    } else {
        Verdict {
            status: Status::Ok,
            top,
            question: None,
            options: Vec::new(),
        }
    }
}

/// "I did not understand `x`; no `office` is `on the roof`; I read `y` as `kitchen` but am not
/// sure; ": the start of a question about the parts of the phrase that changed nothing and the
/// readings of the sentence model that are not sure.
fn not_understood(ev: &Evaluated) -> String {
    let contradicted = |i: &Ignored| {
        ev.contradicted
            .iter()
            .find(|(s, _)| [s.start, s.end] == i.span)
    };
    let parts: Vec<String> = ev
        .ignored
        .iter()
        .filter(|i| contradicted(i).is_none())
        .map(|i| format!("`{}`", i.text))
        .collect();
    let mut said = String::new();
    if !parts.is_empty() {
        said = format!("I did not understand {}; ", parts.join(", "));
    }
    for i in &ev.ignored {
        if let Some((_, head)) = contradicted(i) {
            said += &format!("no `{head}` is `{}`; ", i.text);
        }
    }
    for u in &ev.unsure {
        said += &format!("I read `{}` as `{}` but am not sure; ", u.text, u.read_as);
    }
    said
}

/// The goal for the top area `t`: its interior point, or the door the robot enters it by when
/// the phrase asks for its door.
fn goal(
    e: &Ctx,
    cmd: &Command,
    t: &Ranked,
    start: Option<usize>,
    points: &[(Span, Vec<Placed>)],
) -> Goal {
    let i = e.map.index_of(&t.id).expect("ranked ids exist");
    if let Some(mut g) = point::goal(e, cmd, t, i, points) {
        g.point = point::inside(&e.map, i, g.point);
        return g;
    }
    let door = e
        .asks_for_door(cmd)
        .then(|| e.entry_door(start, i))
        .flatten();
    let at = door.unwrap_or(e.map.areas[i].goal);
    Goal {
        door: door.is_some(),
        ..point::at(t, at)
    }
}

/// "`a`, `b`".
fn ticked<S: AsRef<str>>(words: impl Iterator<Item = S>) -> String {
    words
        .map(|w| format!("`{}`", w.as_ref()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// How many areas hold at least `ratio` of the top probability: the options of a question.
fn close_count(b: &Belief, ratio: f64) -> usize {
    let top = b.max();
    b.w.iter().filter(|&&x| x > 0.0 && x >= ratio * top).count()
}

/// Whether the destination's head left a word unmatched that nothing else can stand in for:
/// a number or id ("room 999": only that room would do), or any word when the rest of the
/// phrase fits more areas than a question can offer.
fn hopeless(unmatched: &[beliefnav_grammar::Span], input: &str, close: usize) -> bool {
    if unmatched.is_empty() || close < 2 {
        return false;
    }
    let numbered = unmatched
        .iter()
        .any(|s| s.text(input).chars().any(|c| c.is_ascii_digit()));
    numbered || close > MAX_OPTIONS
}

/// "A or B", "A, by K, or B": when any option carries a hint, commas close every option.
fn or_list(names: &[String]) -> String {
    let sep = if names.iter().any(|n| n.contains(", ")) {
        ", or "
    } else {
        " or "
    };
    names.join(sep)
}
