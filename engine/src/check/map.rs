//! Map checks: everything [`Map::from_raw`](crate::map::Map::from_raw) validates, without
//! stopping at the first problem, plus what loads but is probably wrong (overlaps, distant doors,
//! unreachable areas, areas without words, unknown categories).

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use miette::{NamedSource, SourceSpan};

use super::locate::{has_long_lines, reindent, MapSpans};
use super::overlap::overlap_area;
use super::{links, names, Finding, Report, OVERLAP_MIN_FRACTION, OVERLAP_MIN_M2};
use crate::map::geojson::did_you_mean;
use crate::map::geometry::{Shape, P2};
use crate::map::{self, validate, MapError, RawMap};
use crate::rules::spans::token_at;
use crate::rules::MapParams;

/// Checks a map file (`.ron`, `.geojson`/`.json`, `.osm` or an IMDF folder, with `level` for
/// IMDF). Never fails: a map that does not load gives one error finding.
pub fn check_map_file(
    path: &Path,
    level: Option<&str>,
    params: &MapParams,
    known_categories: &[String],
) -> Report {
    let opts = map::LoadOptions {
        level,
        ..Default::default()
    };
    check_map_file_with(path, &opts, params, known_categories)
}

/// [`check_map_file`] with every load option (IMDF level and language, OSM tag table).
pub fn check_map_file_with(
    path: &Path,
    opts: &map::LoadOptions,
    params: &MapParams,
    known_categories: &[String],
) -> Report {
    // An IMDF folder's areas are the features of its unit.geojson.
    let text_path = if path.is_dir() {
        path.join("unit.geojson")
    } else {
        path.to_path_buf()
    };
    if let Err(e) = map::check_size(path, params) {
        let mut report = Report::new(None);
        report.push(load_error(e, &MapSpans::default()));
        return report;
    }
    let mut name = text_path.display().to_string();
    let mut text = crate::limits::read_regular_text(&text_path, params.max_file_bytes).ok();
    let json = matches!(
        text_path.extension().and_then(|e| e.to_str()),
        Some("json" | "geojson")
    );
    if let Some(t) = text.as_deref().filter(|t| json && has_long_lines(t)) {
        // Minified JSON: show a re-indented copy, or every label prints the whole file.
        text = Some(reindent(t));
        name.push_str(" (re-indented)");
    }
    let spans = text.as_deref().map(MapSpans::scan).unwrap_or_default();
    let source = text.map(|t| Arc::new(NamedSource::new(name, t)));
    let mut report = Report::new(source);
    match load(path, opts) {
        Ok((raw, warnings)) => {
            for w in warnings {
                report.push(
                    Finding::warning("beliefnav::check::loader", w).help(
                        "the loader skipped or changed this; fix the source file if it matters",
                    ),
                );
            }
            check_raw_into(&raw, params, known_categories, &spans, &mut report);
        }
        Err(e) => report.push(load_error(e, &spans)),
    }
    report.fold(super::MAX_FINDINGS_PER_KIND);
    report
}

/// Checks an in-memory map; findings have no spans.
pub fn check_raw_map(raw: &RawMap, params: &MapParams, known_categories: &[String]) -> Report {
    let mut report = Report::new(None);
    check_raw_into(
        raw,
        params,
        known_categories,
        &MapSpans::default(),
        &mut report,
    );
    report.fold(super::MAX_FINDINGS_PER_KIND);
    report
}

#[allow(clippy::result_large_err)] // MapError carries the file text for miette
fn load(path: &Path, opts: &map::LoadOptions) -> Result<(RawMap, Vec<String>), MapError> {
    let level = opts.level;
    if path.is_dir() {
        let mut imdf = map::imdf::ImdfOptions {
            level: level.map(str::to_string),
            ..Default::default()
        };
        if let Some(lang) = opts.language {
            imdf.language = lang.to_string();
        }
        return map::imdf::load_imdf_with_warnings(path, &imdf);
    }
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("geojson" | "json") => map::geojson::load_geojson_with_warnings(path),
        Some("osm") => map::osm::load_osm_with(path, &map::osm_options(opts)?),
        _ => map::load_raw(path).map(|m| (m, Vec::new())),
    }
    .and_then(|(raw, warnings)| match level {
        Some(level) => Ok((map::keep_level(raw, level, path)?, warnings)),
        None => Ok((raw, warnings)),
    })
}

