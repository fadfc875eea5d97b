//! Map checks: everything [`Map::from_raw`](crate::map::Map::from_raw) validates, without
//! stopping at the first problem, plus what loads but is probably wrong (overlaps, distant doors,
//! unreachable areas, areas without words, unknown categories).

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::Path;
use std::sync::Arc;

use miette::{NamedSource, SourceSpan};

use super::locate::{token_at, MapSpans};
use super::overlap::overlap_area;
use super::{id_list, Finding, Report, DOOR_MAX_GAP_M, OVERLAP_MIN_FRACTION, OVERLAP_MIN_M2};
use crate::map::geojson::did_you_mean;
use crate::map::geometry::{self, Shape, P2};
use crate::map::raw::Pt;
use crate::map::{self, MapError, RawArea, RawMap};
use crate::rules::MapParams;

/// Checks a map file (`.ron`, `.geojson`/`.json`, `.osm` or an IMDF folder, with `level` for
/// IMDF). Never fails: a map that does not load gives one error finding.
pub fn check_map_file(path: &Path, level: Option<&str>, params: &MapParams, known_categories: &[String]) -> Report {
    // An IMDF folder's areas are the features of its unit.geojson.
    let text_path = if path.is_dir() { path.join("unit.geojson") } else { path.to_path_buf() };
    let text = std::fs::read_to_string(&text_path).ok();
    let spans = text.as_deref().map(MapSpans::scan).unwrap_or_default();
    let source = text.map(|t| Arc::new(NamedSource::new(text_path.display().to_string(), t)));
    let mut report = Report::new(source);
    match load(path, level) {
        Ok((raw, warnings)) => {
            for w in warnings {
                report.push(Finding::warning("beliefnav::check::loader", w).help("the loader skipped or changed this; fix the source file if it matters"));
            }
            check_raw_into(&raw, params, known_categories, &spans, &mut report);
        }
        Err(e) => report.push(load_error(e, &spans)),
    }
    report
}

/// Checks an in-memory map; findings have no spans.
pub fn check_raw_map(raw: &RawMap, params: &MapParams, known_categories: &[String]) -> Report {
    let mut report = Report::new(None);
    check_raw_into(raw, params, known_categories, &MapSpans::default(), &mut report);
    report
}

#[allow(clippy::result_large_err)] // MapError carries the file text for miette
fn load(path: &Path, level: Option<&str>) -> Result<(RawMap, Vec<String>), MapError> {
    if path.is_dir() {
        let opts = map::imdf::ImdfOptions { level: level.map(str::to_string), ..Default::default() };
        return map::imdf::load_imdf_with_warnings(path, &opts);
    }
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("geojson" | "json") => map::geojson::load_geojson_with_warnings(path),
        Some("osm") => map::osm::load_osm_with_warnings(path),
        _ => map::load_raw_level(path, level).map(|m| (m, Vec::new())),
    }
}

/// A load error as one finding, keeping its span, or finding one from the id it names.
fn load_error(e: MapError, spans: &MapSpans) -> Finding {
    let help = miette::Diagnostic::help(&e).map(|h| h.to_string());
    let message = e.to_string();
    match e {
        MapError::Syntax { src, span, .. } => {
            let span = span.map(|s| token_at(src.inner(), s.offset()).unwrap_or(s));
            let mut f = Finding::error("beliefnav::map::syntax", message).maybe_help(help).at(span).label("here");
            f.source = Some(Arc::new(src));
            f
        }
        MapError::Io { .. } => Finding::error("beliefnav::map::io", message).maybe_help(help),
        MapError::Format { .. } => Finding::error("beliefnav::map::format", message).maybe_help(help),
        MapError::Invalid { .. } => {
            // "feature 3 (`x`) reuses the id of feature 1": point at the later `x`.
            let named = message.split('`').nth(1).unwrap_or_default();
            let nth = if message.contains("reuses") { usize::MAX } else { 0 };
            let f = Finding::error("beliefnav::map::invalid", message.clone()).maybe_help(help);
            match spans.id(named, nth) {
                Some(s) => f.area(named).at(Some(s)),
                None => f,
            }
        }
    }
}

