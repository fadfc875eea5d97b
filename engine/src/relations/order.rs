//! "the third room from the west exit", "the second office from the east end", "counting from
//! the west wing": the candidates (rooms only: `uncounted_categories` are passed over unless
//! the head asks for them) sorted by distance from the reference; the n-th gets
//! `exp(-(rank - n)^2 / 0.5)`. Negative ordinals count from the far end (-1 the last), 0 is
//! the middle one. From a reference midway along a row the count runs both ways, and an n-th
//! each way is a question; "counting east from X" counts only what lies beyond X that way.

use nalgebra::Vector2;

use super::{Context, Outcome, Selector};
use crate::belief::Belief;
use crate::map::geometry::P2;

pub(crate) struct Order {
    /// The head's ordinal (1 when the phrase gave none: "the room from X" is the first).
    pub n: i64,
    /// The reference is a side ("from the west"), a spread region whose areas may be counted.
    pub side: bool,
    /// The reference is only a direction ("from the east end", "counting from the north"): the
    /// candidates are counted from their own end on that side, by how far they lie that way
    /// (compass degrees, north 90), not from the areas at that edge of the whole map.
    pub end: Option<f64>,
    /// "counting east from the admin office": the direction the count goes from the reference
    /// (compass degrees); only what lies beyond the reference that way is counted, by how far.
    pub travel: Option<f64>,
    /// "the second office down from Elbe": the way the head says the count goes (compass
    /// degrees), which picks one of the two ways a count from mid-row runs.
    pub way: Option<f64>,
}

/// The 0-based index an ordinal names among `len` ranked areas.
pub(crate) fn target_index(n: i64, len: usize) -> Result<f64, String> {
    let len_i = len as i64;
    match n {
        0 if len % 2 == 1 => Ok((len / 2) as f64),
        0 => Err(format!("{len} candidates have no single middle one")),
        n if n > 0 && n <= len_i => Ok((n - 1) as f64),
        n if n < 0 && -n <= len_i => Ok((len_i + n) as f64),
        n => Err(format!(
            "the phrase counts to {} but only {len} candidates are in line",
            n.abs()
        )),
    }
}

impl Selector for Order {
    fn name(&self) -> &'static str {
        "order"
    }

    fn select(&self, cx: &Context, candidates: &Belief, landmark: Option<&Belief>) -> Outcome {
        if let Some(angle) = self.end {
            let e = cx.map.direction(angle);
            let all = cx.candidates(candidates);
            let counted: Vec<usize> = all.iter().copied().filter(|&j| !cx.uncounted(j)).collect();
            let far = |j: usize| {
                let c = cx.map.areas[j].centroid;
                -(c.x * e.x + c.y * e.y)
            };
            let line: Vec<(f64, usize)> = if counted.is_empty() { all } else { counted }
                .into_iter()
                .map(|j| (far(j), j))
                .collect();
            // Shifted so the first lies at 0: ties are measured in metres along the way.
            let first = line.iter().map(|x| x.0).fold(f64::INFINITY, f64::min);
            let line: Vec<(f64, usize)> = line.into_iter().map(|(d, j)| (d - first, j)).collect();
            let rows = rows(cx, line, &e);
            return match <[_; 1]>::try_from(rows) {
                Ok([row]) => self.count(cx, candidates, row),
                Err(rows) => self.count_rows(cx, candidates, rows, "that end"),
            };
        }
        let Some(l) = landmark else {
            return Outcome::Ignored("counted from where? the reference matched nothing".into());
        };
        // "from X" never counts X itself, when X is one place (not a side such as "the west",
        // whose areas are the first counted).
        let all: Vec<usize> = cx
            .candidates(candidates)
            .into_iter()
            .filter(|&j| self.side || l.w[j] < 0.5)
            .collect();
        let counted: Vec<usize> = all.iter().copied().filter(|&j| !cx.uncounted(j)).collect();
        let pool = if counted.is_empty() { all } else { counted };
        let line: Vec<(f64, usize)> = match self.travel {
            Some(angle) => {
                let Some(from) = super::support_centre(cx.map, cx.p.max_support, l) else {
                    return Outcome::Ignored(
                        "counted from where? the reference has no place".into(),
                    );
                };
                let e = cx.map.direction(angle);
                pool.into_iter()
                    .map(|j| ((cx.map.areas[j].centroid - from).dot(&e), j))
                    .filter(|x| x.0 > 0.0)
                    .collect()
            }
            None => pool
                .into_iter()
                .map(|j| (cx.distance(l, j), j))
                .filter(|x| x.0.is_finite())
                .collect(),
        };
        if self.travel.is_none() && !self.side {
            if let Some((u, ways)) = both_ways(cx, l, &line) {
                // The way said ("down from Elbe") keeps the way along the row it points.
                let said = self.way.map(|a| u.dot(&cx.map.direction(a)));
                return match said.filter(|c| c.abs() >= WAY_ALONG) {
                    Some(c) => {
                        let [ahead, behind]: [Vec<(f64, usize)>; 2] =
                            ways.try_into().expect("both_ways gives two ways");
                        match self.count(cx, candidates, if c > 0.0 { ahead } else { behind }) {
                            Outcome::Applied(b, note) => {
                                Outcome::Applied(b, format!("{note}; {WAY_NOTE}"))
                            }
                            ignored => ignored,
                        }
                    }
                    None => self.count_rows(cx, candidates, ways, "the reference, each way"),
                };
            }
        }
        self.count(cx, candidates, line)
    }
}