/// A load error as one finding, keeping its span, or finding one from the id it names.
fn load_error(e: MapError, spans: &MapSpans) -> Finding {
    let help = miette::Diagnostic::help(&e).map(|h| h.to_string());
    let message = super::lowercase_clauses(&e.to_string());
    match e {
        MapError::Syntax { src, span, .. } => {
            let span = span.map(|s| token_at(src.inner(), s.offset()).unwrap_or(s));
            let mut f = Finding::error("beliefnav::map::syntax", message)
                .maybe_help(help)
                .at(span)
                .label("here");
            f.source = Some(Arc::new(src));
            f
        }
        MapError::Io { .. } => Finding::error("beliefnav::map::io", message).maybe_help(help),
        MapError::Format { .. } => {
            Finding::error("beliefnav::map::format", message).maybe_help(help)
        }
        MapError::Invalid { .. } => {
            // "feature 3 (`x`) reuses the id of feature 1": point at the later `x`.
            let named = message.split('`').nth(1).unwrap_or_default();
            let nth = if message.contains("reuses") {
                usize::MAX
            } else {
                0
            };
            let f = Finding::error("beliefnav::map::invalid", message.clone()).maybe_help(help);
            match spans.id(named, nth) {
                Some(s) => f.area(named).at(Some(s)),
                None => f,
            }
        }
    }
}

/// An area's geometry once its rings passed the checks.
pub(super) struct Geo {
    pub(super) shapes: Vec<Shape>,
    pub(super) size: f64,
    pub(super) lo: P2,
    pub(super) hi: P2,
}

pub(super) struct Ctx<'a> {
    pub(super) raw: &'a RawMap,
    pub(super) spans: &'a MapSpans,
    /// For each area, which occurrence of its id it is (0 for the first).
    pub(super) nth: Vec<usize>,
    /// id -> index of its first area.
    pub(super) by_id: HashMap<&'a str, usize>,
}

impl Ctx<'_> {
    pub(super) fn span(&self, i: usize) -> Option<SourceSpan> {
        self.spans.id(&self.raw.areas[i].id, self.nth[i])
    }

    pub(super) fn about(&self, f: Finding, i: usize) -> Finding {
        f.area(&self.raw.areas[i].id).at(self.span(i))
    }

    /// "`124`", or "`<uuid>` (classroom 100.1)" when the id alone says nothing.
    pub(super) fn who(&self, i: usize) -> String {
        let a = &self.raw.areas[i];
        let word = [&a.name, &a.subcategory]
            .into_iter()
            .flatten()
            .find(|w| !w.trim().is_empty());
        match word {
            Some(w) if !names::sayable_id(&a.id) => format!("`{}` ({})", a.id, w.trim()),
            _ => format!("`{}`", a.id),
        }
    }

    pub(super) fn suggest(&self, id: &str) -> String {
        did_you_mean(id, self.by_id.keys().copied())
            .unwrap_or_else(|| "use the id of an area of this map".into())
    }
}

