//! Apple IMDF (Indoor Mapping Data Format) archives: a folder of GeoJSON files (unit, level,
//! building, optionally opening and venue) turned into one [`RawMap`] of units.
//!
//! Units keep their IMDF feature ids; their localized names and `alt_name`s (room numbers)
//! become `name` and `aliases`, and IMDF categories are mapped through the RON table
//! `rules/imdf.ron`. Openings become doors between the two units they separate; occupants and
//! amenities name their units or become small areas in them (see [`super::imdf_places`]). All levels share
//! one projection origin, so a level loaded alone has the coordinates it has in a full load.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::Path;

use miette::{NamedSource, SourceSpan};
use serde::Deserialize;
use serde_json::Value;

use super::error::MapError;
use super::geojson::{self as gj, LonLatPolygon};
use super::project::{joined_by, Outline, Projector};
use super::raw::{Pt, RawArea, RawMap};

/// How far (m) either side of an opening we look for the units it joins; also the largest gap
/// between an opening and a unit boundary that still counts as touching.
const DOOR_TOLERANCE_M: f64 = 0.3;

const BUILTIN_TABLE: &str = include_str!("../../../rules/imdf.ron");

/// What to load from an IMDF folder.
#[derive(Debug, Clone)]
pub struct ImdfOptions {
    /// One level, as `"BUILDING NAME:LEVEL SHORT NAME"` (or a bare short name when only one
    /// building has it); `None` loads every level of the venue.
    pub level: Option<String>,
    /// Preferred language of names (IMDF labels are `{"en": ..., "ru": ...}` objects).
    pub language: String,
    pub categories: ImdfCategories,
}

impl Default for ImdfOptions {
    fn default() -> Self {
        let categories = ImdfCategories::default();
        ImdfOptions {
            level: None,
            language: "en".into(),
            categories,
        }
    }
}

/// The IMDF category table (`rules/imdf.ron`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImdfCategories {
    /// IMDF unit category -> our area kinds.
    pub units: BTreeMap<String, ImdfCategory>,
    /// IMDF amenity and occupant categories not in `units` (those fall back to `units`).
    #[serde(default)]
    pub amenities: BTreeMap<String, ImdfCategory>,
}

/// What one IMDF unit category becomes.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImdfCategory {
    pub category: String,
    #[serde(default)]
    pub subcategory: Option<String>,
    /// Words added to the aliases of every unit of this category.
    #[serde(default)]
    pub aliases: Vec<String>,
}

impl Default for ImdfCategories {
    fn default() -> Self {
        // The embedded table is part of the program, not user input; a test parses it.
        ImdfCategories::parse(BUILTIN_TABLE, "rules/imdf.ron")
            .expect("the built-in rules/imdf.ron parses (checked by a unit test)")
    }
}

impl ImdfCategories {
    /// Reads a category table from a RON file.
    pub fn from_path(path: &Path) -> Result<Self, MapError> {
        ImdfCategories::parse(&gj::read_text(path)?, &path.display().to_string())
    }

    /// Parses a category table; `path` is used in messages.
    pub fn parse(text: &str, path: &str) -> Result<Self, MapError> {
        let help = "entries look like `\"walkway\": (category: \"corridor\", aliases: [])`";
        parse_table(text, path, "RON (IMDF category table)", help)
    }

    /// The entry for an IMDF category, falling back to its dotted parents.
    pub fn lookup(&self, imdf: &str) -> Option<&ImdfCategory> {
        dotted(&self.units, imdf)
    }

    /// The entry for an amenity or occupant category: `amenities`, else `units`.
    pub fn lookup_amenity(&self, imdf: &str) -> Option<&ImdfCategory> {
        dotted(&self.amenities, imdf).or_else(|| self.lookup(imdf))
    }
}

/// Parses a RON kind table (IMDF categories, OSM tags) with an error that points into it.
pub(crate) fn parse_table<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &str,
    format: &'static str,
    help: &str,
) -> Result<T, MapError> {
    ron::from_str(text).map_err(|e| MapError::Syntax {
        path: path.to_string(),
        format,
        message: e.code.to_string(),
        src: NamedSource::new(path, text.to_string()),
        span: gj::line_col_offset(text, e.span.start.line, e.span.start.col, true)
            .map(|at| SourceSpan::from((at, 0))),
        help: Some(help.to_string()),
    })
}

