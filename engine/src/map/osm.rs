//! OpenStreetMap indoor maps (Simple Indoor Tagging) from `.osm` XML, as JOSM, the OSM API or
//! Overpass export them.
//!
//! Closed ways and multipolygon relations tagged `indoor=room|area|corridor` become areas, one per
//! level they lie on (`level=0;1`, `-1-3`, `repeat_on`: ids get `@LEVEL`), described by the tag
//! table `rules/osm.ron` (see [`super::osm_tags`]). A `door=*` or `entrance=*` node shared by two
//! areas' outlines becomes a door between them; a named entrance or a main or emergency one
//! becomes a small exit area, a landmark joined to the areas it opens into. Areas without any
//! door node are joined to the areas they share a wall with, or else to the area they lie in:
//! most real maps draw no doors for shops. Coordinates are projected to local metres about the
//! mean of the areas' nodes.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use miette::{NamedSource, SourceSpan};

use super::error::MapError;
use super::geojson::{
    build_shape, file_stem, line_col_offset, read_text, unordered, LonLatPolygon,
};
use super::osm_tags::{self, OsmTags, Tags};
use super::project::{check_lon_lat, in_ring, Projector};
use super::raw::{Pt, RawArea, RawMap};

mod placed;
use placed::Placed;

/// Side of the square exit area drawn around an entrance node, in metres.
const ENTRANCE_SIZE_M: f64 = 2.0;
/// Side of the square area drawn around a point of interest (an ATM node), as for IMDF amenities.
const POI_SIZE_M: f64 = 1.5;

/// How to read an `.osm` file.
#[derive(Debug, Clone)]
pub struct OsmOptions {
    pub tags: OsmTags,
    /// Preferred language of names (`name:de`...); `name` when the element has none in it.
    pub language: String,
}

impl Default for OsmOptions {
    fn default() -> Self {
        OsmOptions {
            tags: OsmTags::default(),
            language: "en".into(),
        }
    }
}

/// Loads an `.osm` XML file.
pub fn load_osm(path: &Path) -> Result<RawMap, MapError> {
    load_osm_with_warnings(path).map(|(map, _)| map)
}

/// Loads an `.osm` XML file, also returning what was skipped (open ways, lone doors...).
pub fn load_osm_with_warnings(path: &Path) -> Result<(RawMap, Vec<String>), MapError> {
    load_osm_with(path, &OsmOptions::default())
}

/// [`load_osm_with_warnings`] with a tag table and a language.
pub fn load_osm_with(path: &Path, opts: &OsmOptions) -> Result<(RawMap, Vec<String>), MapError> {
    let text = read_text(path)?;
    parse(&text, &path.display().to_string(), &file_stem(path), opts)
}

/// Parses OSM XML text; `name` is used in messages and as the map name when the file has none.
pub fn parse_osm(text: &str, name: &str) -> Result<RawMap, MapError> {
    parse(text, name, name, &OsmOptions::default()).map(|(map, _)| map)
}

/// [`parse_osm`], also returning the warnings.
pub fn parse_osm_with_warnings(text: &str, name: &str) -> Result<(RawMap, Vec<String>), MapError> {
    parse(text, name, name, &OsmOptions::default())
}

/// [`parse_osm_with_warnings`] with a tag table and a language.
pub fn parse_osm_with(
    text: &str,
    name: &str,
    opts: &OsmOptions,
) -> Result<(RawMap, Vec<String>), MapError> {
    parse(text, name, name, opts)
}

/// Builds errors that point into the file.
struct Source<'a> {
    path: &'a str,
    text: &'a str,
}

impl Source<'_> {
    fn error(&self, span: Option<SourceSpan>, message: String, help: &str) -> MapError {
        MapError::Syntax {
            path: self.path.to_string(),
            format: "OSM XML",
            message,
            src: NamedSource::new(self.path, self.text.to_string()),
            span,
            help: Some(help.to_string()),
        }
    }

    fn at(&self, node: roxmltree::Node, message: String, help: &str) -> MapError {
        let r = node.range();
        self.error(
            Some(SourceSpan::from((r.start, r.end - r.start))),
            message,
            help,
        )
    }
}