fn check_raw_into(
    raw: &RawMap,
    params: &MapParams,
    known: &[String],
    spans: &MapSpans,
    report: &mut Report,
) {
    if raw.areas.is_empty() {
        report.push(
            Finding::error(
                "beliefnav::check::no_areas",
                format!("map `{}` has no areas", raw.name),
            )
            .help("add at least one area with an id, a category and a polygon"),
        );
        return;
    }
    if raw.areas.len() > params.max_areas {
        let message = format!(
            "map `{}` has {} areas; at most {} are accepted",
            raw.name,
            raw.areas.len(),
            params.max_areas
        );
        report.push(Finding::error("beliefnav::check::too_many_areas", message).help(
            "split the map by building or level (`--level`), or raise `map.max_areas` in the rule file",
        ));
        return;
    }
    if !raw.north.is_finite() {
        report.push(
            Finding::error("beliefnav::check::north", "`north` is not a finite angle")
                .help("give north in degrees, e.g. 90.0 for +y"),
        );
    }
    // Goal points as the loader finds them (a north that is no angle is reported above).
    let rad = raw.north.rem_euclid(360.0).to_radians();
    let north = if rad.is_finite() {
        nalgebra::Vector2::new(rad.cos(), rad.sin())
    } else {
        nalgebra::Vector2::new(0.0, 1.0)
    };
    let mut ctx = Ctx {
        raw,
        spans,
        nth: Vec::with_capacity(raw.areas.len()),
        by_id: HashMap::new(),
    };
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for (i, a) in raw.areas.iter().enumerate() {
        let count = seen.entry(a.id.as_str()).or_default();
        ctx.nth.push(*count);
        *count += 1;
        ctx.by_id.entry(a.id.as_str()).or_insert(i);
    }
    if let Some(s) = &raw.start {
        if !ctx.by_id.contains_key(s.as_str()) {
            report.push(
                Finding::error(
                    "beliefnav::check::unknown_start",
                    format!("`start` names unknown area `{s}`"),
                )
                .help(ctx.suggest(s))
                .at(spans.start()),
            );
        }
    }

    let mut geo: Vec<Option<Geo>> = Vec::with_capacity(raw.areas.len());
    for (i, a) in raw.areas.iter().enumerate() {
        if a.id.trim().is_empty() {
            report.push(
                Finding::error(
                    "beliefnav::check::empty_id",
                    format!("area #{i} has an empty id"),
                )
                .help("give every area a unique id, e.g. its room number"),
            );
        } else if ctx.nth[i] > 0 {
            let first = ctx.by_id[a.id.as_str()];
            let f = Finding::error(
                "beliefnav::check::duplicate_id",
                format!("duplicate area id `{}`: area #{first} has it too", a.id),
            );
            report.push(
                ctx.about(
                    f.help("area ids must be unique: rename one of them")
                        .label("used again here"),
                    i,
                ),
            );
        }
        let g = validate::area_geometry(a, params.max_vertices, &north)
            .map_err(|p| ctx.about(Finding::error(p.code, p.message).help(p.help), i));
        match g {
            Ok(g) => geo.push(Some(Geo {
                shapes: g.shapes,
                size: g.size,
                lo: g.lo,
                hi: g.hi,
            })),
            Err(f) => {
                report.push(f);
                geo.push(None);
            }
        }
    }

    // Areas drawn on top of one another make every pairwise check (and its findings) grow
    // with the square of their number: say so once, as loading does, and skip those checks.
    let limit = crate::map::max_wall_pairs(geo.len());
    if wall_pair_count(&ctx, &geo, params.adjacency_tolerance, limit) > limit {
        let message = format!(
            "more than {} pairs of areas share a wall ({} areas): areas are drawn on top of one another, so overlaps, doors and reachability were not checked",
            crate::map::max_wall_pairs(geo.len()),
            geo.len()
        );
        report.push(
            Finding::error("beliefnav::check::stacked", message)
                .help("remove the repeated areas, or give each its own `level`; the map does not load as it is"),
        );
        names::check_words(&ctx, report);
        names::check_categories(&ctx, known, report);
        return;
    }
    check_overlaps(&ctx, &geo, report);
    let doors = links::check_doors(&ctx, &geo, report);
    links::check_reachability(&ctx, &geo, doors, params, report);
    names::check_words(&ctx, report);
    names::check_categories(&ctx, known, report);
}

fn boxes_within(a: &Geo, b: &Geo, margin: f64) -> bool {
    a.lo.x <= b.hi.x + margin
        && b.lo.x <= a.hi.x + margin
        && a.lo.y <= b.hi.y + margin
        && b.lo.y <= a.hi.y + margin
}

/// How many pairs of areas share a wall, counted as [`Map::from_raw`] counts them (same
/// levels, same tolerance), no further than just past `limit`: check and load must agree on
/// which maps are refused.
fn wall_pair_count(ctx: &Ctx, geo: &[Option<Geo>], tol: f64, limit: usize) -> usize {
    use parry2d_f64::bounding_volume::Aabb;
    use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
    let valid: Vec<(usize, &Geo)> = geo
        .iter()
        .enumerate()
        .filter_map(|(i, g)| g.as_ref().map(|g| (i, g)))
        .collect();
    let boxes: Vec<Aabb> = valid.iter().map(|(_, g)| Aabb::new(g.lo, g.hi)).collect();
    let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
    let grow = nalgebra::Vector2::new(tol, tol);
    let level = |i: usize| ctx.raw.areas[i].level.as_deref();
    let mut n = 0;
    for &(i, gi) in &valid {
        let query = Aabb::new(gi.lo - grow, gi.hi + grow);
        for k in bvh.intersect_aabb(&query) {
            let (j, gj) = valid[k as usize];
            if j <= i || !crate::map::same_level_labels(level(i), level(j)) {
                continue;
            }
            let (len, mid) = crate::map::geometry::shared_wall(&gi.shapes, &gj.shapes, tol);
            n += usize::from(mid.is_some() && len > 0.0);
        }
        if n > limit {
            break;
        }
    }
    n
}