fn dotted<'a>(table: &'a BTreeMap<String, ImdfCategory>, imdf: &str) -> Option<&'a ImdfCategory> {
    let mut key = imdf;
    loop {
        if let Some(entry) = table.get(key) {
            return Some(entry);
        }
        key = key.rsplit_once('.')?.0;
    }
}

/// Loads an IMDF folder.
pub fn load_imdf(dir: &Path, opts: &ImdfOptions) -> Result<RawMap, MapError> {
    load_imdf_with_warnings(dir, opts).map(|(map, _)| map)
}

struct Level {
    id: String,
    /// `BUILDING:SHORT_NAME`, the area level label.
    label: String,
    /// Lowercase spellings that select this level with the building named, and without.
    full_keys: Vec<String>,
    bare_keys: Vec<String>,
}

struct Unit {
    id: String,
    level: usize,
    polygons: Vec<LonLatPolygon>,
    props: Value,
}

/// Loads an IMDF folder, also returning warnings (unknown categories, skipped openings...).
pub fn load_imdf_with_warnings(
    dir: &Path,
    opts: &ImdfOptions,
) -> Result<(RawMap, Vec<String>), MapError> {
    let lang = opts.language.as_str();
    let mut warnings = Vec::new();
    let levels = read_levels(dir, lang)?;
    let level_ids = levels.iter().map(|l| l.id.as_str());
    let level_index: HashMap<&str, usize> = level_ids.zip(0..).collect();
    let selected = select_level(&levels, opts.level.as_deref(), dir)?;
    let units = read_units(dir, &level_index, &mut warnings)?;
    // The origin depends on every unit, not just the selected level, so levels stack alike.
    let all_points = units.iter().flat_map(|u| &u.polygons);
    let all_points = all_points.flatten().flatten();
    let projector = Projector::from_points(all_points.copied())?;

    let mut areas = Vec::new();
    let mut unknown: BTreeMap<String, usize> = BTreeMap::new();
    for unit in units.iter().filter(|u| selected.contains(&u.level)) {
        let shape = gj::build_shape(&unit.polygons, &projector, &format!("unit `{}`", unit.id))?;
        let imdf_category = unit.props.get("category").and_then(Value::as_str);
        let imdf_category = imdf_category.unwrap_or("unspecified");
        let mut area = RawArea::new(unit.id.clone(), imdf_category, shape.polygon);
        let mut aliases = Vec::new();
        for alt in localized(unit.props.get("alt_name"), lang) {
            aliases.extend(latin_room_number(&alt));
            aliases.push(alt);
        }
        match opts.categories.lookup(imdf_category) {
            Some(c) => {
                area.category = c.category.clone();
                area.subcategory = c.subcategory.clone();
                aliases.extend(c.aliases.iter().cloned());
            }
            None => *unknown.entry(imdf_category.to_string()).or_default() += 1,
        }
        area.name = localized(unit.props.get("name"), lang).into_iter().next();
        area.aliases = dedup_labels(aliases, area.name.as_deref());
        area.level = Some(levels[unit.level].label.clone());
        (area.holes, area.parts) = (shape.holes, shape.parts);
        areas.push((unit.level, area));
    }
    for (category, n) in unknown {
        warnings.push(format!(
            "unknown IMDF category `{category}` ({n} unit(s)) kept as is; add it to the IMDF category table"
        ));
    }

    let mut doors = match read_collection(dir, "opening", false)? {
        Some(doc) => {
            let openings = features(&doc, dir, "opening")?;
            let level_of = |f: &Value| {
                let level_id = f.pointer("/properties/level_id").and_then(Value::as_str)?;
                let level = level_index.get(level_id).copied();
                level.filter(|l| selected.contains(l))
            };
            doors_from_openings(openings, &areas, level_of, &projector, &mut warnings)?
        }
        None => Vec::new(),
    };
    let places = super::imdf_places::Places {
        dir,
        table: &opts.categories,
        lang,
        projector: &projector,
    };
    places.add(&mut areas, &mut doors, &mut warnings)?;
    let venue = read_collection(dir, "venue", false)?.unwrap_or_default();
    let venue = localized(venue.pointer("/features/0/properties/name"), lang);
    let venue = venue.into_iter().next();
    let venue = venue.unwrap_or_else(|| gj::file_stem(dir));
    let name = match (opts.level.as_ref(), selected.first()) {
        (Some(_), Some(&l)) => format!("{venue} ({})", levels[l].label),
        _ => venue,
    };
    let areas = areas.into_iter().map(|(_, a)| a).collect();
    let map = RawMap {
        robot_frame: None,
        name,
        north: 90.0,
        georef: Some(projector.origin()),
        start: None,
        areas,
        doors,
    };
    Ok((map, warnings))
}

