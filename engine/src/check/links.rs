//! Door and reachability checks: doors naming unknown areas, joining an area to itself or
//! areas that do not touch, and areas the planner cannot reach.

use std::collections::{BTreeMap, HashSet};

use super::map::{near_pairs, Ctx, Geo};
use super::{listed, Finding, Report, DOOR_MAX_GAP_M};
use crate::map::geometry;
use crate::rules::MapParams;

/// Reports door problems; returns the doors the planner would use, as area indices.
pub(super) fn check_doors(
    ctx: &Ctx,
    geo: &[Option<Geo>],
    report: &mut Report,
) -> Vec<(usize, usize)> {
    let mut usable = Vec::new();
    let mut seen = HashSet::new();
    for (a, b) in &ctx.raw.doors {
        let door = format!("door (`{a}`, `{b}`)");
        let span = ctx.spans.door(a, b);
        let (ia, ib) = (
            ctx.by_id.get(a.as_str()).copied(),
            ctx.by_id.get(b.as_str()).copied(),
        );
        let at_known = |f: Finding, known: Option<usize>| {
            let f = f.at(span);
            match known {
                Some(k) if span.is_none() => ctx.about(f, k),
                Some(k) => f.area(&ctx.raw.areas[k].id),
                None => f,
            }
        };
        let (ia, ib) = match (ia, ib) {
            (Some(x), Some(y)) => (x, y),
            (x, y) => {
                let (bad, known) = if x.is_none() { (a, y) } else { (b, x) };
                let f = Finding::error(
                    "beliefnav::check::unknown_door_area",
                    format!("{door} names unknown area `{bad}`"),
                )
                .help(ctx.suggest(bad))
                .label(format!("`{bad}` is not an area id"));
                report.push(at_known(f, known));
                if x.is_none() && y.is_none() && a != b {
                    let f = Finding::error(
                        "beliefnav::check::unknown_door_area",
                        format!("{door} names unknown area `{b}`"),
                    )
                    .help(ctx.suggest(b));
                    report.push(at_known(f, None));
                }
                continue;
            }
        };
        if ia == ib {
            report.push(at_known(
                Finding::error(
                    "beliefnav::check::self_door",
                    format!("{door} joins an area to itself"),
                )
                .help("a door joins two different areas"),
                Some(ia),
            ));
            continue;
        }
        if !seen.insert((ia.min(ib), ia.max(ib))) {
            report.push(at_known(
                Finding::warning(
                    "beliefnav::check::duplicate_door",
                    format!("{door} is listed twice"),
                )
                .help("remove the second listing"),
                Some(ia),
            ));
            continue;
        }
        usable.push((ia, ib));
        let (Some(ga), Some(gb)) = (&geo[ia], &geo[ib]) else {
            continue;
        };
        // Doors between levels (stairs, lifts) join areas that never touch in the plane.
        if ctx.raw.areas[ia].level != ctx.raw.areas[ib].level {
            continue;
        }
        let gap = geometry::gap(&ga.shapes, &gb.shapes);
        if gap > DOOR_MAX_GAP_M {
            let message = format!("{door} joins areas {gap:.1} m apart");
            let help = "a door joins areas that touch: check the two ids, or move the areas so they share a wall";
            report.push(at_known(
                Finding::warning("beliefnav::check::distant_door", message)
                    .help(help)
                    .label(format!("{gap:.1} m apart")),
                Some(ia),
            ));
        }
    }
    usable
}

pub(super) fn check_reachability(
    ctx: &Ctx,
    geo: &[Option<Geo>],
    doors: Vec<(usize, usize)>,
    params: &MapParams,
    report: &mut Report,
) {
    let n = ctx.raw.areas.len();
    let inferred = ctx.raw.doors.is_empty();
    let edges = if inferred {
        // As Map::from_raw: areas sharing at least `adjacency_min_shared` of wall.
        let tol = params.adjacency_tolerance;
        let touching = near_pairs(ctx, geo, tol)
            .into_iter()
            .filter(|(_, _, ga, gb)| {
                let (len, mid) = geometry::shared_wall(&ga.shapes, &gb.shapes, tol);
                mid.is_some() && len > 0.0 && len >= params.adjacency_min_shared
            });
        touching.map(|(i, j, _, _)| (i, j)).collect()
    } else {
        doors
    };
    let level = |i: usize| ctx.raw.areas[i].level.as_deref();
    // Levels no door joins are planned separately: check each against itself.
    let per_level = !edges.iter().any(|&(a, b)| level(a) != level(b));
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for (a, b) in edges {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        parent[ra.max(rb)] = ra.min(rb);
    }
    // Only the first area of a duplicated id counts; the others are reported already.
    let members = (0..n).filter(|&i| ctx.nth[i] == 0 && !ctx.raw.areas[i].id.trim().is_empty());
    // partition (a level, or the whole map) -> component root -> its areas
    let mut parts: BTreeMap<Option<&str>, BTreeMap<usize, Vec<usize>>> = BTreeMap::new();
    for i in members {
        let r = find(&mut parent, i);
        let part = if per_level { level(i) } else { None };
        parts.entry(part).or_default().entry(r).or_default().push(i);
    }
    let help = if inferred {
        format!("no doors are listed, so areas are joined where they share at least {} m of wall: make the walls meet, or list `doors`", params.adjacency_min_shared)
    } else {
        "list a door joining one of them to a reachable area".to_string()
    };
    let start = ctx
        .raw
        .start
        .as_deref()
        .and_then(|s| ctx.by_id.get(s).copied());
    for (part, groups) in parts.iter().filter(|(_, g)| g.len() > 1) {
        let whole = match part {
            Some(l) if parts.len() > 1 => format!("level `{l}`"),
            _ => "the map".to_string(),
        };
        let (root, from) = match start.filter(|&s| !per_level || level(s) == *part) {
            Some(s) => (
                find(&mut parent, s),
                format!("the start `{}`", ctx.raw.areas[s].id),
            ),
            None => {
                let (r, g) = groups
                    .iter()
                    .max_by(|x, y| x.1.len().cmp(&y.1.len()).then(y.0.cmp(x.0)))
                    .expect("two or more groups");
                (
                    *r,
                    match g.len() {
                        1 => format!("the rest of {whole} (no two of its areas are joined)"),
                        n => {
                            format!("the rest of {whole} (its largest connected group, {n} areas)")
                        }
                    },
                )
            }
        };
        for group in groups.iter().filter(|(r, _)| **r != root).map(|(_, g)| g) {
            let ids = listed(group.iter().map(|&i| ctx.who(i)).collect(), 8);
            let message = match group.len() {
                1 => format!("area {ids} cannot be reached from {from}"),
                k => format!("{k} areas ({ids}) cannot be reached from {from}"),
            };
            report.push(
                ctx.about(
                    Finding::warning("beliefnav::check::unreachable", message)
                        .help(help.clone())
                        .label("unreachable"),
                    group[0],
                ),
            );
        }
    }
}