struct Way {
    id: i64,
    nodes: Vec<i64>,
    tags: Tags,
}

struct Relation {
    id: i64,
    /// `(way id, is_inner)`; non-way members are ignored.
    ways: Vec<(i64, bool)>,
    tags: Tags,
}

/// An area candidate: its OSM element, tags and rings of node ids (outer rings first).
struct Candidate<'a> {
    element: String,
    /// `w<id>` or `r<id>`, the id of last resort.
    fallback_id: String,
    tags: &'a Tags,
    outers: Vec<&'a [i64]>,
    inners: Vec<&'a [i64]>,
}

fn parse(
    text: &str,
    path: &str,
    fallback_name: &str,
    opts: &OsmOptions,
) -> Result<(RawMap, Vec<String>), MapError> {
    let src = Source { path, text };
    let doc = read_document(&src)?;
    let file = Elements::read(&src, doc.root_element())?;
    let mut warnings = Vec::new();
    let mut skipped = Skipped::default();
    let way_index: HashMap<i64, &Way> = file.ways.iter().map(|w| (w.id, w)).collect();
    let mut candidates = way_candidates(&file.ways, opts, &mut warnings, &mut skipped);
    candidates.extend(relation_candidates(
        &file.relations,
        &way_index,
        opts,
        &mut warnings,
        &mut skipped,
    ));
    let polygons = lon_lat_polygons(&candidates, &file.coords, path)?;
    let projector = Projector::from_points(polygons.iter().flatten().flatten().flatten().copied())?;
    let mut placed = Placed::indoor(&candidates, &polygons, projector, opts, &mut warnings)?;
    let door_nodes = placed.node_doors(&file.node_tags, &mut warnings);
    let with_node_doors: HashSet<String> = placed.doors.ids();
    placed.entrances(&door_nodes, &file, opts, &mut warnings);
    placed.points_of_interest(&file, opts, &mut warnings, &mut skipped);
    warnings.extend(skipped.warnings());
    let georef = Some(placed.projector.origin());
    let (areas, mut doors) = (placed.areas, placed.doors.list);
    doors.extend(inferred_doors(&areas, &doors, &with_node_doors));

    let name = building_name(
        &file.ways,
        &file.relations,
        &way_index,
        &file.coords,
        &candidates,
    )
    .unwrap_or_else(|| fallback_name.to_string());
    Ok((
        RawMap {
            robot_frame: None,
            name,
            north: 90.0,
            georef,
            start: None,
            areas,
            doors,
        },
        warnings,
    ))
}

/// The XML document, if it is well-formed and its root is `<osm>`.
fn read_document<'t>(src: &Source<'t>) -> Result<roxmltree::Document<'t>, MapError> {
    let (text, path) = (src.text, src.path);
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let (row, col) = (e.pos().row as usize, e.pos().col as usize);
        let span = line_col_offset(text, row, col, true).map(|at| SourceSpan::from((at, 0)));
        src.error(span, e.to_string(), "fix the XML at the marked position")
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "osm" {
        return Err(src.at(
            root,
            format!(
                "`{path}` is not OSM XML: its root element is `<{}>`",
                root.tag_name().name()
            ),
            "export the map as `.osm` XML (JOSM: File > Save As, or the OSM API `map` call)",
        ));
    }
    Ok(doc)
}

/// The nodes, ways and relations of a file, deleted ones left out.
struct Elements {
    /// Node id -> `(lon, lat)`.
    coords: HashMap<i64, (f64, f64)>,
    /// Node id -> its tags, for nodes that have any.
    node_tags: HashMap<i64, Tags>,
    ways: Vec<Way>,
    relations: Vec<Relation>,
}