/// The trace note's words when the way said chose the way counted.
pub(crate) const WAY_NOTE: &str = "counted the way said, along the row";

/// The cosine between the way said and the row's axis above which the way picks one side
/// (within 60 degrees of the row).
const WAY_ALONG: f64 = 0.5;

/// A line is a row when its spread across its axis is under this fraction of its spread along.
const ROW_SHAPE: f64 = 0.25;

/// "the second classroom on the north side counting from the women's restroom", the restroom
/// midway along the row: a count from a reference inside a row runs both ways from it, and
/// where both ways have an n-th those are equally likely (the phrase did not say which way).
/// The two ways (distance from the reference, area) when the candidates lie in a row (their
/// spread across its axis under [`ROW_SHAPE`] of their spread along it) on both sides of the
/// reference, with the row's axis (the first way lies along it); `None` otherwise, for a count
/// by distance alone.
#[allow(clippy::type_complexity)]
fn both_ways(
    cx: &Context,
    l: &Belief,
    line: &[(f64, usize)],
) -> Option<(Vector2<f64>, Vec<Vec<(f64, usize)>>)> {
    let pts: Vec<P2> = line.iter().map(|x| cx.map.areas[x.1].centroid).collect();
    let (mean, u) = super::principal_axis(&pts)?;
    let across = Vector2::new(-u.y, u.x);
    let spread = |v: &Vector2<f64>| {
        let m = pts.iter().map(|p| (p - mean).dot(v).powi(2)).sum::<f64>() / pts.len() as f64;
        m.sqrt()
    };
    if spread(&across) >= ROW_SHAPE * spread(&u) {
        return None;
    }
    // The reference's likeliest place: a mixture's centre may lie mid-row between places.
    let from = cx.map.areas[cx.support(l).first()?.0].centroid;
    let (mut ahead, mut behind) = (Vec::new(), Vec::new());
    for (&x, p) in line.iter().zip(&pts) {
        if (p - from).dot(&u) >= 0.0 {
            ahead.push(x);
        } else {
            behind.push(x);
        }
    }
    (!ahead.is_empty() && !behind.is_empty()).then(|| (u, vec![ahead, behind]))
}

/// How much two areas' outlines must overlap across the direction of a count to stand in one
/// row (metres): rows back to back share a wall and overlap by nothing.
const ROW_OVERLAP: f64 = 0.05;

/// The rows of a line counted from a bare end along `e`: areas whose outlines overlap across
/// that direction stand one behind another in a row; rows on the two sides of a corridor, or
/// back to back, do not overlap. A person counts "the second office from the east" along one
/// row, not across both.
pub(super) fn rows(
    cx: &Context,
    line: Vec<(f64, usize)>,
    e: &Vector2<f64>,
) -> Vec<Vec<(f64, usize)>> {
    let across = Vector2::new(-e.y, e.x);
    let mut spans: Vec<((f64, f64), (f64, usize))> = line
        .into_iter()
        .map(|x| (cx.extent(x.1, &across), x))
        .collect();
    spans.sort_by(|a, b| a.0 .0.total_cmp(&b.0 .0).then(a.1 .1.cmp(&b.1 .1)));
    let mut rows: Vec<Vec<(f64, usize)>> = Vec::new();
    let mut reach = f64::NEG_INFINITY;
    for ((lo, hi), x) in spans {
        match rows.last_mut() {
            Some(row) if lo < reach - ROW_OVERLAP => {
                row.push(x);
                reach = reach.max(hi);
            }
            _ => {
                rows.push(vec![x]);
                reach = hi;
            }
        }
    }
    if rows.is_empty() {
        rows.push(Vec::new());
    }
    rows
}

