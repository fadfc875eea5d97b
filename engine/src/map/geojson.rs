//! GeoJSON (RFC 7946) maps: a FeatureCollection of Polygon/MultiPolygon areas in WGS84, with the
//! area fields of [`RawArea`] as feature properties, projected to local metres.
//!
//! The JSON and geometry helpers here are shared with the IMDF loader, whose files are GeoJSON
//! FeatureCollections too.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use miette::NamedSource;
use serde::Deserialize;
use serde_json::{Map as JsonMap, Value};

use super::error::MapError;
use super::project::{check_lon_lat, clean_ring, ring_area, Projector};
use super::raw::{Pt, RawArea, RawMap};

/// One polygon as read, in `(lon, lat)` degrees: the outer ring first, then its holes.
pub(crate) type LonLatPolygon = Vec<Vec<(f64, f64)>>;

/// Loads a GeoJSON map file.
pub fn load_geojson(path: &Path) -> Result<RawMap, MapError> {
    load_geojson_with_warnings(path).map(|(map, _)| map)
}

/// Loads a GeoJSON map file, also returning what was skipped (non-polygon features...).
pub fn load_geojson_with_warnings(path: &Path) -> Result<(RawMap, Vec<String>), MapError> {
    let text = read_text(path)?;
    parse(&text, &path.display().to_string(), &file_stem(path))
}

/// Parses GeoJSON text; `name` is used in messages and as the map name when the file has none.
pub fn parse_geojson(text: &str, name: &str) -> Result<RawMap, MapError> {
    parse(text, name, name).map(|(map, _)| map)
}

/// [`parse_geojson`], also returning the warnings.
pub fn parse_geojson_with_warnings(
    text: &str,
    name: &str,
) -> Result<(RawMap, Vec<String>), MapError> {
    parse(text, name, name)
}

/// A polygon feature read in pass one, before the projection origin is known.
struct Pending {
    area: RawArea,
    what: String,
    polygons: Vec<LonLatPolygon>,
    doors: Vec<String>,
}

/// What pass one read: the polygon features, and what the doors of pass two are checked against.
#[derive(Default)]
struct Features {
    pending: Vec<Pending>,
    /// Area id -> the index of the feature that has it.
    first_index: HashMap<String, usize>,
    /// Skipped features by id, with why: a door to one of them is dropped with that reason,
    /// not reported as a door to an area that does not exist.
    skipped: HashMap<String, String>,
}

fn parse(text: &str, path: &str, fallback_name: &str) -> Result<(RawMap, Vec<String>), MapError> {
    let doc = parse_json(text, path)?;
    let features = feature_list(&doc, path)?;
    let mut warnings = Vec::new();
    let read = read_features(features, &mut warnings)?;
    let projector = Projector::from_points(
        read.pending
            .iter()
            .flat_map(|p| p.polygons.iter().flatten().flatten().copied()),
    )?;
    let (areas, doors) = place_areas(read, &projector, &mut warnings)?;
    let top = |key: &str| {
        doc.get(key)
            .or_else(|| doc.get("properties").and_then(|p| p.get(key)))
            .and_then(Value::as_str)
            .map(str::to_string)
    };
    let map = RawMap {
        robot_frame: robot_frame(&doc)?,
        name: top("name").unwrap_or_else(|| fallback_name.to_string()),
        north: 90.0,
        georef: Some(projector.origin()),
        start: top("start"),
        areas,
        doors,
    };
    Ok((map, warnings))
}

/// Pass one: the polygon features with their properties; features without a polygon are
/// skipped with a warning.
fn read_features(features: &[Value], warnings: &mut Vec<String>) -> Result<Features, MapError> {
    let mut read = Features::default();
    let id_of = |feature: &Value| {
        feature
            .get("properties")
            .and_then(|p| p.get("id"))
            .and_then(scalar_text)
            .or_else(|| feature.get("id").and_then(scalar_text))
    };
    for (index, feature) in features.iter().enumerate() {
        let what = format!("feature {index}");
        let Some(geometry) = read_geometry(feature, &what)? else {
            let why = "it has no geometry".to_string();
            warnings.push(format!("{what}: skipped, {why}"));
            if let Some(id) = id_of(feature) {
                read.skipped
                    .entry(id)
                    .or_insert(format!("{what} was skipped: {why}"));
            }
            continue;
        };
        let Some(polygons) = polygons_of(&geometry, &what)? else {
            let why = format!(
                "a {} geometry; only Polygon and MultiPolygon features become areas",
                geometry.type_name()
            );
            warnings.push(format!("{what}: skipped {why}"));
            if let Some(id) = id_of(feature) {
                read.skipped
                    .entry(id)
                    .or_insert(format!("{what} was skipped: it has {why}"));
            }
            continue;
        };
        let (area, what, doors) = read_area(feature, index, &mut read.first_index)?;
        read.pending.push(Pending {
            area,
            what,
            polygons,
            doors,
        });
    }
    Ok(read)
}