/// Reads `<dir>/<name>.geojson`; a missing optional file is `None`.
pub(super) fn read_collection(
    dir: &Path,
    name: &str,
    required: bool,
) -> Result<Option<Value>, MapError> {
    let path = dir.join(format!("{name}.geojson"));
    if !path.is_file() {
        if !required {
            return Ok(None);
        }
        return Err(MapError::invalid(
            format!("IMDF folder `{}` has no `{name}.geojson`", dir.display()),
            Some("point --map at the folder holding unit.geojson, level.geojson...".into()),
        ));
    }
    gj::parse_json(&gj::read_text(&path)?, &path.display().to_string()).map(Some)
}

pub(super) fn features<'a>(
    doc: &'a Value,
    dir: &Path,
    name: &str,
) -> Result<&'a [Value], MapError> {
    let path = dir.join(format!("{name}.geojson"));
    gj::feature_list(doc, &path.display().to_string())
}

pub(super) fn id_of(feature: &Value) -> Option<String> {
    feature.get("id").and_then(gj::scalar_text)
}

/// Levels sorted by building then ordinal, labelled with their building's name.
fn read_levels(dir: &Path, lang: &str) -> Result<Vec<Level>, MapError> {
    let mut buildings: HashMap<String, Vec<String>> = HashMap::new();
    if let Some(doc) = read_collection(dir, "building", false)? {
        for f in features(&doc, dir, "building")? {
            let names = localized(f.pointer("/properties/name"), lang);
            buildings.extend(id_of(f).map(|id| (id, names)));
        }
    }
    let doc = read_collection(dir, "level", true)?.unwrap_or_default();
    let mut levels = Vec::new();
    for f in features(&doc, dir, "level")? {
        let (Some(id), Some(props)) = (id_of(f), f.get("properties")) else {
            continue;
        };
        let shorts = localized(props.get("short_name"), lang);
        let names = localized(props.get("name"), lang);
        let ordinal = props.get("ordinal").and_then(Value::as_f64).unwrap_or(0.0);
        let building = props.pointer("/building_ids/0").and_then(Value::as_str);
        // An unnamed building is still told apart from the others by its id.
        let building_names = match building.map(|b| (b, buildings.get(b))) {
            Some((_, Some(n))) if !n.is_empty() => n.clone(),
            Some((b, _)) => vec![b.to_string()],
            None => Vec::new(),
        };
        let short = shorts.first().or(names.first()).cloned();
        let short = short.unwrap_or_else(|| ordinal.to_string());
        let label = match building_names.first() {
            Some(b) => format!("{b}:{short}"),
            None => short,
        };
        let keys = shorts.iter().chain(&names).chain([&id]);
        let bare_keys: Vec<String> = keys.map(|s| s.to_lowercase()).collect();
        let full_keys = building_names.iter().flat_map(|b| {
            let b = b.to_lowercase();
            bare_keys.iter().map(move |s| format!("{b}:{s}"))
        });
        let full_keys = full_keys.collect();
        let sort_key = (building_names.first().cloned().unwrap_or_default(), ordinal);
        levels.push((
            sort_key,
            Level {
                id,
                label,
                full_keys,
                bare_keys,
            },
        ));
    }
    levels.sort_by(|(a, _), (b, _)| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    Ok(levels.into_iter().map(|(_, l)| l).collect())
}

/// The polygon units whose level is known, in file order.
fn read_units(
    dir: &Path,
    level_index: &HashMap<&str, usize>,
    warnings: &mut Vec<String>,
) -> Result<Vec<Unit>, MapError> {
    let doc = read_collection(dir, "unit", true)?.unwrap_or_default();
    let (mut units, mut unknown_level) = (Vec::new(), 0);
    let mut example: Option<String> = None;
    for (i, f) in features(&doc, dir, "unit")?.iter().enumerate() {
        let id = id_of(f).unwrap_or_else(|| format!("unit{i}"));
        let what = format!("unit {i} (`{id}`) of `unit.geojson`");
        let polygons = match gj::read_geometry(f, &what)? {
            Some(g) => gj::polygons_of(&g, &what)?,
            None => None,
        };
        let Some(polygons) = polygons else {
            warnings.push(format!("{what}: skipped, its geometry is not a polygon"));
            continue;
        };
        let level_id = f.pointer("/properties/level_id").and_then(Value::as_str);
        let Some(&level) = level_id.and_then(|l| level_index.get(l)) else {
            unknown_level += 1;
            example.get_or_insert_with(|| level_id.unwrap_or("").to_string());
            continue;
        };
        let props = f.get("properties").cloned().unwrap_or_default();
        units.push(Unit {
            id,
            level,
            polygons,
            props,
        });
    }
    if units.is_empty() && unknown_level > 0 {
        // Said here: otherwise the first complaint is that there are no coordinates to centre
        // the projection on, which points nowhere near the fault.
        let example = example.filter(|e| !e.is_empty()).map_or_else(
            || "they have none".to_string(),
            |e| format!("e.g. `{}`", crate::limits::clip(&e, 60)),
        );
        return Err(MapError::invalid(
            format!(
                "none of the {unknown_level} unit(s) of `unit.geojson` is on a level of `level.geojson` (their `level_id`: {example})"
            ),
            Some("give each unit the `id` of a feature of `level.geojson` as its `properties.level_id`".into()),
        ));
    }
    if unknown_level > 0 {
        warnings.push(format!(
            "{unknown_level} unit(s) skipped: their `level_id` is not in `level.geojson`"
        ));
    }
    Ok(units)
}

/// Localized labels, the preferred language first; placeholders such as "Lab -" lose the dash.
pub(super) fn localized(value: Option<&Value>, lang: &str) -> Vec<String> {
    let mut pairs: Vec<(bool, &str, &str)> = match value {
        Some(Value::String(s)) => vec![(true, "", s.as_str())],
        Some(Value::Object(map)) => map
            .iter()
            .filter_map(|(k, v)| {
                let preferred = k == lang || k.split(['-', '_']).next() == Some(lang);
                Some((preferred, k.as_str(), v.as_str()?))
            })
            .collect(),
        _ => Vec::new(),
    };
    pairs.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(b.1)));
    let dash_or_space = |c: char| c == '-' || c == '–' || c.is_whitespace();
    let labels = pairs
        .into_iter()
        .map(|(_, _, s)| s.trim().trim_end_matches(dash_or_space));
    let labels = labels.filter(|s| !s.is_empty()).map(str::to_string);
    dedup_labels(labels.collect(), None)
}