impl Elements {
    fn read(src: &Source, root: roxmltree::Node) -> Result<Elements, MapError> {
        let mut file = Elements {
            coords: HashMap::new(),
            node_tags: HashMap::new(),
            ways: Vec::new(),
            relations: Vec::new(),
        };
        for el in root.children().filter(|n| n.is_element()) {
            // JOSM keeps deleted objects in saved files until upload.
            if el.attribute("action") == Some("delete") || el.attribute("visible") == Some("false")
            {
                continue;
            }
            let kind = el.tag_name().name();
            if !matches!(kind, "node" | "way" | "relation") {
                continue;
            }
            let id = number::<i64>(src, el, "id")?;
            let tags = tags_of(el);
            match kind {
                "node" => file.read_node(src, el, id, tags)?,
                "way" => {
                    let nodes = el
                        .children()
                        .filter(|c| c.has_tag_name("nd"))
                        .map(|nd| number::<i64>(src, nd, "ref"))
                        .collect::<Result<_, _>>()?;
                    file.ways.push(Way { id, nodes, tags });
                }
                _ => {
                    let mut members = Vec::new();
                    for m in el.children().filter(|c| c.has_tag_name("member")) {
                        if m.attribute("type") == Some("way") {
                            members.push((
                                number::<i64>(src, m, "ref")?,
                                m.attribute("role") == Some("inner"),
                            ));
                        }
                    }
                    file.relations.push(Relation {
                        id,
                        ways: members,
                        tags,
                    });
                }
            }
        }
        Ok(file)
    }

    fn read_node(
        &mut self,
        src: &Source,
        el: roxmltree::Node,
        id: i64,
        tags: Tags,
    ) -> Result<(), MapError> {
        let (lat, lon) = (
            number::<f64>(src, el, "lat")?,
            number::<f64>(src, el, "lon")?,
        );
        check_lon_lat(lon, lat, &format!("node {id}")).map_err(|e| {
            src.at(
                el,
                e.to_string(),
                "OSM nodes carry WGS84 `lat` and `lon` in degrees",
            )
        })?;
        self.coords.insert(id, (lon, lat));
        if !tags.is_empty() {
            self.node_tags.insert(id, tags);
        }
        Ok(())
    }
}

/// Whether a way is a ring: at least three corners, and back to the first node.
fn closed(w: &Way) -> bool {
    w.nodes.len() >= 4 && w.nodes.first() == w.nodes.last()
}

/// The closed ways the tag table makes areas; the others with a place tag are counted as skipped.
fn way_candidates<'a>(
    ways: &'a [Way],
    opts: &OsmOptions,
    warnings: &mut Vec<String>,
    skipped: &mut Skipped,
) -> Vec<Candidate<'a>> {
    let mut candidates = Vec::new();
    for w in ways {
        if area_kind(&w.tags, &opts.tags).is_none() {
            if let Some(tag) = place_tag(&w.tags) {
                skipped.add("way(s)", tag, reason_of(&w.tags, &opts.tags));
            }
            continue;
        }
        if !closed(w) {
            warnings.push(format!(
                "way {}: skipped, an `indoor` area must be a closed way",
                w.id
            ));
            continue;
        }
        candidates.push(Candidate {
            element: format!("way {}", w.id),
            fallback_id: format!("w{}", w.id),
            tags: &w.tags,
            outers: vec![&w.nodes],
            inners: vec![],
        });
    }
    candidates
}

/// The multipolygon relations the tag table makes areas, made of closed ways in the file.
fn relation_candidates<'a>(
    relations: &'a [Relation],
    way_index: &HashMap<i64, &'a Way>,
    opts: &OsmOptions,
    warnings: &mut Vec<String>,
    skipped: &mut Skipped,
) -> Vec<Candidate<'a>> {
    let mut candidates = Vec::new();
    for r in relations {
        if area_kind(&r.tags, &opts.tags).is_none() {
            if let Some(tag) = place_tag(&r.tags) {
                skipped.add("relation(s)", tag, reason_of(&r.tags, &opts.tags));
            }
            continue;
        }
        if r.tags.get("type").map(String::as_str) != Some("multipolygon") {
            continue;
        }
        let members: Option<Vec<(&Way, bool)>> = r
            .ways
            .iter()
            .map(|(id, inner)| way_index.get(id).map(|w| (*w, *inner)))
            .collect();
        let Some(members) = members.filter(|m| m.iter().all(|(w, _)| closed(w))) else {
            warnings.push(format!(
                "relation {}: skipped, only multipolygons of closed ways that are all in the file are supported",
                r.id
            ));
            continue;
        };
        let (inners, outers): (Vec<_>, Vec<_>) = members.into_iter().partition(|(_, inner)| *inner);
        if outers.is_empty() {
            warnings.push(format!("relation {}: skipped, it has no outer way", r.id));
            continue;
        }
        candidates.push(Candidate {
            element: format!("relation {}", r.id),
            fallback_id: format!("r{}", r.id),
            tags: &r.tags,
            outers: outers.iter().map(|(w, _)| w.nodes.as_slice()).collect(),
            inners: inners.iter().map(|(w, _)| w.nodes.as_slice()).collect(),
        });
    }
    candidates
}