/// The area fields of feature `index` (its id recorded in `first_index`, which refuses a
/// repeated one), its name in messages, and the ids its `doors` list.
fn read_area(
    feature: &Value,
    index: usize,
    first_index: &mut HashMap<String, usize>,
) -> Result<(RawArea, String, Vec<String>), MapError> {
    let what = format!("feature {index}");
    let empty = JsonMap::new();
    let props = match feature.get("properties") {
        None | Some(Value::Null) => &empty,
        Some(Value::Object(map)) => map,
        Some(other) => {
            let found = found(other);
            let help = "write `\"properties\": {\"id\": ..., \"category\": ...}`";
            let message = format!("{what}: `properties` must be an object, found {found}");
            return Err(MapError::invalid(message, Some(help.into())));
        }
    };
    let id = match prop_string(props, "id", &what)? {
        Some(id) => id,
        None => feature.get("id").and_then(scalar_text).ok_or_else(|| {
            MapError::invalid(
                format!("{what} has no `id` property"),
                Some("give every area a unique `properties.id`, e.g. its room number".into()),
            )
        })?,
    };
    let what = format!("feature {index} (`{id}`)");
    if let Some(previous) = first_index.insert(id.clone(), index) {
        return Err(MapError::invalid(
            format!("{what} reuses the id of feature {previous}"),
            Some("area ids must be unique: rename one of the two".into()),
        ));
    }
    let category = prop_string(props, "category", &what)?.ok_or_else(|| {
        MapError::invalid(
            format!("{what} has no `category` property"),
            Some("set `properties.category`: room, area, corridor, exit, stairs...".into()),
        )
    })?;
    let mut area = RawArea::new(id, category, Vec::new());
    area.subcategory = prop_string(props, "subcategory", &what)?;
    area.name = prop_string(props, "name", &what)?;
    area.aliases = prop_list(props, "aliases", &what)?;
    area.level = prop_string(props, "level", &what)?;
    let doors = prop_list(props, "doors", &what)?;
    Ok((area, what, doors))
}

/// A door: the ids of the two areas it joins.
type Door = (String, String);

/// Pass two: each area's shape in map metres, and the doors its feature lists, each once.
fn place_areas(
    read: Features,
    projector: &Projector,
    warnings: &mut Vec<String>,
) -> Result<(Vec<RawArea>, Vec<Door>), MapError> {
    let Features {
        pending,
        first_index,
        skipped,
    } = read;
    let mut doors = Vec::new();
    let mut seen_doors = HashSet::new();
    let mut areas = Vec::with_capacity(pending.len());
    for p in pending {
        let shape = build_shape(&p.polygons, projector, &p.what)?;
        if shape.dropped_holes > 0 {
            warnings.push(format!(
                "{}: dropped {} hole(s) of secondary MultiPolygon parts",
                p.what, shape.dropped_holes
            ));
        }
        for other in p.doors {
            if let (false, Some(why)) = (first_index.contains_key(&other), skipped.get(&other)) {
                warnings.push(format!("{}: door to `{other}` dropped; {why}", p.what));
                continue;
            }
            if !first_index.contains_key(&other) {
                return Err(MapError::invalid(
                    format!("{}: door to unknown area `{other}`", p.what),
                    Some(
                        did_you_mean(&other, first_index.keys().map(String::as_str))
                            .unwrap_or_else(|| "use the id of another area in this file".into()),
                    ),
                ));
            }
            if other == p.area.id {
                return Err(MapError::invalid(
                    format!("{}: door from the area to itself", p.what),
                    Some("list in `doors` the ids of the neighbouring areas".into()),
                ));
            }
            let key = unordered(&p.area.id, &other);
            if seen_doors.insert(key) {
                doors.push((p.area.id.clone(), other));
            }
        }
        let mut area = p.area;
        area.polygon = shape.polygon;
        area.holes = shape.holes;
        area.parts = shape.parts;
        areas.push(area);
    }
    Ok((areas, doors))
}