/// Drops repeats (ignoring case) and labels equal to `name`, keeping the first spelling.
pub(super) fn dedup_labels(labels: Vec<String>, name: Option<&str>) -> Vec<String> {
    let mut seen: HashSet<String> = name.map(str::to_lowercase).into_iter().collect();
    labels
        .into_iter()
        .filter(|l| seen.insert(l.to_lowercase()))
        .collect()
}

/// "100а" with a Cyrillic letter -> "100a": room numbers are typed in Latin letters.
fn latin_room_number(label: &str) -> Option<String> {
    const CYRILLIC: &str = "абвгдезиклмнопрстуф";
    const LATIN: &str = "abvgdeziklmnoprstuf";
    if !label.chars().any(|c| c.is_ascii_digit()) || label.chars().count() > 12 {
        return None;
    }
    let latin = |c: char| {
        let lower = c.to_lowercase().next().unwrap_or(c);
        let i = CYRILLIC.chars().position(|k| k == lower);
        i.and_then(|i| LATIN.chars().nth(i)).unwrap_or(c)
    };
    let out: String = label.chars().map(latin).collect();
    (out != label).then_some(out)
}

fn select_level(
    levels: &[Level],
    wanted: Option<&str>,
    dir: &Path,
) -> Result<Vec<usize>, MapError> {
    let Some(wanted) = wanted else {
        return Ok((0..levels.len()).collect());
    };
    // "Academic building №3 : 1" and "academic building №3:1" both select the level.
    let key = match wanted.rsplit_once(':') {
        Some((b, l)) => format!("{}:{}", b.trim(), l.trim()).to_lowercase(),
        None => wanted.trim().to_lowercase(),
    };
    let find = |keys: fn(&Level) -> &Vec<String>| -> Vec<usize> {
        (0..levels.len())
            .filter(|&i| keys(&levels[i]).contains(&key))
            .collect()
    };
    let mut hits = find(|l| &l.full_keys);
    if hits.is_empty() {
        hits = find(|l| &l.bare_keys);
    }
    let list = |ids: &mut dyn Iterator<Item = usize>| {
        ids.map(|i| format!("`{}`", levels[i].label))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let dir = dir.display();
    match hits.len() {
        1 => Ok(hits),
        0 => {
            let guess = gj::did_you_mean(wanted, levels.iter().map(|l| l.label.as_str()));
            let guess = guess.map_or(String::new(), |g| g + " ");
            Err(MapError::invalid(
                format!("unknown level `{wanted}` in IMDF folder `{dir}`"),
                Some(format!(
                    "{guess}available levels: {}",
                    list(&mut (0..levels.len()))
                )),
            ))
        }
        _ => Err(MapError::invalid(
            format!("level `{wanted}` is ambiguous in IMDF folder `{dir}`"),
            Some(format!(
                "name the building too, one of: {}",
                list(&mut hits.into_iter())
            )),
        )),
    }
}

/// Doors from `opening.geojson`: each opening joins the two units either side of it.
fn doors_from_openings(
    openings: &[Value],
    areas: &[(usize, RawArea)],
    level_of: impl Fn(&Value) -> Option<usize>,
    projector: &Projector,
    warnings: &mut Vec<String>,
) -> Result<Vec<(String, String)>, MapError> {
    // Per level: the ids of its units and their outlines, in the same order.
    let mut by_level: HashMap<usize, (Vec<&str>, Vec<Outline>)> = HashMap::new();
    for (level, a) in areas {
        let outers = [&a.polygon].into_iter().chain(&a.parts).cloned().collect();
        let (ids, outlines) = by_level.entry(*level).or_default();
        ids.push(&a.id);
        outlines.push(Outline::new(outers, a.holes.clone()));
    }
    let (mut doors, mut seen, mut skipped) = (Vec::new(), HashSet::new(), 0);
    for (i, f) in openings.iter().enumerate() {
        let Some((ids, outlines)) = level_of(f).and_then(|l| by_level.get(&l)) else {
            continue;
        };
        let what = format!("opening {i} of `opening.geojson`");
        // IMDF openings are LineStrings; their category ("automobile"...) is not trusted.
        let line = match gj::read_geometry(f, &what)? {
            Some(geojson::GeometryValue::LineString { coordinates }) => coordinates,
            Some(geojson::GeometryValue::MultiLineString { coordinates }) => coordinates.concat(),
            _ => Vec::new(),
        };
        let line = gj::positions(&line, &what)?.into_iter();
        let line: Vec<Pt> = line.map(|(x, y)| projector.project(x, y)).collect();
        match joined_by(&line, outlines, DOOR_TOLERANCE_M) {
            Some((a, b)) if seen.insert(gj::unordered(ids[a], ids[b])) => {
                doors.push((ids[a].to_string(), ids[b].to_string()));
            }
            Some(_) => {}
            None => skipped += 1,
        }
    }
    if skipped > 0 {
        warnings.push(format!(
            "{skipped} opening(s) do not join two units and were skipped"
        ));
    }
    Ok(doors)
}

#[cfg(test)]
mod tests {
    use super::*;

    const POLYMAP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../maps/polymap-imdf");

    fn load(level: Option<&str>) -> Result<(RawMap, Vec<String>), MapError> {
        let level = level.map(str::to_string);
        let opts = ImdfOptions {
            level,
            ..ImdfOptions::default()
        };
        load_imdf_with_warnings(Path::new(POLYMAP), &opts)
    }

    fn has(list: &[String], word: &str) -> bool {
        list.iter().any(|s| s == word)
    }

    #[test]
    fn builtin_table_parses_and_covers_the_real_categories() {
        let table = ImdfCategories::default();
        let units = std::fs::read_to_string(format!("{POLYMAP}/unit.geojson")).expect("data");
        let doc: Value = serde_json::from_str(&units).expect("json");
        for f in doc["features"].as_array().expect("features") {
            let c = f["properties"]["category"].as_str().expect("category");
            assert!(table.units.contains_key(c), "{c} missing");
        }
        let nested = table.lookup("restroom.unisex.wheelchair");
        assert_eq!(nested.map(|c| c.category.as_str()), Some("room"));
        assert!(table.lookup("spaceport").is_none());
        let bad = ImdfCategories::parse("(units: {\"a\": (category: \"room\", colour: 1)})", "t");
        assert!(matches!(bad, Err(MapError::Syntax { span: Some(_), .. })));
    }

    #[test]
    fn loads_every_level_of_both_buildings() {
        let (all, warnings) = load(None).expect("all levels load");
        assert_eq!(all.areas.len(), 443);
        assert!(warnings.is_empty(), "{warnings:?}");
        let mut per_level: BTreeMap<&str, usize> = BTreeMap::new();
        for level in all.areas.iter().map(|a| a.level.as_deref().unwrap_or("?")) {
            *per_level.entry(level).or_default() += 1;
        }
        let counts: Vec<usize> = per_level.values().copied().collect();
        assert_eq!(counts, [50, 40, 32, 21, 26, 118, 122, 34], "{per_level:?}");
        // A level loaded alone keeps the coordinates it has in the full load.
        let (one, _) = load(Some("Main academic building:2")).expect("one level");
        let same = all.areas.iter().find(|b| b.id == one.areas[0].id);
        assert_eq!(same.map(|b| &b.polygon), Some(&one.areas[0].polygon));
    }

    #[test]
    fn academic_building_3_level_1() {
        let (map, warnings) = load(Some("academic building №3 : 1")).expect("level loads");
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(map.areas.len(), 50);
        let label = Some("Academic building №3:1");
        assert!(map.areas.iter().all(|a| a.level.as_deref() == label));
        for number in ["101", "108", "100.1", "100a"] {
            let found = map.areas.iter().any(|a| has(&a.aliases, number));
            assert!(found, "no unit has alias {number}");
        }
        let coffee = Some("coffee shop");
        let cafe = map
            .areas
            .iter()
            .find(|a| a.subcategory.as_deref() == coffee);
        let cafe = cafe.expect("a coffee shop");
        assert!(cafe.name.as_deref().is_some_and(|n| n.contains("Leto")));
        assert!(has(&cafe.aliases, "Leto") && has(&cafe.aliases, "cafe"));
        let ladies = map.areas.iter().find(|a| has(&a.aliases, "ladies"));
        let ladies = ladies.and_then(|a| a.subcategory.as_deref());
        assert_eq!(ladies, Some("restroom"));
        assert_eq!(map.doors.len(), 51, "doors inferred from 54 openings");
        let ids: HashSet<&str> = map.areas.iter().map(|a| a.id.as_str()).collect();
        let known =
            |(a, b): &(String, String)| ids.contains(a.as_str()) && ids.contains(b.as_str());
        assert!(map.doors.iter().all(known));
    }

    #[test]
    fn unknown_or_ambiguous_levels_list_the_choices() {
        let e = load(Some("Academic building №3:9")).expect_err("no level 9");
        let help = miette::Diagnostic::help(&e).map(|h| h.to_string());
        let help = help.unwrap_or_default();
        assert!(e.to_string().contains("`Academic building №3:9`"), "{e}");
        assert!(help.contains("`Academic building №3:5`"), "{help}");
        assert!(help.contains("`Main academic building:1`"), "{help}");
        let e = load(Some("1")).expect_err("two buildings have a level 1");
        assert!(e.to_string().contains("ambiguous"), "{e}");
        assert!(load(Some("4")).is_ok(), "only building 3 has a level 4");
        assert!(
            load(Some("Учебный корпус №3:1")).is_ok(),
            "any language selects"
        );
        let e = load_imdf(Path::new("/nonexistent/imdf"), &ImdfOptions::default());
        assert!(e
            .expect_err("no folder")
            .to_string()
            .contains("level.geojson"));
    }

    #[test]
    fn labels_are_cleaned() {
        assert_eq!(latin_room_number("100а").as_deref(), Some("100a"));
        assert_eq!(latin_room_number("215Б").as_deref(), Some("215b"));
        assert_eq!(latin_room_number("101"), None);
        assert_eq!(latin_room_number("Лето"), None);
        let name = serde_json::json!({"ru": "Кабинет ", "en": "Lab -"});
        assert_eq!(localized(Some(&name), "en"), ["Lab", "Кабинет"]);
        assert_eq!(localized(Some(&name), "ru"), ["Кабинет", "Lab"]);
    }
}