/// Pairs of valid areas on the same level whose boxes come within `margin`, found through a BVH
/// of the boxes (all pairs would take minutes on a 100,000-area campus), in index order.
pub(super) fn near_pairs<'g>(
    ctx: &Ctx,
    geo: &'g [Option<Geo>],
    margin: f64,
) -> Vec<(usize, usize, &'g Geo, &'g Geo)> {
    use parry2d_f64::bounding_volume::Aabb;
    use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
    let valid: Vec<(usize, &Geo)> = geo
        .iter()
        .enumerate()
        .filter_map(|(i, g)| g.as_ref().map(|g| (i, g)))
        .collect();
    let boxes: Vec<Aabb> = valid.iter().map(|(_, g)| Aabb::new(g.lo, g.hi)).collect();
    let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
    let grow = nalgebra::Vector2::new(margin, margin);
    let mut out = Vec::new();
    for &(i, gi) in &valid {
        let query = Aabb::new(gi.lo - grow, gi.hi + grow);
        let mut near: Vec<usize> = bvh
            .intersect_aabb(&query)
            .map(|k| valid[k as usize].0)
            .filter(|&j| j > i)
            .collect();
        near.sort_unstable();
        for j in near {
            let gj = geo[j].as_ref().expect("only valid areas are indexed");
            if ctx.raw.areas[i].level == ctx.raw.areas[j].level && boxes_within(gi, gj, margin) {
                out.push((i, j, gi, gj));
            }
        }
    }
    out
}

fn check_overlaps(ctx: &Ctx, geo: &[Option<Geo>], report: &mut Report) {
    // outer area -> (inner area, shared m²): one finding per outer area, however many it holds.
    let mut nested: std::collections::BTreeMap<usize, Vec<(usize, f64)>> = Default::default();
    for (i, j, gi, gj) in near_pairs(ctx, geo, 0.0) {
        let shared = overlap_area(&gi.shapes, &gj.shapes);
        let (small, large) = if gi.size <= gj.size {
            (gi.size, gj.size)
        } else {
            (gj.size, gi.size)
        };
        if shared <= OVERLAP_MIN_M2 || shared <= OVERLAP_MIN_FRACTION * small {
            continue;
        }
        let (a, b) = (ctx.who(i), ctx.who(j));
        let inner = if gi.size <= gj.size { &a } else { &b };
        // Wholly inside a clearly larger area: a wing and its rooms (meant, `Map::inside` uses
        // it) or a corridor drawn under its rooms (not); the author has to say which.
        if shared >= 0.98 * small && small <= 0.8 * large {
            let (k, outer) = if gi.size <= gj.size { (i, j) } else { (j, i) };
            nested.entry(outer).or_default().push((k, shared));
            continue;
        }
        let message = format!(
            "areas {a} and {b} overlap by {shared:.1} m² ({:.0}% of {inner})",
            100.0 * shared / small
        );
        let help = "move the shared wall so the polygons only touch; an area meant to lie inside another must be drawn wholly inside it";
        let f = Finding::warning("beliefnav::check::overlap", message);
        report.push(ctx.about(f.help(help).label(format!("overlaps {a}")), j));
    }
    let help = "fine if the larger area is a wing or zone made of smaller ones; otherwise cut the smaller one out of it";
    for (outer, inner) in nested {
        let o = ctx.who(outer);
        let message = match inner.as_slice() {
            [(k, shared)] => format!("area {} lies inside area {o} ({shared:.1} m²)", ctx.who(*k)),
            more => format!(
                "{} areas ({}) lie inside area {o}",
                more.len(),
                super::listed(more.iter().map(|(k, _)| ctx.who(*k)).collect(), 5)
            ),
        };
        let f = Finding::warning("beliefnav::check::nested", message);
        report.push(ctx.about(f.help(help).label(format!("inside {o}")), inner[0].0));
    }
}