/// An area's geometry once its rings passed the checks.
struct Geo {
    shapes: Vec<Shape>,
    size: f64,
    lo: P2,
    hi: P2,
}

struct Ctx<'a> {
    raw: &'a RawMap,
    spans: &'a MapSpans,
    /// For each area, which occurrence of its id it is (0 for the first).
    nth: Vec<usize>,
    /// id -> index of its first area.
    by_id: HashMap<&'a str, usize>,
}

impl Ctx<'_> {
    fn span(&self, i: usize) -> Option<SourceSpan> {
        self.spans.id(&self.raw.areas[i].id, self.nth[i])
    }

    fn about(&self, f: Finding, i: usize) -> Finding {
        f.area(&self.raw.areas[i].id).at(self.span(i))
    }

    fn suggest(&self, id: &str) -> String {
        did_you_mean(id, self.by_id.keys().copied()).unwrap_or_else(|| "use the id of an area of this map".into())
    }
}

fn check_raw_into(raw: &RawMap, params: &MapParams, known: &[String], spans: &MapSpans, report: &mut Report) {
    if raw.areas.is_empty() {
        report.push(Finding::error("beliefnav::check::no_areas", format!("map `{}` has no areas", raw.name)).help("add at least one area with an id, a category and a polygon"));
        return;
    }
    if !raw.north.is_finite() {
        report.push(Finding::error("beliefnav::check::north", "`north` is not a finite angle").help("give north in degrees, e.g. 90.0 for +y"));
    }
    let mut ctx = Ctx { raw, spans, nth: Vec::with_capacity(raw.areas.len()), by_id: HashMap::new() };
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for (i, a) in raw.areas.iter().enumerate() {
        let count = seen.entry(a.id.as_str()).or_default();
        ctx.nth.push(*count);
        *count += 1;
        ctx.by_id.entry(a.id.as_str()).or_insert(i);
    }
    if let Some(s) = &raw.start {
        if !ctx.by_id.contains_key(s.as_str()) {
            report.push(Finding::error("beliefnav::check::unknown_start", format!("`start` names unknown area `{s}`")).help(ctx.suggest(s)).at(spans.start()));
        }
    }

    let mut geo: Vec<Option<Geo>> = Vec::with_capacity(raw.areas.len());
    for (i, a) in raw.areas.iter().enumerate() {
        if a.id.trim().is_empty() {
            report.push(Finding::error("beliefnav::check::empty_id", format!("area #{i} has an empty id")).help("give every area a unique id, e.g. its room number"));
        } else if ctx.nth[i] > 0 {
            let first = ctx.by_id[a.id.as_str()];
            let f = Finding::error("beliefnav::check::duplicate_id", format!("duplicate area id `{}` (area #{i}; area #{first} has it too)", a.id));
            report.push(ctx.about(f.help("area ids must be unique: rename one of them").label("used again here"), i));
        }
        let g = area_geometry(a).map_err(|(code, message, help)| ctx.about(Finding::error(code, message).help(help), i));
        match g {
            Ok(g) => geo.push(Some(g)),
            Err(f) => {
                report.push(f);
                geo.push(None);
            }
        }
    }

    check_overlaps(&ctx, &geo, report);
    let doors = check_doors(&ctx, &geo, report);
    check_reachability(&ctx, &geo, doors, params, report);
    check_words(&ctx, report);
    check_categories(&ctx, known, report);
}

type Problem = (&'static str, String, &'static str);