/// The collection's `robot_frame`: a foreign member of the FeatureCollection (RFC 7946 sec.
/// 6.1), like `name` and `start`, or one of its `properties`.
fn robot_frame(doc: &Value) -> Result<Option<crate::map::frame::Transform>, MapError> {
    let Some(v) = doc
        .get("robot_frame")
        .or_else(|| doc.get("properties").and_then(|p| p.get("robot_frame")))
    else {
        return Ok(None);
    };
    serde_json::from_value::<crate::map::frame::Transform>(v.clone())
        .map(Some)
        .map_err(|e| {
            MapError::invalid(
                format!("`robot_frame`: {e}"),
                Some(
                    "give {\"translation\": [TX, TY], \"rotation_deg\": R, \"scale\": S} \
                     (map metres to the robot's map frame)"
                        .into(),
                ),
            )
        })
}

/// Reads a text file, mapping failures to [`MapError::Io`].
pub(crate) fn read_text(path: &Path) -> Result<String, MapError> {
    crate::limits::read_regular_text(path, crate::limits::HARD_MAX_READ_BYTES).map_err(|source| {
        MapError::Io {
            path: path.display().to_string(),
            source,
        }
    })
}

/// The file name without extension, the map name of last resort.
pub(crate) fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}

/// Parses JSON; a syntax error becomes a [`MapError::Syntax`] pointing at the offending byte.
pub(crate) fn parse_json(text: &str, path: &str) -> Result<Value, MapError> {
    serde_json::from_str(text).map_err(|e| MapError::Syntax {
        path: path.to_string(),
        format: "GeoJSON",
        message: e.to_string(),
        src: NamedSource::new(path, text.to_string()),
        span: line_col_offset(text, e.line(), e.column(), false).map(|at| (at, 0).into()),
        help: Some("fix the JSON syntax at the marked position".into()),
    })
}

/// Byte offset of a 1-based line and column; serde_json counts columns in bytes (`chars` false),
/// ron and roxmltree in characters.
pub(crate) fn line_col_offset(text: &str, line: usize, col: usize, chars: bool) -> Option<usize> {
    let lines = text.split_inclusive('\n').take(line.checked_sub(1)?);
    let start: usize = lines.map(str::len).sum();
    let rest = text.get(start..)?;
    let skip = col.saturating_sub(1);
    let mut at = match chars {
        true => rest.char_indices().nth(skip).map_or(rest.len(), |(i, _)| i),
        false => skip.min(rest.len()),
    };
    while !rest.is_char_boundary(at) {
        at -= 1;
    }
    Some(start + at)
}

/// The features of a FeatureCollection (a lone Feature counts as a collection of one).
pub(crate) fn feature_list<'a>(doc: &'a Value, path: &str) -> Result<&'a [Value], MapError> {
    match (doc.get("type").and_then(Value::as_str), doc.get("features")) {
        (Some("FeatureCollection"), Some(Value::Array(list))) => Ok(list),
        (Some("Feature"), _) => Ok(std::slice::from_ref(doc)),
        (Some("FeatureCollection"), other) => Err(MapError::invalid(
            format!(
                "`{path}`: the `features` of a FeatureCollection must be a list, found {}",
                other.map_or("nothing".to_string(), found)
            ),
            Some("write `\"features\": [{\"type\": \"Feature\", ...}, ...]`".into()),
        )),
        (ty, _) => Err(MapError::invalid(
            format!(
                "`{path}` is not a GeoJSON FeatureCollection (its `type` is {})",
                ty.map_or("missing".to_string(), |t| format!("`{t}`"))
            ),
            Some("write `{\"type\": \"FeatureCollection\", \"features\": [...]}`".into()),
        )),
    }
}

/// The feature's geometry, or `None` when it is null or absent.
pub(crate) fn read_geometry(
    feature: &Value,
    what: &str,
) -> Result<Option<geojson::GeometryValue>, MapError> {
    match feature.get("geometry") {
        None | Some(Value::Null) => Ok(None),
        Some(g) => geojson::Geometry::deserialize(g)
            .map(|g| Some(g.value))
            .map_err(|e| {
                MapError::invalid(
                    format!("{what} has an invalid geometry: {e}"),
                    Some("see RFC 7946 section 3.1 for the shape of each geometry type".into()),
                )
            }),
    }
}