/// Each candidate's polygons in `(lon, lat)`: one per outer ring, the holes in the first.
fn lon_lat_polygons(
    candidates: &[Candidate],
    coords: &HashMap<i64, (f64, f64)>,
    path: &str,
) -> Result<Vec<Vec<LonLatPolygon>>, MapError> {
    let lon_lat = |element: &str, ring: &[i64]| -> Result<Vec<(f64, f64)>, MapError> {
        ring.iter()
            .map(|id| {
                coords.get(id).copied().ok_or_else(|| {
                    MapError::invalid(
                        format!("{element} uses node {id}, which is not in `{path}`"),
                        Some("export the area together with all its nodes (JOSM downloads them; Overpass needs `(._;>;);`)".into()),
                    )
                })
            })
            .collect()
    };
    let mut polygons: Vec<Vec<LonLatPolygon>> = Vec::with_capacity(candidates.len());
    for c in candidates {
        let mut list: Vec<LonLatPolygon> = Vec::new();
        for ring in &c.outers {
            list.push(vec![lon_lat(&c.element, ring)?]);
        }
        // Holes go to the main (first) outer ring; RawArea parts cannot have holes.
        if let Some(main) = list.first_mut() {
            for ring in &c.inners {
                main.push(lon_lat(&c.element, ring)?);
            }
        }
        polygons.push(list);
    }
    Ok(polygons)
}

fn number<T: std::str::FromStr>(
    src: &Source,
    el: roxmltree::Node,
    attr: &str,
) -> Result<T, MapError> {
    let raw = el.attribute(attr);
    raw.and_then(|v| v.trim().parse().ok()).ok_or_else(|| {
        src.at(
            el,
            format!(
                "`<{}>` has an invalid `{attr}` attribute `{}`",
                el.tag_name().name(),
                raw.unwrap_or("")
            ),
            &format!("give every `<{}>` a numeric `{attr}`", el.tag_name().name()),
        )
    })
}

fn tags_of(el: roxmltree::Node) -> Tags {
    el.children()
        .filter(|c| c.has_tag_name("tag"))
        .filter_map(|t| {
            Some((
                t.attribute("k")?.to_string(),
                t.attribute("v")?.trim().to_string(),
            ))
        })
        .collect()
}

fn indoor_kind(tags: &Tags) -> Option<&'static str> {
    match tags.get("indoor").map(String::as_str) {
        Some("room") => Some("room"),
        Some("area") => Some("area"),
        Some("corridor") => Some("corridor"),
        _ => None,
    }
}

/// Keys that say what a place is for: an `indoor=yes` outline or a node carrying one with an
/// entry in the tag table is a place a person can ask for ("the pharmacy", "the ATM").
const PLACE_KEYS: [&str; 7] = [
    "amenity",
    "shop",
    "healthcare",
    "office",
    "craft",
    "tourism",
    "leisure",
];

/// The first place tag of an element, as `key=value`.
fn place_tag(tags: &Tags) -> Option<String> {
    PLACE_KEYS
        .iter()
        .find_map(|k| tags.get(*k).map(|v| format!("{k}={v}")))
}

/// Whether the tag table gives one of the element's place tags a kind.
fn known_place(tags: &Tags, table: &OsmTags) -> bool {
    PLACE_KEYS.iter().any(|k| {
        let (Some(v), Some(values)) = (tags.get(*k), table.tags.get(*k)) else {
            return false;
        };
        v.split(';')
            .map(str::trim)
            .any(|v| v != "no" && (values.contains_key(v) || values.contains_key("*")))
    })
}

