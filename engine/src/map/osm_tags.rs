//! What an OpenStreetMap element's tags say about the area it draws: its kind through the tag
//! table `rules/osm.ron` (users extend it without recompiling), its names in the preferred
//! language, and the levels it lies on (`level=0;1`, `-1-3`, `repeat_on`).

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use serde::Deserialize;

use super::error::MapError;
use super::geojson as gj;
use super::imdf::ImdfCategory;

const BUILTIN_TABLE: &str = include_str!("../../../rules/osm.ron");

pub(crate) type Tags = HashMap<String, String>;

/// The OSM tag table (`rules/osm.ron`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OsmTags {
    /// Keys read first to last; the first one with an entry gives the kind.
    pub order: Vec<String>,
    /// key -> value -> kind; the value `"*"` stands for any value not listed.
    pub tags: BTreeMap<String, BTreeMap<String, ImdfCategory>>,
    /// `key=yes` tags that add words to areas of the `qualified` subcategories.
    #[serde(default)]
    pub qualifiers: BTreeMap<String, Vec<String>>,
    #[serde(default)]
    pub qualified: Vec<String>,
}

impl Default for OsmTags {
    fn default() -> Self {
        // The embedded table is part of the program, not user input; a test parses it.
        OsmTags::parse(BUILTIN_TABLE, "rules/osm.ron")
            .expect("the built-in rules/osm.ron parses (checked by a unit test)")
    }
}

/// The kind and words one element's tags give it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Kind {
    pub category: String,
    pub subcategory: Option<String>,
    pub aliases: Vec<String>,
}

impl OsmTags {
    /// Reads a tag table from a RON file.
    pub fn from_path(path: &Path) -> Result<Self, MapError> {
        OsmTags::parse(&gj::read_text(path)?, &path.display().to_string())
    }

    /// Parses a tag table; `path` is used in messages.
    pub fn parse(text: &str, path: &str) -> Result<Self, MapError> {
        let help = "see rules/osm.ron: `(order: [...], tags: {\"shop\": {\"bakery\": (category: \"shop\", subcategory: \"bakery\", aliases: [])}})`";
        super::imdf::parse_table(text, path, "RON (OSM tag table)", help)
    }

    /// Every category the table can give, for `beliefnav check`.
    pub fn categories(&self) -> impl Iterator<Item = &str> {
        self.tags
            .values()
            .flat_map(|v| v.values())
            .map(|e| e.category.as_str())
    }

    /// The kind of an element: the first key of `order` with an entry decides, later ones add
    /// words. `fallback` is the category when no key has an entry.
    pub fn kind(&self, tags: &Tags, fallback: &str) -> Kind {
        let mut kind: Option<Kind> = None;
        let mut words: Vec<String> = Vec::new();
        for key in &self.order {
            let (Some(values), Some(table)) = (tags.get(key), self.tags.get(key)) else {
                continue;
            };
            for value in values.split(';').map(str::trim) {
                if value.is_empty() || value == "no" {
                    continue;
                }
                let (entry, sub) = match table.get(value) {
                    Some(e) => (e, e.subcategory.clone()),
                    None => match table.get("*") {
                        Some(e) => (e, e.subcategory.clone().or_else(|| Some(spoken(value)))),
                        None => continue,
                    },
                };
                match &kind {
                    None => {
                        kind = Some(Kind {
                            category: entry.category.clone(),
                            subcategory: sub,
                            aliases: Vec::new(),
                        });
                    }
                    Some(_) => words.extend(sub),
                }
                words.extend(entry.aliases.iter().cloned());
            }
        }
        let mut kind = kind.unwrap_or_else(|| Kind {
            category: fallback.to_string(),
            ..Kind::default()
        });
        let qualified = kind
            .subcategory
            .as_deref()
            .is_some_and(|s| self.qualified.iter().any(|q| q.eq_ignore_ascii_case(s)));
        if qualified {
            for (key, extra) in &self.qualifiers {
                if tags.get(key).map(String::as_str) == Some("yes") {
                    words.extend(extra.iter().cloned());
                }
            }
        }
        let sub = kind.subcategory.as_deref().map(str::to_lowercase);
        let mut seen: Vec<String> = sub.into_iter().collect();
        for w in words {
            let low = w.to_lowercase();
            if !seen.contains(&low) {
                seen.push(low);
                kind.aliases.push(w);
            }
        }
        kind
    }
}

/// "interior_decoration" -> "interior decoration".
fn spoken(value: &str) -> String {
    value.replace('_', " ")
}