/// Validates and normalises one ring like `map::to_ring`.
fn ring(points: &[Pt], id: &str, what: &str) -> Result<Vec<P2>, Problem> {
    let mut ring: Vec<P2> = points.iter().map(|&(x, y)| P2::new(x, y)).collect();
    if let Some(bad) = ring.iter().find(|p| !p.x.is_finite() || !p.y.is_finite()) {
        let message = format!("area `{id}`: {what} has a non-finite point ({}, {})", bad.x, bad.y);
        return Err(("beliefnav::check::non_finite", message, "coordinates must be numbers in metres"));
    }
    ring.dedup_by(|a, b| (*a - *b).norm() < 1e-9);
    if ring.len() > 1 && (ring[0] - ring[ring.len() - 1]).norm() < 1e-9 {
        ring.pop();
    }
    if ring.len() < 3 {
        let message = format!("area `{id}`: {what} has {} distinct point(s)", ring.len());
        return Err(("beliefnav::check::degenerate", message, "a polygon needs at least 3 distinct corners"));
    }
    if geometry::signed_area(&ring).abs() < 1e-6 {
        let message = format!("area `{id}`: {what} has zero area");
        return Err(("beliefnav::check::degenerate", message, "the corners are collinear or repeated; fix the polygon"));
    }
    if geometry::self_intersects(&ring) {
        let message = format!("area `{id}`: {what} crosses itself");
        return Err(("beliefnav::check::self_intersection", message, "list the corners in order around the polygon (a crossing makes a bow tie)"));
    }
    if geometry::signed_area(&ring) < 0.0 {
        ring.reverse();
    }
    Ok(ring)
}

fn area_geometry(a: &RawArea) -> Result<Geo, Problem> {
    let holes = a.holes.iter().enumerate().map(|(k, h)| ring(h, &a.id, &format!("hole #{k}"))).collect::<Result<_, _>>()?;
    let mut shapes = vec![Shape { outer: ring(&a.polygon, &a.id, "polygon")?, holes }];
    for (k, p) in a.parts.iter().enumerate() {
        shapes.push(Shape { outer: ring(p, &a.id, &format!("part #{k}"))?, holes: Vec::new() });
    }
    let mut size = 0.0;
    let mut moment = nalgebra::Vector2::zeros();
    for s in &shapes {
        let Some((area, c)) = s.centroid() else {
            let message = format!("area `{}` has no surface left once its holes are cut out", a.id);
            return Err(("beliefnav::check::degenerate", message, "holes must be smaller than the polygon"));
        };
        size += area;
        moment += c.coords * area;
    }
    let centroid = P2::from(moment / size);
    if geometry::interior_point(&shapes, &centroid).is_none() {
        let message = format!("area `{}`: no interior point found", a.id);
        return Err(("beliefnav::check::degenerate", message, "check that the polygon is not a sliver"));
    }
    let (mut lo, mut hi) = geometry::bounds(&shapes[0].outer);
    for s in &shapes[1..] {
        let (l, h) = geometry::bounds(&s.outer);
        lo = lo.inf(&l);
        hi = hi.sup(&h);
    }
    Ok(Geo { shapes, size, lo, hi })
}

fn boxes_within(a: &Geo, b: &Geo, margin: f64) -> bool {
    a.lo.x <= b.hi.x + margin && b.lo.x <= a.hi.x + margin && a.lo.y <= b.hi.y + margin && b.lo.y <= a.hi.y + margin
}

/// Pairs of valid areas on the same level whose boxes come within `margin`.
fn near_pairs<'g>(ctx: &Ctx, geo: &'g [Option<Geo>], margin: f64) -> Vec<(usize, usize, &'g Geo, &'g Geo)> {
    let mut out = Vec::new();
    for (i, gi) in geo.iter().enumerate() {
        let Some(gi) = gi else { continue };
        for (j, gj) in geo.iter().enumerate().skip(i + 1) {
            let Some(gj) = gj else { continue };
            if ctx.raw.areas[i].level == ctx.raw.areas[j].level && boxes_within(gi, gj, margin) {
                out.push((i, j, gi, gj));
            }
        }
    }
    out
}