/// The kind an outline is loaded as: Simple Indoor Tagging's `indoor=room|area|corridor`, or
/// `indoor=yes` on a place the tag table knows (the station's pharmacy is tagged so).
fn area_kind(tags: &Tags, table: &OsmTags) -> Option<&'static str> {
    indoor_kind(tags).or_else(|| {
        (tags.get("indoor").map(String::as_str) == Some("yes") && known_place(tags, table))
            .then_some("area")
    })
}

/// Counts of what was left out, by element kind, tag and reason: one warning each, so a user
/// sees that the station's ATMs were not loaded, and why.
#[derive(Default)]
struct Skipped(std::collections::BTreeMap<(&'static str, String, &'static str), usize>);

impl Skipped {
    fn add(&mut self, kind: &'static str, tag: String, reason: &'static str) {
        *self.0.entry((kind, tag, reason)).or_default() += 1;
    }

    fn warnings(self) -> Vec<String> {
        self.0
            .into_iter()
            .map(|((kind, tag, why), n)| format!("skipped {n} {kind} tagged `{tag}`: {why}"))
            .collect()
    }
}

/// Kind, name and aliases of an element (no id, level or polygon yet).
fn describe(tags: &Tags, fallback: &str, opts: &OsmOptions) -> RawArea {
    let kind = opts.tags.kind(tags, fallback);
    let (name, names) = osm_tags::names(tags, &opts.language);
    let mut area = RawArea::new(String::new(), kind.category, Vec::new());
    area.subcategory = kind.subcategory;
    let mut seen: HashSet<String> = name.iter().map(|n| n.to_lowercase()).collect();
    seen.extend(area.subcategory.iter().map(|s| s.to_lowercase()));
    area.aliases = names
        .into_iter()
        .chain(kind.aliases)
        .filter(|a| seen.insert(a.to_lowercase()))
        .collect();
    area.name = name;
    area
}

/// The unit normal of the edge of `a` nearest to `p`, pointing out of `a`, when `p` lies on
/// that edge (within 0.5 m); `None` for a point well inside or outside.
fn outward_normal(a: &RawArea, p: (f64, f64)) -> Option<(f64, f64)> {
    let ring = &a.polygon;
    let mut best: Option<(f64, (f64, f64))> = None;
    for k in 0..ring.len() {
        let (a0, a1) = (ring[k], ring[(k + 1) % ring.len()]);
        let (vx, vy) = (a1.0 - a0.0, a1.1 - a0.1);
        let l2 = vx * vx + vy * vy;
        if l2 <= 0.0 {
            continue;
        }
        let t = (((p.0 - a0.0) * vx + (p.1 - a0.1) * vy) / l2).clamp(0.0, 1.0);
        let d = (p.0 - a0.0 - t * vx).hypot(p.1 - a0.1 - t * vy);
        if best.is_none_or(|b| d < b.0) {
            let l = l2.sqrt();
            best = Some((d, (-vy / l, vx / l)));
        }
    }
    let (d, (nx, ny)) = best?;
    if d >= 0.5 {
        return None;
    }
    // Pointing out: a step along it leaves the area.
    let probe = (p.0 + 0.25 * nx, p.1 + 0.25 * ny);
    Some(if inside(a, probe) {
        (-nx, -ny)
    } else {
        (nx, ny)
    })
}

/// An entrance node worth a landmark of its own: named, or a main or emergency entrance.
fn is_landmark(tags: &Tags) -> bool {
    let entrance = tags.get("entrance").map(String::as_str);
    let named = tags.get("name").is_some_and(|n| !n.trim().is_empty());
    (named && tags.contains_key("entrance")) || matches!(entrance, Some("main" | "emergency"))
}