/// The polygons of a Polygon or MultiPolygon, checked as WGS84; `None` for other types.
pub(crate) fn polygons_of(
    geometry: &geojson::GeometryValue,
    what: &str,
) -> Result<Option<Vec<LonLatPolygon>>, MapError> {
    use geojson::GeometryValue as G;
    let polygons: Vec<&Vec<Vec<geojson::Position>>> = match geometry {
        G::Polygon { coordinates } => vec![coordinates],
        G::MultiPolygon { coordinates } => coordinates.iter().collect(),
        _ => return Ok(None),
    };
    let read = |rings: &Vec<Vec<geojson::Position>>| {
        rings
            .iter()
            .map(|r| positions(r, what))
            .collect::<Result<LonLatPolygon, _>>()
    };
    polygons
        .into_iter()
        .map(read)
        .collect::<Result<_, _>>()
        .map(Some)
}

/// Positions as checked `(lon, lat)` pairs; altitudes are ignored.
pub(crate) fn positions(
    list: &[geojson::Position],
    what: &str,
) -> Result<Vec<(f64, f64)>, MapError> {
    list.iter()
        .map(|p| match p.as_slice() {
            [lon, lat, ..] => check_lon_lat(*lon, *lat, what).map(|()| (*lon, *lat)),
            _ => Err(MapError::invalid(
                format!("{what} has a position with fewer than 2 numbers"),
                Some("positions are [longitude, latitude]".into()),
            )),
        })
        .collect()
}

/// An area's projected geometry.
pub(crate) struct Shape {
    pub polygon: Vec<Pt>,
    pub holes: Vec<Vec<Pt>>,
    pub parts: Vec<Vec<Pt>>,
    /// Holes of secondary parts, which [`RawArea`] cannot represent.
    pub dropped_holes: usize,
}

/// Projects polygons; the largest becomes the area's polygon (with its holes), the rest `parts`.
pub(crate) fn build_shape(
    polygons: &[LonLatPolygon],
    projector: &Projector,
    what: &str,
) -> Result<Shape, MapError> {
    let mut projected = Vec::with_capacity(polygons.len());
    for (p, rings) in polygons.iter().enumerate() {
        if rings.is_empty() {
            continue;
        }
        let mut out = Vec::with_capacity(rings.len());
        for (r, ring) in rings.iter().enumerate() {
            let ring = clean_ring(ring.iter().map(|&(lon, lat)| projector.project(lon, lat)));
            if ring.len() < 3 {
                return Err(MapError::invalid(
                    format!(
                        "{what}: ring {r} of polygon {p} has only {} distinct corner(s)",
                        ring.len()
                    ),
                    Some("a polygon ring needs at least 3 distinct corners".into()),
                ));
            }
            out.push(ring);
        }
        projected.push(out);
    }
    let largest = projected
        .iter()
        .enumerate()
        .map(|(i, rings)| (i, rings.first().map_or(0.0, |r| ring_area(r).abs())))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
        .ok_or_else(|| {
            MapError::invalid(
                format!("{what} has an empty geometry"),
                Some("give the feature at least one polygon ring".into()),
            )
        })?;
    let mut main = projected.remove(largest).into_iter();
    let polygon = main.next().unwrap_or_default();
    let holes: Vec<_> = main.collect();
    let dropped_holes = projected.iter().map(|rings| rings.len() - 1).sum();
    let parts = projected
        .into_iter()
        .filter_map(|rings| rings.into_iter().next())
        .collect();
    Ok(Shape {
        polygon,
        holes,
        parts,
        dropped_holes,
    })
}

/// A string or number as text (ids and levels are often numbers in the wild).
pub(crate) fn scalar_text(value: &Value) -> Option<String> {
    match value {
        Value::String(s) if !s.trim().is_empty() => Some(s.trim().to_string()),
        Value::Number(n) => Some(match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.to_string(),
            (None, Some(f)) if f.fract() == 0.0 && f.abs() < 1e15 => format!("{}", f as i64),
            _ => n.to_string(),
        }),
        _ => None,
    }
}

/// Describes a JSON value for an error message.
pub(crate) fn found(value: &Value) -> String {
    match value {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("`{b}`"),
        Value::Number(n) => format!("the number `{n}`"),
        Value::String(s) => format!("the string `{s}`"),
        Value::Array(_) => "a list".into(),
        Value::Object(_) => "an object".into(),
    }
}