fn check_overlaps(ctx: &Ctx, geo: &[Option<Geo>], report: &mut Report) {
    for (i, j, gi, gj) in near_pairs(ctx, geo, 0.0) {
        let shared = overlap_area(&gi.shapes, &gj.shapes);
        let (small, large) = if gi.size <= gj.size { (gi.size, gj.size) } else { (gj.size, gi.size) };
        if shared <= OVERLAP_MIN_M2 || shared <= OVERLAP_MIN_FRACTION * small {
            continue;
        }
        // One area drawn inside a clearly larger one is a nesting (a wing and its rooms).
        if shared >= 0.98 * small && small <= 0.8 * large {
            continue;
        }
        let (a, b) = (&ctx.raw.areas[i].id, &ctx.raw.areas[j].id);
        let smaller = if gi.size <= gj.size { a } else { b };
        let message = format!("areas `{a}` and `{b}` overlap by {shared:.1} m² ({:.0}% of `{smaller}`)", 100.0 * shared / small);
        let help = "move the shared wall so the polygons only touch; an area meant to lie inside another must be drawn wholly inside it";
        report.push(ctx.about(Finding::warning("beliefnav::check::overlap", message).help(help).label(format!("overlaps `{a}`")), j));
    }
}

/// Reports door problems; returns the doors the planner would use, as area indices.
fn check_doors(ctx: &Ctx, geo: &[Option<Geo>], report: &mut Report) -> Vec<(usize, usize)> {
    let mut usable = Vec::new();
    let mut seen = HashSet::new();
    for (a, b) in &ctx.raw.doors {
        let door = format!("door (`{a}`, `{b}`)");
        let span = ctx.spans.door(a, b);
        let (ia, ib) = (ctx.by_id.get(a.as_str()).copied(), ctx.by_id.get(b.as_str()).copied());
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
                let f = Finding::error("beliefnav::check::unknown_door_area", format!("{door} names unknown area `{bad}`")).help(ctx.suggest(bad)).label(format!("`{bad}` is not an area id"));
                report.push(at_known(f, known));
                if x.is_none() && y.is_none() && a != b {
                    let f = Finding::error("beliefnav::check::unknown_door_area", format!("{door} names unknown area `{b}`")).help(ctx.suggest(b));
                    report.push(at_known(f, None));
                }
                continue;
            }
        };
        if ia == ib {
            report.push(at_known(Finding::error("beliefnav::check::self_door", format!("{door} joins an area to itself")).help("a door joins two different areas"), Some(ia)));
            continue;
        }
        if !seen.insert((ia.min(ib), ia.max(ib))) {
            report.push(at_known(Finding::warning("beliefnav::check::duplicate_door", format!("{door} is listed twice")).help("remove the second listing"), Some(ia)));
            continue;
        }
        usable.push((ia, ib));
        let (Some(ga), Some(gb)) = (&geo[ia], &geo[ib]) else { continue };
        // Doors between levels (stairs, lifts) join areas that never touch in the plane.
        if ctx.raw.areas[ia].level != ctx.raw.areas[ib].level {
            continue;
        }
        let gap = geometry::gap(&ga.shapes, &gb.shapes);
        if gap > DOOR_MAX_GAP_M {
            let message = format!("{door} joins areas {gap:.1} m apart");
            let help = "a door joins areas that touch: check the two ids, or move the areas so they share a wall";
            report.push(at_known(Finding::warning("beliefnav::check::distant_door", message).help(help).label(format!("{gap:.1} m apart")), Some(ib)));
        }
    }
    usable
}