/// The tags that describe an entrance: its kind and names, not the shop it may also be mapped as.
fn entrance_tags(tags: &Tags) -> Tags {
    let keep = |k: &str| k == "entrance" || k == "ref" || k == "door" || k.starts_with("name");
    tags.iter()
        .filter(|(k, _)| keep(k))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

fn on_levels(area: &RawArea, levels: &[String]) -> bool {
    levels.is_empty() || area.level.as_ref().is_some_and(|l| levels.contains(l))
}

/// What names an area's id: a `ref` that reads as a room number ("E023", "2.101": no spaces),
/// else the name, else a `ref` of any form, else the element. A ref such as "Berlin 4" (a
/// restaurant's branch number) says nothing a visitor would use as an id.
fn id_base(tags: &Tags, name: Option<&String>, fallback: &str) -> String {
    let given = |s: &&String| !s.trim().is_empty();
    let reference = tags.get("ref").filter(given);
    let room_number = reference.filter(|r| !r.trim().contains(char::is_whitespace));
    room_number
        .or(name.filter(given))
        .or(reference)
        .cloned()
        .unwrap_or_else(|| fallback.to_string())
}

/// The name of the building the indoor areas lie in: of the named `building` outlines (ways,
/// or a multipolygon's outer ways), the one around the most areas. The first named building
/// in the file is often a neighbour (the station's file names "Cube Berlin" first).
fn building_name(
    ways: &[Way],
    relations: &[Relation],
    way_index: &HashMap<i64, &Way>,
    coords: &HashMap<i64, (f64, f64)>,
    candidates: &[Candidate],
) -> Option<String> {
    let ring = |nodes: &[i64]| -> Option<Vec<Pt>> {
        nodes.iter().map(|n| coords.get(n).copied()).collect()
    };
    let named = |t: &Tags| {
        t.contains_key("building")
            .then(|| t.get("name"))
            .flatten()
            .filter(|n| !n.trim().is_empty())
            .cloned()
    };
    let mut buildings: Vec<(String, Vec<Vec<Pt>>)> = Vec::new();
    for w in ways {
        if let (Some(n), Some(r)) = (named(&w.tags), ring(&w.nodes)) {
            buildings.push((n, vec![r]));
        }
    }
    for r in relations {
        if let Some(n) = named(&r.tags) {
            let outers = r
                .ways
                .iter()
                .filter(|(_, inner)| !inner)
                .filter_map(|(id, _)| way_index.get(id).and_then(|w| ring(&w.nodes)))
                .collect();
            buildings.push((n, outers));
        }
    }
    // A sample is enough to tell which building holds the areas, and keeps a file of many
    // buildings and areas from a product of both.
    let step = (candidates.len() / 500).max(1);
    let points: Vec<Pt> = candidates
        .iter()
        .step_by(step)
        .filter_map(|c| c.outers.first().and_then(|r| r.first()))
        .filter_map(|n| coords.get(n).copied())
        .collect();
    let mut best: Option<(usize, String)> = None;
    for (name, rings) in buildings {
        let n = points
            .iter()
            .filter(|&&p| rings.iter().any(|r| in_ring(r, p)))
            .count();
        if n > 0 && best.as_ref().is_none_or(|(m, _)| n > *m) {
            best = Some((n, name));
        }
    }
    best.map(|(_, name)| name)
}

/// Why an outline with a place tag was not loaded, for the skip warning.
fn reason_of(tags: &Tags, table: &OsmTags) -> &'static str {
    match (
        tags.get("indoor").map(String::as_str),
        known_place(tags, table),
    ) {
        (Some("yes"), _) => "`indoor=yes` with no kind for that tag in the tag table",
        (_, true) => "no `indoor=room|area|corridor` (or `indoor=yes`) tag",
        (_, false) => "no `indoor` area tag and no kind for that tag in the tag table",
    }
}

