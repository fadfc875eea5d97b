//! IMDF occupants and amenities: where mall and airport archives keep their shops and services.
//!
//! An occupant (`occupant.geojson`, placed through its anchor in `anchor.geojson`) names and
//! kinds the unit its anchor lies in: the unit takes the occupant's name (or gains it as an
//! alias) and its category's words. An amenity (`amenity.geojson`: toilets, ATMs, information
//! points...) of a kind its unit already has only adds its names to the unit; any other becomes
//! a small area at its point, on its unit's level, with a door into that unit.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use serde_json::Value;

use super::error::MapError;
use super::geojson as gj;
use super::imdf::{dedup_labels, features, id_of, localized, read_collection, ImdfCategories};
use super::project::Projector;
use super::raw::RawArea;

/// Side of the square area drawn around an amenity point, in metres.
const AMENITY_SIZE_M: f64 = 1.5;

pub(super) struct Places<'a> {
    pub dir: &'a Path,
    pub table: &'a ImdfCategories,
    pub lang: &'a str,
    pub projector: &'a Projector,
}

impl Places<'_> {
    /// Applies the occupants and amenities of the folder to `areas` (level index, area).
    pub fn add(
        &self,
        areas: &mut Vec<(usize, RawArea)>,
        doors: &mut Vec<(String, String)>,
        warnings: &mut Vec<String>,
    ) -> Result<(), MapError> {
        let mut unknown: BTreeMap<String, usize> = BTreeMap::new();
        self.occupants(areas, &mut unknown)?;
        self.amenities(areas, doors, &mut unknown)?;
        for (category, n) in unknown {
            warnings.push(format!(
                "unknown IMDF occupant or amenity category `{category}` ({n} feature(s)) kept as is; add it to the IMDF category table"
            ));
        }
        Ok(())
    }

    fn collection(&self, name: &str) -> Result<Vec<Value>, MapError> {
        match read_collection(self.dir, name, false)? {
            Some(doc) => Ok(features(&doc, self.dir, name)?.to_vec()),
            None => Ok(Vec::new()),
        }
    }

    fn occupants(
        &self,
        areas: &mut [(usize, RawArea)],
        unknown: &mut BTreeMap<String, usize>,
    ) -> Result<(), MapError> {
        let occupants = self.collection("occupant")?;
        if occupants.is_empty() {
            return Ok(());
        }
        let mut anchor_unit: HashMap<String, String> = HashMap::new();
        for f in self.collection("anchor")? {
            let unit = f.pointer("/properties/unit_id").and_then(gj::scalar_text);
            if let (Some(id), Some(unit)) = (id_of(&f), unit) {
                anchor_unit.insert(id, unit);
            }
        }
        let index = unit_index(areas);
        for f in &occupants {
            let anchor = f.pointer("/properties/anchor_id").and_then(gj::scalar_text);
            let unit = anchor.and_then(|a| anchor_unit.get(&a));
            // Units of levels not loaded are not in `index`: their occupants are skipped.
            let Some(&i) = unit.and_then(|u| index.get(u.as_str())) else {
                continue;
            };
            let props = f.get("properties").cloned().unwrap_or_default();
            let what = self.kind_words(&props, unknown);
            let unit = &mut areas[i].1;
            let names = localized(props.get("name"), self.lang);
            name_unit(unit, names, what);
        }
        Ok(())
    }

    fn amenities(
        &self,
        areas: &mut Vec<(usize, RawArea)>,
        doors: &mut Vec<(String, String)>,
        unknown: &mut BTreeMap<String, usize>,
    ) -> Result<(), MapError> {
        // Without openings the map's doors are inferred from shared walls, which a point never
        // has: listing one door would switch every other unit to listed doors only.
        let door_list = !doors.is_empty();
        let index = unit_index(areas);
        for (n, f) in self.collection("amenity")?.iter().enumerate() {
            let units = f.pointer("/properties/unit_ids").and_then(Value::as_array);
            let units = units.into_iter().flatten().filter_map(Value::as_str);
            let Some(i) = units.filter_map(|u| index.get(u).copied()).next() else {
                continue;
            };
            let props = f.get("properties").cloned().unwrap_or_default();
            let what = self.kind_words(&props, unknown);
            let mut names = localized(props.get("name"), self.lang);
            names.extend(localized(props.get("alt_name"), self.lang));
            let same_kind = what.as_ref().is_some_and(|(category, sub, _)| {
                let unit = &areas[i].1;
                match (sub, &unit.subcategory) {
                    (Some(a), Some(b)) => a.eq_ignore_ascii_case(b),
                    _ => category.eq_ignore_ascii_case(&unit.category),
                }
            });
            if same_kind {
                let unit = &mut areas[i].1;
                name_unit(unit, names, None);
                continue;
            }
            let point = match gj::read_geometry(f, &format!("amenity {n} of `amenity.geojson`"))? {
                Some(geojson::GeometryValue::Point { coordinates }) if coordinates.len() >= 2 => {
                    self.projector.project(coordinates[0], coordinates[1])
                }
                _ => continue,
            };
            let (level, unit) = (areas[i].0, areas[i].1.clone());
            let (category, sub, aliases) = what.unwrap_or_else(|| ("amenity".into(), None, vec![]));
            let id = id_of(f).unwrap_or_else(|| format!("amenity{n}"));
            let h = AMENITY_SIZE_M / 2.0;
            let (x, y) = point;
            let square = vec![
                (x - h, y - h),
                (x + h, y - h),
                (x + h, y + h),
                (x - h, y + h),
            ];
            let mut area = RawArea::new(id, category, square);
            area.subcategory = sub;
            let mut names = names.into_iter();
            area.name = names.next();
            area.aliases = dedup_labels(names.chain(aliases).collect(), area.name.as_deref());
            area.level = unit.level.clone();
            if door_list {
                doors.push((area.id.clone(), unit.id.clone()));
            }
            areas.push((level, area));
        }
        Ok(())
    }

    /// `(category, subcategory, aliases)` of a feature's IMDF category, if the table knows it.
    fn kind_words(
        &self,
        props: &Value,
        unknown: &mut BTreeMap<String, usize>,
    ) -> Option<(String, Option<String>, Vec<String>)> {
        let category = props.get("category").and_then(Value::as_str)?;
        match self.table.lookup_amenity(category) {
            Some(e) => Some((e.category.clone(), e.subcategory.clone(), e.aliases.clone())),
            None => {
                *unknown.entry(category.to_string()).or_default() += 1;
                None
            }
        }
    }
}

fn unit_index(areas: &[(usize, RawArea)]) -> HashMap<String, usize> {
    let ids = areas.iter().map(|(_, a)| a.id.clone());
    ids.zip(0..).collect()
}

/// Gives a unit an occupant's or amenity's names and kind: a unit without a finer kind takes
/// it, one with another kind gains it as words.
fn name_unit(
    unit: &mut RawArea,
    names: Vec<String>,
    kind: Option<(String, Option<String>, Vec<String>)>,
) {
    let mut extra = Vec::new();
    let mut names = names.into_iter();
    if unit.name.is_none() {
        unit.name = names.next();
    }
    extra.extend(names);
    if let Some((_, sub, aliases)) = kind {
        match (&unit.subcategory, sub) {
            (None, Some(s)) => unit.subcategory = Some(s),
            (Some(mine), Some(s)) if !mine.eq_ignore_ascii_case(&s) => extra.push(s),
            _ => {}
        }
        extra.extend(aliases);
    }
    let mut all = std::mem::take(&mut unit.aliases);
    all.extend(extra);
    if let Some(sub) = &unit.subcategory {
        all.retain(|a| !a.eq_ignore_ascii_case(sub));
    }
    unit.aliases = dedup_labels(all, unit.name.as_deref());
}