fn check_reachability(ctx: &Ctx, geo: &[Option<Geo>], doors: Vec<(usize, usize)>, params: &MapParams, report: &mut Report) {
    let n = ctx.raw.areas.len();
    let inferred = ctx.raw.doors.is_empty();
    let edges = if inferred {
        // As Map::from_raw: areas sharing at least `adjacency_min_shared` of wall.
        let tol = params.adjacency_tolerance;
        let touching = near_pairs(ctx, geo, tol).into_iter().filter(|(_, _, ga, gb)| {
            let (len, mid) = geometry::shared_wall(&ga.shapes, &gb.shapes, tol);
            mid.is_some() && len > 0.0 && len >= params.adjacency_min_shared
        });
        touching.map(|(i, j, _, _)| (i, j)).collect()
    } else {
        doors
    };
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
    let members: Vec<usize> = (0..n).filter(|&i| ctx.nth[i] == 0 && !ctx.raw.areas[i].id.trim().is_empty()).collect();
    let mut groups: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for &i in &members {
        let r = find(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    if groups.len() < 2 {
        return;
    }
    let start = ctx.raw.start.as_deref().and_then(|s| ctx.by_id.get(s).copied());
    let (root, from) = match start {
        Some(s) => (find(&mut parent, s), format!("the start `{}`", ctx.raw.areas[s].id)),
        None => {
            let (r, g) = groups.iter().max_by(|x, y| x.1.len().cmp(&y.1.len()).then(y.0.cmp(x.0))).expect("two or more groups");
            (*r, format!("the rest of the map (its largest connected group, {} areas)", g.len()))
        }
    };
    let help = if inferred {
        format!("no doors are listed, so areas are joined where they share at least {} m of wall: make the walls meet, or list `doors`", params.adjacency_min_shared)
    } else {
        "add a door joining them to a reachable area".to_string()
    };
    for group in groups.iter().filter(|(r, _)| **r != root).map(|(_, g)| g) {
        let ids = id_list(group.iter().map(|&i| ctx.raw.areas[i].id.as_str()), 8);
        let message = match group.len() {
            1 => format!("area {ids} cannot be reached from {from}"),
            k => format!("{k} areas ({ids}) cannot be reached from {from}"),
        };
        report.push(ctx.about(Finding::warning("beliefnav::check::unreachable", message).help(help.clone()).label("unreachable"), group[0]));
    }
}

/// An id people can say, which the term index keeps as one word: a room number ("124",
/// "B3-117", "p-1") or a short word ("kitchen"); not a UUID or a long generated id.
fn sayable_id(id: &str) -> bool {
    let n = id.chars().count();
    let plain = id.chars().all(|c| c.is_alphanumeric() || matches!(c, '-' | '.' | '_'));
    let digits = id.chars().any(|c| c.is_ascii_digit());
    plain && n > 0 && if digits { n <= 8 } else { n <= 16 }
}

fn check_words(ctx: &Ctx, report: &mut Report) {
    for (i, a) in ctx.raw.areas.iter().enumerate() {
        let blank = |s: &Option<String>| s.as_deref().is_none_or(|x| x.trim().is_empty());
        if sayable_id(&a.id) || !blank(&a.name) || a.aliases.iter().any(|x| !x.trim().is_empty()) || !blank(&a.subcategory) {
            continue;
        }
        let message = format!("area `{}` has no name, aliases, subcategory or room-number id: it is only matchable by its category `{}`", a.id, a.category);
        let help = "add a `name`, `aliases` or a `subcategory` so that a phrase can single it out";
        report.push(ctx.about(Finding::warning("beliefnav::check::no_words", message).help(help).label("no words to match"), i));
    }
}

fn check_categories(ctx: &Ctx, known: &[String], report: &mut Report) {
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
        let message = match areas.len() {
            1 => format!("area `{first}` has unknown category `{category}`"),
            k => format!("{k} areas ({}) have unknown category `{category}`", id_list(areas.iter().map(|&i| ctx.raw.areas[i].id.as_str()), 5)),
        };
        let list = known.join(", ");
        let help = match did_you_mean(category, known.iter().map(String::as_str)) {
            Some(d) => format!("{d} the known categories are: {list}"),
            None => format!("use one of the known categories ({list}) and put the finer kind in `subcategory`"),
        };
        report.push(ctx.about(Finding::warning("beliefnav::check::unknown_category", message).help(help).label("unknown category"), areas[0]));
    }
}