/// The surface of an area's outline (holes and parts aside): enough to pick the smallest of
/// the areas a point stands in.
fn ring_size(area: &RawArea) -> f64 {
    let r = &area.polygon;
    (0..r.len())
        .map(|k| {
            let (a, b) = (r[k], r[(k + 1) % r.len()]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum::<f64>()
        .abs()
        / 2.0
}

fn inside(area: &RawArea, p: Pt) -> bool {
    let in_hole = area.holes.iter().any(|h| in_ring(h, p));
    (in_ring(&area.polygon, p) && !in_hole) || area.parts.iter().any(|r| in_ring(r, p))
}

/// Unique area ids: the wanted one, `id@level` for an element on several levels or a repeated
/// name, the OSM element id as the last resort.
#[derive(Default)]
struct Ids {
    taken: HashSet<String>,
}

impl Ids {
    /// One `(id, level)` per level (one unlevelled pair when `levels` is empty).
    fn per_level(
        &mut self,
        base: &str,
        fallback: &str,
        levels: Vec<String>,
    ) -> Vec<(String, Option<String>)> {
        let several = levels.len() > 1;
        let levels: Vec<Option<String>> = if levels.is_empty() {
            vec![None]
        } else {
            levels.into_iter().map(Some).collect()
        };
        levels
            .into_iter()
            .map(|level| {
                let at = |b: &str| level.as_ref().map(|l| format!("{b}@{l}"));
                let mut wanted: Vec<String> = Vec::new();
                if !several {
                    wanted.push(base.to_string());
                }
                wanted.extend(at(base));
                wanted.extend(at(fallback));
                wanted.push(fallback.to_string());
                let mut k = 2;
                let id = loop {
                    if let Some(w) = wanted.iter().find(|w| !self.taken.contains(*w)) {
                        break w.clone();
                    }
                    // The same element listed twice: number the repeats.
                    wanted = vec![format!("{fallback}#{k}")];
                    k += 1;
                };
                self.taken.insert(id.clone());
                (id, level)
            })
            .collect()
    }
}

/// Doors without repeats, in the order found.
#[derive(Default)]
struct Doors {
    list: Vec<(String, String)>,
    seen: HashSet<(String, String)>,
}

impl Doors {
    fn add(&mut self, a: &str, b: &str) {
        if a != b && self.seen.insert(unordered(a, b)) {
            self.list.push((a.to_string(), b.to_string()));
        }
    }

    fn ids(&self) -> HashSet<String> {
        self.list
            .iter()
            .flat_map(|(a, b)| [a.clone(), b.clone()])
            .collect()
    }
}

/// Doors for the areas no door node opens: to the areas they share a wall with, or else to the
/// smallest area they lie in (a shop drawn inside a concourse).
fn inferred_doors(
    areas: &[RawArea],
    known: &[(String, String)],
    with_node_doors: &HashSet<String>,
) -> Vec<(String, String)> {
    let params = crate::rules::MapParams::default();
    let raw = RawMap {
        robot_frame: None,
        name: String::new(),
        north: 90.0,
        start: None,
        areas: areas.to_vec(),
        doors: Vec::new(),
        georef: None,
    };
    // Invalid outlines are reported by the real load; without geometry nothing is inferred.
    let Ok(map) = super::Map::from_raw(raw, &params) else {
        return Vec::new();
    };
    let mut doors = Doors::default();
    for (a, b) in known {
        doors.add(a, b);
    }
    let open = |i: usize| !with_node_doors.contains(&areas[i].id);
    for (i, touching) in map.touching.iter().enumerate() {
        for &(j, len, _) in touching {
            if j > i && len >= params.adjacency_min_shared && (open(i) || open(j)) {
                doors.add(&areas[i].id, &areas[j].id);
            }
        }
    }
    let joined = doors.ids();
    for (j, a) in map.areas.iter().enumerate() {
        if joined.contains(&a.id) {
            continue;
        }
        let outer = map
            .within_box(a.lo, a.hi, 0.0)
            .into_iter()
            .filter(|&i| i != j && map.same_level(i, j) && map.areas[i].size > a.size)
            .filter(|&i| map.contains(i, &a.centroid))
            .min_by(|&x, &y| map.areas[x].size.total_cmp(&map.areas[y].size));
        if let Some(i) = outer {
            doors.add(&map.areas[i].id, &a.id);
        }
    }
    doors.list.split_off(known.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIXTURE: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/two_levels.osm"
    );

    #[test]
    fn loads_the_two_level_fixture() {
        let (map, warnings) = load_osm_with_warnings(Path::new(FIXTURE)).expect("fixture loads");
        let ids: Vec<&str> = map.areas.iter().map(|a| a.id.as_str()).collect();
        assert_eq!(
            ids,
            [
                "main corridor",
                "101",
                "102",
                "Toilets",
                "201",
                "202",
                "Toilets@1",
                "upper corridor"
            ]
        );
        assert_eq!(map.name, "two_levels");
        let area = |id: &str| map.areas.iter().find(|a| a.id == id).expect(id);
        assert_eq!(area("main corridor").category, "corridor");
        assert_eq!(area("101").subcategory.as_deref(), Some("lab"));
        assert_eq!(area("101").aliases, ["laboratory"]);
        assert_eq!(area("102").aliases, ["Dean's office", "Dean"]);
        let ladies = area("Toilets");
        assert_eq!(
            (ladies.subcategory.as_deref(), ladies.level.as_deref()),
            (Some("restroom"), Some("0"))
        );
        assert!(ladies.aliases.contains(&"ladies".into()));
        let gents = area("Toilets@1");
        assert!(
            gents.aliases.contains(&"gents".into()) && gents.name.as_deref() == Some("Toilets")
        );
        assert_eq!(area("202").subcategory.as_deref(), Some("conference room"));
        let upper = area("upper corridor");
        assert_eq!((upper.holes.len(), upper.level.as_deref()), (1, Some("1")));
        let (xs, _): (Vec<f64>, Vec<f64>) = upper.polygon.iter().copied().unzip();
        let width = xs.iter().copied().fold(f64::MIN, f64::max)
            - xs.iter().copied().fold(f64::MAX, f64::min);
        assert!(
            (width - 30.0).abs() < 0.05,
            "the corridor is 30 m long, got {width}"
        );

        let mut doors: Vec<(String, String)> =
            map.doors.iter().map(|(a, b)| unordered(a, b)).collect();
        doors.sort();
        let want = [
            ("101", "102"),
            ("101", "main corridor"),
            ("102", "main corridor"),
            ("Toilets", "main corridor"),
            ("201", "upper corridor"),
            ("202", "upper corridor"),
            ("Toilets@1", "upper corridor"),
        ];
        let mut want: Vec<(String, String)> = want.iter().map(|(a, b)| unordered(a, b)).collect();
        want.sort();
        assert_eq!(doors, want);
        // The second "Toilets" becomes "Toilets@1" without a warning: a repeated name is normal.
        assert_eq!(warnings.len(), 2, "{warnings:?}");
        assert!(warnings
            .iter()
            .any(|w| w.contains("way 21") && w.contains("closed")));
        assert!(warnings.iter().any(|w| w.contains("1 door node")));
    }

    #[test]
    fn bad_files_are_errors_with_spans() {
        match parse_osm("<osm><node id=\"1\" lat=\"x\" lon=\"2\"/></osm>", "bad.osm") {
            Err(MapError::Syntax {
                span: Some(span),
                message,
                ..
            }) => {
                assert_eq!(span.offset(), 5);
                assert!(
                    message.contains("`lat`") && message.contains("`x`"),
                    "{message}"
                );
            }
            other => panic!("expected a span, got {other:?}"),
        }
        let unclosed = "<osm>\n  <node id=\"1\" lat=\"1\" lon=\"2\">\n</osm>";
        assert!(matches!(
            parse_osm(unclosed, "t.osm"),
            Err(MapError::Syntax { span: Some(_), .. })
        ));
        let e = parse_osm("<gpx/>", "t.gpx").expect_err("not osm");
        assert!(e.to_string().contains("root element is `<gpx>`"), "{e}");
        let e = parse_osm("<osm><node id=\"1\" lat=\"95\" lon=\"2\"/></osm>", "t.osm")
            .expect_err("range");
        assert!(e.to_string().contains("latitude"), "{e}");
        let missing =
            "<osm><way id=\"7\"><nd ref=\"1\"/><nd ref=\"2\"/><nd ref=\"3\"/><nd ref=\"1\"/>\
            <tag k=\"indoor\" v=\"room\"/></way></osm>";
        assert!(parse_osm(missing, "t.osm")
            .expect_err("nodes")
            .to_string()
            .contains("way 7 uses node 1"));
        assert!(
            parse_osm("<osm/>", "t.osm").is_err(),
            "no areas: nothing to project"
        );
    }
}
