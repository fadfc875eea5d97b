//! OpenStreetMap indoor maps (Simple Indoor Tagging) from `.osm` XML, as JOSM or the OSM API
//! export them.
//!
//! Closed ways and multipolygon relations tagged `indoor=room|area|corridor` become areas; a
//! `door=*` (or `entrance=*`) node shared by two such areas becomes a door between them.
//! Coordinates are projected to local metres about the mean of the areas' nodes.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use miette::{NamedSource, SourceSpan};

use super::error::MapError;
use super::geojson::{
    build_shape, file_stem, line_col_offset, read_text, unordered, LonLatPolygon,
};
use super::project::{check_lon_lat, Projector};
use super::raw::{RawArea, RawMap};

type Tags = HashMap<String, String>;

/// Loads an `.osm` XML file.
pub fn load_osm(path: &Path) -> Result<RawMap, MapError> {
    load_osm_with_warnings(path).map(|(map, _)| map)
}

/// Loads an `.osm` XML file, also returning what was skipped (open ways, lone doors...).
pub fn load_osm_with_warnings(path: &Path) -> Result<(RawMap, Vec<String>), MapError> {
    let text = read_text(path)?;
    parse(&text, &path.display().to_string(), &file_stem(path))
}

/// Parses OSM XML text; `name` is used in messages and as the map name when the file has none.
pub fn parse_osm(text: &str, name: &str) -> Result<RawMap, MapError> {
    parse(text, name, name).map(|(map, _)| map)
}