fn prop_string(
    props: &JsonMap<String, Value>,
    key: &str,
    what: &str,
) -> Result<Option<String>, MapError> {
    match props.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) if s.trim().is_empty() => Ok(None),
        Some(v) => scalar_text(v).map(Some).ok_or_else(|| {
            MapError::invalid(
                format!(
                    "{what}: property `{key}` must be a string, found {}",
                    found(v)
                ),
                Some(format!("write `\"{key}\": \"...\"`")),
            )
        }),
    }
}

fn prop_list(
    props: &JsonMap<String, Value>,
    key: &str,
    what: &str,
) -> Result<Vec<String>, MapError> {
    let bad = |v: &Value| {
        MapError::invalid(
            format!(
                "{what}: property `{key}` must be a list of strings, found {}",
                found(v)
            ),
            Some(format!("write `\"{key}\": [\"...\", \"...\"]`")),
        )
    };
    match props.get(key) {
        None | Some(Value::Null) => Ok(Vec::new()),
        Some(Value::Array(items)) => items
            .iter()
            .filter(|v| !v.is_null())
            .map(|v| scalar_text(v).ok_or_else(|| bad(v)))
            .collect(),
        Some(v) => scalar_text(v).map(|s| vec![s]).ok_or_else(|| bad(v)),
    }
}

/// A door key that ignores the order of its two ends.
pub(crate) fn unordered(a: &str, b: &str) -> (String, String) {
    if a <= b {
        (a.to_string(), b.to_string())
    } else {
        (b.to_string(), a.to_string())
    }
}