/// The name in the preferred language and every other name (other languages, brand, short and
/// official names, `ref`) as aliases.
pub(crate) fn names(tags: &Tags, lang: &str) -> (Option<String>, Vec<String>) {
    let get = |k: &str| tags.get(k).map(|v| v.trim()).filter(|v| !v.is_empty());
    let preferred = get(&format!("name:{lang}"));
    let name = preferred.or_else(|| get("name")).or_else(|| get("name:en"));
    let mut others: Vec<&str> = Vec::new();
    others.extend(get("name"));
    let mut localized: Vec<(&String, &String)> = tags
        .iter()
        .filter(|(k, _)| k.starts_with("name:"))
        .collect();
    localized.sort();
    others.extend(localized.into_iter().map(|(_, v)| v.trim()));
    for key in [
        "brand",
        "alt_name",
        "short_name",
        "official_name",
        "loc_name",
        "old_name",
        "ref",
    ] {
        others.extend(get(key).into_iter().flat_map(|v| v.split(';')));
    }
    let mut seen: Vec<String> = name.iter().map(|n| n.to_lowercase()).collect();
    let mut aliases = Vec::new();
    for o in others.into_iter().map(str::trim).filter(|o| !o.is_empty()) {
        if !seen.contains(&o.to_lowercase()) {
            seen.push(o.to_lowercase());
            aliases.push(o.to_string());
        }
    }
    (name.map(str::to_string), aliases)
}

/// The widest range of whole levels spelled out level by level (`0-50` is 51 levels); and the
/// most levels one element is placed on. Real buildings stay far below; an element copied onto
/// thousands of levels is a tagging mistake that would multiply the map.
pub(crate) const MAX_LEVEL_SPAN: i64 = 50;
pub(crate) const MAX_LEVELS_PER_ELEMENT: usize = 64;

/// The levels an element lies on, from `level` and `repeat_on`: lists (`0;1`), ranges
/// (`-1-3`, `-2--1`, `0-1`) and decimal commas (`0,5`), in order without repeats.
pub(crate) fn levels(tags: &Tags) -> Vec<String> {
    levels_noted(tags, &mut Vec::new())
}

/// [`levels`], saying in `notes` what it could not read as written: a range wider than
/// [`MAX_LEVEL_SPAN`] (kept as its two ends), more than [`MAX_LEVELS_PER_ELEMENT`] levels
/// (the first ones kept).
pub(crate) fn levels_noted(tags: &Tags, notes: &mut Vec<String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut seen: std::collections::HashSet<String> = std::collections::HashSet::new();
    let mut dropped = 0usize;
    for key in ["level", "repeat_on"] {
        for part in tags.get(key).into_iter().flat_map(|v| v.split(';')) {
            for level in expand(part.trim(), key, notes) {
                if out.len() >= MAX_LEVELS_PER_ELEMENT {
                    dropped += usize::from(!seen.contains(&level));
                    continue;
                }
                if seen.insert(level.clone()) {
                    out.push(level);
                }
            }
        }
    }
    if dropped > 0 {
        notes.push(format!(
            "lies on more than {MAX_LEVELS_PER_ELEMENT} levels: placed on the first {MAX_LEVELS_PER_ELEMENT}, {dropped} more left out"
        ));
    }
    out
}

/// One `level` list item: a number, a range of whole numbers, or a label kept as written.
fn expand(item: &str, key: &str, notes: &mut Vec<String>) -> Vec<String> {
    if item.is_empty() {
        return Vec::new();
    }
    let item = item.replace(',', ".");
    if let Some(n) = number(&item) {
        return vec![n];
    }
    // "-1-3": the separating dash is the first one after the first character.
    let split = item
        .char_indices()
        .skip(1)
        .find(|&(_, c)| c == '-')
        .map(|(i, _)| i);
    if let Some(i) = split {
        let (lo, hi) = (&item[..i], &item[i + 1..]);
        if let (Ok(lo), Ok(hi)) = (lo.parse::<i64>(), hi.parse::<i64>()) {
            // `hi - lo` overflows for ranges such as i64::MIN-i64::MAX: checked, it is just wide.
            let span = hi.checked_sub(lo);
            if lo <= hi && span.is_some_and(|s| s <= MAX_LEVEL_SPAN) {
                return (lo..=hi).map(|l| l.to_string()).collect();
            }
            if lo <= hi {
                notes.push(format!(
                    "`{key}={item}` spans more than {MAX_LEVEL_SPAN} levels: read as its two ends `{lo}` and `{hi}`"
                ));
            }
        }
        if let (Some(lo), Some(hi)) = (number(lo), number(hi)) {
            return vec![lo, hi];
        }
    }
    vec![item]
}