/// [`parse_osm`], also returning the warnings.
pub fn parse_osm_with_warnings(text: &str, name: &str) -> Result<(RawMap, Vec<String>), MapError> {
    parse(text, name, name)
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

fn parse(text: &str, path: &str, fallback_name: &str) -> Result<(RawMap, Vec<String>), MapError> {
    let src = Source { path, text };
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

    let mut coords: HashMap<i64, (f64, f64)> = HashMap::new();
    let mut node_tags: HashMap<i64, Tags> = HashMap::new();
    let (mut ways, mut relations) = (Vec::new(), Vec::new());
    for el in root.children().filter(|n| n.is_element()) {
        // JOSM keeps deleted objects in saved files until upload.
        if el.attribute("action") == Some("delete") || el.attribute("visible") == Some("false") {
            continue;
        }
        let kind = el.tag_name().name();
        if !matches!(kind, "node" | "way" | "relation") {
            continue;
        }
        let id = number::<i64>(&src, el, "id")?;
        let tags = tags_of(el);
        match kind {
            "node" => {
                let (lat, lon) = (
                    number::<f64>(&src, el, "lat")?,
                    number::<f64>(&src, el, "lon")?,
                );
                check_lon_lat(lon, lat, &format!("node {id}")).map_err(|e| {
                    src.at(
                        el,
                        e.to_string(),
                        "OSM nodes carry WGS84 `lat` and `lon` in degrees",
                    )
                })?;
                coords.insert(id, (lon, lat));
                if !tags.is_empty() {
                    node_tags.insert(id, tags);
                }
            }
            "way" => {
                let nodes = el
                    .children()
                    .filter(|c| c.has_tag_name("nd"))
                    .map(|nd| number::<i64>(&src, nd, "ref"))
                    .collect::<Result<_, _>>()?;
                ways.push(Way { id, nodes, tags });
            }
            _ => {
                let mut members = Vec::new();
                for m in el.children().filter(|c| c.has_tag_name("member")) {
                    if m.attribute("type") == Some("way") {
                        members.push((
                            number::<i64>(&src, m, "ref")?,
                            m.attribute("role") == Some("inner"),
                        ));
                    }
                }
                relations.push(Relation {
                    id,
                    ways: members,
                    tags,
                });
            }
        }
    }

    let mut warnings = Vec::new();
    let way_index: HashMap<i64, &Way> = ways.iter().map(|w| (w.id, w)).collect();
    let closed = |w: &Way| w.nodes.len() >= 4 && w.nodes.first() == w.nodes.last();
    let mut candidates: Vec<Candidate> = Vec::new();
    for w in ways.iter().filter(|w| indoor_kind(&w.tags).is_some()) {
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
    for r in relations.iter().filter(|r| indoor_kind(&r.tags).is_some()) {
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
    for c in &candidates {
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
    let projector = Projector::from_points(polygons.iter().flatten().flatten().flatten().copied())?;

    let mut areas: Vec<RawArea> = Vec::with_capacity(candidates.len());
    let mut taken: HashSet<String> = HashSet::new();
    for (c, polys) in candidates.iter().zip(&polygons) {
        let shape = build_shape(polys, &projector, &c.element)?;
        let mut area = area_from_tags(c, &mut warnings, &mut taken);
        area.polygon = shape.polygon;
        area.holes = shape.holes;
        area.parts = shape.parts;
        areas.push(area);
    }

    let mut on_node: HashMap<i64, Vec<usize>> = HashMap::new();
    for (i, c) in candidates.iter().enumerate() {
        for &node in c.outers.iter().chain(&c.inners).flat_map(|r| r.iter()) {
            let list = on_node.entry(node).or_default();
            if !list.contains(&i) {
                list.push(i);
            }
        }
    }
    let (mut doors, mut seen, mut lone) = (Vec::new(), HashSet::new(), 0);
    let mut door_nodes: Vec<i64> = node_tags
        .iter()
        .filter(|(_, t)| {
            ["door", "entrance"]
                .iter()
                .any(|k| t.get(*k).is_some_and(|v| v != "no"))
        })
        .map(|(id, _)| *id)
        .collect();
    door_nodes.sort_unstable();
    for node in door_nodes {
        let on = on_node.get(&node).map_or(&[][..], Vec::as_slice);
        let mut paired = false;
        for (k, &a) in on.iter().enumerate() {
            for &b in &on[k + 1..] {
                // A node reused by outlines on two levels is not a door between them.
                let (la, lb) = (&areas[a].level, &areas[b].level);
                if la.is_some() && lb.is_some() && la != lb {
                    continue;
                }
                paired = true;
                if seen.insert(unordered(&areas[a].id, &areas[b].id)) {
                    doors.push((areas[a].id.clone(), areas[b].id.clone()));
                }
            }
        }
        if !paired {
            lone += 1;
        }
    }
    if lone > 0 {
        warnings.push(format!(
            "{lone} door node(s) are not shared by two indoor areas and were skipped"
        ));
    }

    let name = ways
        .iter()
        .map(|w| &w.tags)
        .chain(relations.iter().map(|r| &r.tags))
        .find(|t| t.contains_key("building") && t.contains_key("name"))
        .and_then(|t| t.get("name").cloned())
        .unwrap_or_else(|| fallback_name.to_string());
    Ok((
        RawMap {
            name,
            north: 90.0,
            georef: Some(projector.origin()),
            start: None,
            areas,
            doors,
        },
        warnings,
    ))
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

/// Category, labels and a unique id from the tags of one area.
fn area_from_tags(
    c: &Candidate,
    warnings: &mut Vec<String>,
    taken: &mut HashSet<String>,
) -> RawArea {
    let tag = |k: &str| c.tags.get(k).map(String::as_str).filter(|v| !v.is_empty());
    let mut category = indoor_kind(c.tags).unwrap_or("area").to_string();
    let mut subcategory = (category == "corridor").then(|| "corridor".to_string());
    let mut aliases: Vec<String> = Vec::new();
    if let Some(room) = tag("room") {
        match room_kind(room) {
            (Some(cat), sub) => {
                category = cat.into();
                subcategory = Some(sub);
            }
            (None, sub) => subcategory = Some(sub),
        }
        if subcategory.as_deref() != Some(&room.replace('_', " ")) {
            aliases.push(room.replace('_', " "));
        }
    } else if tag("stairs") == Some("yes") {
        (category, subcategory) = ("stairs".into(), Some("stairs".into()));
    } else if tag("highway") == Some("elevator") || tag("elevator") == Some("yes") {
        (category, subcategory) = ("elevator".into(), Some("elevator".into()));
    } else if let Some(amenity) = tag("amenity") {
        subcategory = Some(if amenity == "toilets" {
            "restroom".into()
        } else {
            amenity.replace('_', " ")
        });
    }
    // The same restroom qualifiers as rules/imdf.ron, so both formats match alike.
    for (key, words) in [
        ("female", &["women's", "female", "ladies"][..]),
        ("male", &["men's", "male", "gents"][..]),
        ("unisex", &["unisex", "all-gender"][..]),
        ("wheelchair", &["accessible"][..]),
    ] {
        if tag(key) == Some("yes") {
            aliases.extend(words.iter().map(|w| w.to_string()));
        }
    }
    for key in ["alt_name", "short_name", "official_name", "loc_name"] {
        aliases.extend(
            tag(key)
                .into_iter()
                .flat_map(|v| v.split(';'))
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(str::to_string),
        );
    }
    let name = tag("name").or_else(|| tag("name:en")).map(str::to_string);
    let level = tag("level").map(str::to_string);
    let fallback = c.fallback_id.clone();
    let base = tag("ref")
        .map(str::to_string)
        .or_else(|| name.clone())
        .unwrap_or_else(|| fallback.clone());
    let id = if taken.contains(&base) {
        let at_level = level
            .as_ref()
            .map(|l| format!("{base}@{l}"))
            .filter(|i| !taken.contains(i));
        let id = at_level.unwrap_or(fallback);
        warnings.push(format!(
            "{}: id `{base}` is already used by another area; using `{id}`",
            c.element
        ));
        aliases.push(base);
        id
    } else {
        base
    };
    taken.insert(id.clone());
    let mut area = RawArea::new(id, category, Vec::new());
    area.subcategory = subcategory;
    area.name = name;
    let mut seen: HashSet<String> = area.name.iter().map(|n| n.to_lowercase()).collect();
    area.aliases = aliases
        .into_iter()
        .filter(|a| seen.insert(a.to_lowercase()))
        .collect();
    area.level = level;
    area
}

/// `room=*` values: the category when it is not a plain room, and the subcategory.
fn room_kind(value: &str) -> (Option<&'static str>, String) {
    let sub = match value {
        "stairs" => return (Some("stairs"), "stairs".into()),
        "elevator" => return (Some("elevator"), "elevator".into()),
        "toilets" | "toilet" | "restroom" | "wc" | "bathroom" => "restroom",
        "conference" | "meeting" => "conference room",
        "class" | "classroom" => "classroom",
        "lecture" | "auditorium" => "auditorium",
        "laboratory" | "lab" => "lab",
        "storage" | "store" => "storage",
        "technical" => "technical room",
        "server" => "server room",
        other => return (None, other.replace('_', " ")),
    };
    (None, sub.into())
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
        assert_eq!(warnings.len(), 3, "{warnings:?}");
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