impl Order {
    /// The n-th of each row ([`count_in_rows`]).
    fn count_rows(
        &self,
        cx: &Context,
        candidates: &Belief,
        rows: Vec<Vec<(f64, usize)>>,
        whence: &str,
    ) -> Outcome {
        match count_in_rows(cx, candidates, rows, self.n, whence) {
            Ok((b, note)) => Outcome::Applied(b, note),
            Err(why) => Outcome::Ignored(why),
        }
    }

    /// The n-th of `line` (distance from where the count starts, area), reweighted.
    fn count(&self, cx: &Context, candidates: &Belief, mut line: Vec<(f64, usize)>) -> Outcome {
        super::sort_line(&mut line);
        let ranked: Vec<usize> = line.iter().map(|x| x.1).collect();
        let target = match target_index(self.n, ranked.len()) {
            Ok(t) => t,
            Err(why) => return Outcome::Ignored(why),
        };
        let pick = ranked[target as usize];
        // Candidates as far from the reference as each other share their ranks: the count
        // cannot tell them apart, and says so.
        let positions = super::tied_positions(&line);
        let tied: Vec<String> = ranked
            .iter()
            .zip(&positions)
            .filter(|&(&j, &p)| j != pick && (p - positions[target as usize]).abs() < 1e-9)
            .map(|(&j, _)| cx.label(j))
            .collect();
        let tie = if tied.is_empty() {
            String::new()
        } else {
            format!(", as far as {}", tied.join(", "))
        };
        match cx.reweight_at(candidates, &ranked, &positions, target) {
            Some(b) => Outcome::Applied(
                b,
                format!(
                    "counted {} candidates from the reference: number {} is {}{tie}",
                    ranked.len(),
                    target as usize + 1,
                    cx.label(pick)
                ),
            ),
            None => Outcome::Ignored("no candidate left to count".into()),
        }
    }
}

/// The `n`-th of each of `rows` (`(position from the end, area)`), with what the trace says:
/// one row's n-th is counted as a line; several rows' are equally likely, so the answer asks
/// which. An error when no row is that long.
pub(super) fn count_in_rows(
    cx: &Context,
    candidates: &Belief,
    rows: Vec<Vec<(f64, usize)>>,
    n: i64,
    whence: &str,
) -> Result<(Belief, String), String> {
    let several = rows.len() > 1;
    let mut picked: Vec<(Vec<usize>, Vec<f64>, f64)> = Vec::new();
    let mut longest = 0;
    for mut row in rows {
        super::sort_line(&mut row);
        longest = longest.max(row.len());
        if let Ok(target) = target_index(n, row.len()) {
            let positions = super::tied_positions(&row);
            picked.push((row.iter().map(|x| x.1).collect(), positions, target));
        }
    }
    let left = || "no candidate left to count".to_string();
    match picked.len() {
        0 if several => Err(format!(
            "the phrase counts to {} but the longest row has {longest} candidates",
            n.abs()
        )),
        0 => Err(format!(
            "the phrase counts to {} but only {longest} candidates are in line",
            n.abs()
        )),
        1 => {
            let (ranked, positions, target) = picked.remove(0);
            let pick = cx.label(ranked[target as usize]);
            let b = cx
                .reweight_at(candidates, &ranked, &positions, target)
                .ok_or_else(left)?;
            let what = match several {
                true => "the one row long enough",
                false => "one row",
            };
            let k = target as usize + 1;
            let note = format!(
                "counted {what}, {} candidates, from {whence}: number {k} is {pick}",
                ranked.len()
            );
            Ok((b, note))
        }
        count => {
            let outside = super::rank_bump(longest as f64 + 1.0, 0.0);
            let lines: Vec<(&[usize], &[f64], f64)> = picked
                .iter()
                .map(|(ranked, positions, target)| (&ranked[..], &positions[..], *target))
                .collect();
            let b = cx
                .reweight_lines(candidates, &lines, outside)
                .ok_or_else(left)?;
            let picks: Vec<String> = picked
                .iter()
                .map(|(ranked, _, target)| cx.label(ranked[*target as usize]))
                .collect();
            let note = format!(
                "counted each of {count} rows from {whence}: the count is {}",
                picks.join(" in one row, ")
            );
            Ok((b, note))
        }
    }
}