/// "01" -> "1", "-0" -> "0", "0.50" -> "0.5"; `None` when not a number.
fn number(text: &str) -> Option<String> {
    let v: f64 = text.parse().ok().filter(|v: &f64| v.is_finite())?;
    if v.fract() == 0.0 && v.abs() < 1e9 {
        return Some(format!("{}", v as i64));
    }
    Some(format!("{v}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tags(pairs: &[(&str, &str)]) -> Tags {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn builtin_table_parses_and_names_everyday_kinds() {
        let t = OsmTags::default();
        let k = t.kind(
            &tags(&[("indoor", "room"), ("room", "shop"), ("shop", "chemist")]),
            "room",
        );
        assert_eq!(
            (k.category.as_str(), k.subcategory.as_deref()),
            ("shop", Some("drugstore"))
        );
        assert!(k.aliases.iter().any(|a| a == "pharmacy"), "{k:?}");
        assert!(
            k.aliases.iter().any(|a| a == "shop"),
            "room=shop adds words"
        );
        let food = t.kind(
            &tags(&[("amenity", "fast_food"), ("cuisine", "salad;sandwich")]),
            "room",
        );
        assert_eq!(food.subcategory.as_deref(), Some("fast food"));
        for w in ["snack bar", "salads", "sandwiches"] {
            assert!(food.aliases.iter().any(|a| a == w), "{w}: {food:?}");
        }
        let odd = t.kind(&tags(&[("shop", "interior_decoration_x")]), "room");
        assert_eq!(odd.subcategory.as_deref(), Some("interior decoration x"));
        let corridor = t.kind(&tags(&[("indoor", "corridor")]), "area");
        assert_eq!(corridor.category, "corridor");
        let plain = t.kind(&tags(&[("cuisine", "no")]), "area");
        assert_eq!((plain.category.as_str(), plain.subcategory), ("area", None));
    }

    #[test]
    fn qualifiers_only_word_the_kinds_they_belong_to() {
        let t = OsmTags::default();
        let wc = t.kind(&tags(&[("amenity", "toilets"), ("female", "yes")]), "room");
        assert!(wc.aliases.iter().any(|a| a == "ladies"), "{wc:?}");
        let hair = t.kind(&tags(&[("shop", "hairdresser"), ("female", "yes")]), "room");
        assert!(!hair.aliases.iter().any(|a| a == "ladies"), "{hair:?}");
    }

    #[test]
    fn bad_tables_are_errors_with_spans() {
        let bad = OsmTags::parse("(order: [], tags: {}, colour: 1)", "t.ron");
        assert!(matches!(bad, Err(MapError::Syntax { span: Some(_), .. })));
    }

    #[test]
    fn levels_read_lists_ranges_and_repeats() {
        let l = |pairs: &[(&str, &str)]| levels(&tags(pairs));
        assert_eq!(l(&[("level", "-1")]), ["-1"]);
        assert_eq!(l(&[("level", "0;1")]), ["0", "1"]);
        assert_eq!(l(&[("level", "-2;-1")]), ["-2", "-1"]);
        assert_eq!(l(&[("level", "-1-1")]), ["-1", "0", "1"]);
        assert_eq!(l(&[("level", "-2--1")]), ["-2", "-1"]);
        assert_eq!(l(&[("level", "0-3")]), ["0", "1", "2", "3"]);
        assert_eq!(l(&[("level", "0,5")]), ["0.5"]);
        assert_eq!(l(&[("level", "0.5-1")]), ["0.5", "1"]);
        assert_eq!(l(&[("level", "1"), ("repeat_on", "2-3")]), ["1", "2", "3"]);
        assert_eq!(l(&[("level", "EG")]), ["EG"]);
        assert!(l(&[]).is_empty());
    }

    #[test]
    fn huge_and_wide_ranges_are_bounded_and_said() {
        let noted = |pairs: &[(&str, &str)]| {
            let mut notes = Vec::new();
            (levels_noted(&tags(pairs), &mut notes), notes)
        };
        // Used to overflow `hi - lo` (a panic in debug builds, a wrapped range in release).
        let huge = "-9223372036854775808-9223372036854775807";
        for key in ["level", "repeat_on"] {
            let (got, notes) = noted(&[(key, huge)]);
            assert_eq!(got.len(), 2, "{key}: {got:?}");
            assert!(
                notes.len() == 1 && notes[0].contains("two ends"),
                "{key}: {notes:?}"
            );
        }
        let (got, notes) = noted(&[("level", "0-51")]);
        assert_eq!(
            (got, notes.len()),
            (vec!["0".to_string(), "51".to_string()], 1)
        );
        let (got, notes) = noted(&[("level", "0-50")]);
        assert_eq!((got.len(), notes.len()), (51, 0));
        let list: Vec<String> = (0..200).map(|i| i.to_string()).collect();
        let (got, notes) = noted(&[("level", &list.join(";"))]);
        assert_eq!(got.len(), MAX_LEVELS_PER_ELEMENT);
        assert!(notes[0].contains("136 more"), "{notes:?}");
    }

    #[test]
    fn names_prefer_the_language_and_keep_the_others() {
        let t = tags(&[
            ("name", "Hauptbahnhof"),
            ("name:en", "Central Station"),
            ("brand", "DB"),
            ("ref", "H1"),
        ]);
        let (name, aliases) = names(&t, "en");
        assert_eq!(name.as_deref(), Some("Central Station"));
        assert_eq!(aliases, ["Hauptbahnhof", "DB", "H1"]);
        let (name, aliases) = names(&t, "de");
        assert_eq!(name.as_deref(), Some("Hauptbahnhof"));
        assert!(aliases.contains(&"Central Station".to_string()));
    }
}