/// "did you mean `x`?" for the known names closest to `wanted`, if any is close.
pub(crate) fn did_you_mean<'a>(
    wanted: &str,
    known: impl Iterator<Item = &'a str>,
) -> Option<String> {
    let wanted_lower = wanted.to_lowercase();
    let mut scored: Vec<(usize, &str)> = known
        .map(|k| (strsim::levenshtein(&wanted_lower, &k.to_lowercase()), k))
        .collect();
    scored.sort();
    let best = scored.first()?.0;
    if best > 2.max(wanted.chars().count() / 3) {
        return None;
    }
    let close: Vec<String> = scored
        .iter()
        .take_while(|(d, _)| *d == best)
        .take(3)
        .map(|(_, k)| format!("`{k}`"))
        .collect();
    Some(format!("did you mean {}?", close.join(" or ")))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPINE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../maps/spine.geojson");
    const FIXTURE: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/multipolygon.geojson"
    );

    fn extent(ring: &[Pt]) -> (f64, f64) {
        let (xs, ys): (Vec<f64>, Vec<f64>) = ring.iter().copied().unzip();
        let span = |v: &[f64]| {
            v.iter().copied().fold(f64::MIN, f64::max) - v.iter().copied().fold(f64::MAX, f64::min)
        };
        (span(&xs), span(&ys))
    }

    #[test]
    fn loads_the_spine_benchmark() {
        let (map, warnings) = load_geojson_with_warnings(Path::new(SPINE)).expect("spine loads");
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(map.name, "spine");
        assert_eq!(map.areas.len(), 33);
        let ids: Vec<&str> = map.areas.iter().map(|a| a.id.as_str()).collect();
        assert!(ids.contains(&"201") && ids.contains(&"X1"));
        let h1 = map.areas.iter().find(|a| a.id == "H1").expect("H1");
        assert_eq!(h1.category, "corridor");
        assert_eq!(h1.polygon.len(), 4, "closing point dropped");
        let (w, h) = extent(&h1.polygon);
        let plausible = (60.0..90.0).contains(&w) && (2.0..6.0).contains(&h);
        assert!(plausible, "H1 is {w} x {h} m");
        let to_h1 = map.doors.iter().filter(|(a, b)| a == "H1" || b == "H1");
        let to_h1 = to_h1.count();
        assert!(to_h1 >= 25, "{to_h1} doors to H1");
        assert!(map.doors.contains(&("X1".into(), "LB".into())));
    }

    #[test]
    fn multipolygon_holes_and_skipped_points() {
        let (map, warnings) =
            load_geojson_with_warnings(Path::new(FIXTURE)).expect("fixture loads");
        assert_eq!(map.name, "multipolygon fixture");
        assert_eq!(map.start.as_deref(), Some("hall"));
        assert_eq!(map.areas.len(), 3);
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(warnings[0].contains("Point"));

        let hall = &map.areas[0];
        assert_eq!((hall.polygon.len(), hall.holes.len()), (4, 1));
        assert_eq!(hall.level.as_deref(), Some("1"));
        let (w, _) = extent(&hall.polygon);
        assert!((w - 20.0).abs() < 0.5, "hall is ~20 m wide, got {w}");

        let wing = &map.areas[1];
        assert_eq!(wing.id, "102", "numeric id becomes text");
        assert_eq!(wing.aliases, vec!["annex", "side wing"]);
        assert_eq!(wing.parts.len(), 1, "smaller part goes to parts");
        assert!(ring_area(&wing.polygon).abs() > ring_area(&wing.parts[0]).abs());
        // The two listings of hall<->102 and hall<->kiosk collapse to one door each.
        assert_eq!(map.doors.len(), 2, "{:?}", map.doors);
    }

    /// The error text (message and help) of a one-feature collection.
    fn err_text(properties: &str, geometry: &str) -> String {
        let text = format!(
            r#"{{"type":"FeatureCollection","features":[{{"type":"Feature","properties":{properties},"geometry":{geometry}}}]}}"#
        );
        let e = parse_geojson(&text, "t.geojson").expect_err("must fail");
        let help = miette::Diagnostic::help(&e).map(|h| h.to_string());
        format!("{e} | {}", help.unwrap_or_default())
    }

    const SQUARE: &str =
        r#"{"type":"Polygon","coordinates":[[[0,0],[0.0001,0],[0.0001,0.0001],[0,0]]]}"#;

    #[test]
    fn missing_id_or_category_names_the_feature() {
        let text = err_text(r#"{"category":"room"}"#, SQUARE);
        let named = text.contains("feature 0") && text.contains("`id`");
        assert!(named && text.contains("unique"), "{text}");
        let text = err_text(r#"{"id":7}"#, SQUARE);
        let named = text.contains("feature 0 (`7`)");
        assert!(named && text.contains("`category`"), "{text}");
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let room = r#"{"id":"a","category":"room"}"#;
        let door = err_text(r#"{"id":"a","category":"room","doors":["b"]}"#, SQUARE);
        assert!(door.contains("unknown area `b`"), "{door}");
        // A door to a feature that was skipped says so, and why, instead.
        let text = format!(
            r#"{{"type":"FeatureCollection","features":[
                {{"type":"Feature","properties":{{"id":"a","category":"room","doors":["b"]}},"geometry":{SQUARE}}},
                {{"type":"Feature","properties":{{"id":"b","category":"room"}},"geometry":null}}]}}"#
        );
        let (map, warnings) = parse_geojson_with_warnings(&text, "t").expect("loads without b");
        assert!(map.doors.is_empty());
        assert!(
            warnings.iter().any(|w| w.contains("door to `b` dropped")
                && w.contains("feature 1 was skipped: it has no geometry")),
            "{warnings:?}"
        );
        let name = err_text(r#"{"id":"a","category":"room","name":[1]}"#, SQUARE);
        assert!(name.contains("`name` must be a string"), "{name}");
        let far = r#"{"type":"Polygon","coordinates":[[[0,0],[500,0],[500,500]]]}"#;
        assert!(err_text(room, far).contains("`[500, 0]`"));
        let thin = r#"{"type":"Polygon","coordinates":[[[0,0],[1,1],[0,0]]]}"#;
        assert!(err_text(room, thin).contains("distinct corner"));
        let wrong = r#"{"type":"Polygon","coordinates":5}"#;
        assert!(err_text(room, wrong).contains("invalid geometry"));
        let topology = parse_geojson(r#"{"type":"Topology"}"#, "t").expect_err("not GeoJSON");
        assert!(topology
            .to_string()
            .contains("not a GeoJSON FeatureCollection"));
    }

    #[test]
    fn syntax_errors_point_at_the_byte() {
        let text = "{\n  \"type\": \"FeatureCollection\",\n  \"features\": [,]\n}";
        match parse_geojson(text, "bad.geojson") {
            Err(MapError::Syntax {
                span: Some(span),
                message,
                ..
            }) => {
                assert_eq!(&text[span.offset()..span.offset() + 1], ",", "{message}");
            }
            other => panic!("expected a syntax error, got {other:?}"),
        }
        assert_eq!(
            line_col_offset("é\nxé!", 2, 3, true),
            Some(6),
            "ron counts characters"
        );
        assert_eq!(
            line_col_offset("é\nxé!", 2, 4, false),
            Some(6),
            "serde_json counts bytes"
        );
    }
}
