//! The world: a map and everything derived from it once, read-only.
//!
//! A [`World`] is built from a map and the rules' parameters (synonyms for the term index,
//! kind descriptions, relation words) and never changes afterwards, so one `Arc<World>` serves
//! every request, every engine built on the same map and every matcher. The evaluator reads it
//! through [`crate::ctx::Ctx`]; nothing below the engine mutates it.

use std::collections::HashSet;
use std::sync::OnceLock;

use crate::index::TermIndex;
use crate::kinds::MapKinds;
use crate::map::Map;
use crate::plan::{DoorGraph, Planner};
use crate::result::Plan;
use crate::rules::Rules;
use crate::text::{words, Concepts};

/// Where the robot is and where it faces, in map metres and degrees counter-clockwise from the
/// map's +x axis: the frame of "on your left" and "in front of you".
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub heading_deg: f64,
}

impl Pose {
    pub fn point(&self) -> crate::map::geometry::P2 {
        crate::map::geometry::P2::new(self.x, self.y)
    }
}

/// A map with its term index, kinds of place, door graph and (when first needed) outline.
pub struct World {
    pub map: Map,
    pub index: TermIndex,
    pub concepts: Concepts,
    /// The rule file's `senses`, narrower meanings inside synonym groups (`~main entrance`).
    pub senses: Concepts,
    /// The map's kinds of place, described for phrase-level matching.
    pub kinds: MapKinds,
    pub(crate) graph: DoorGraph,
    /// The building's outline (relations/outline.rs), found the first time a phrase needs it.
    pub(crate) outline: OnceLock<Vec<crate::map::outline::Piece>>,
    /// The words of the rules' relation phrases ("halfway", "between"): a word the rules know
    /// as such is no misspelling of a map term ("halfway" is not "hallway").
    pub(crate) relation_words: HashSet<String>,
    /// The words of the rules' synonym groups, kind names and contents lists ("mail" of "mail
    /// room"): a known word, not a misspelling of a map term of similar spelling.
    pub(crate) place_words: HashSet<String>,
}

impl World {
    /// Derives everything grounding reads from `map` under `rules`.
    pub fn new(map: Map, rules: &Rules) -> World {
        let concepts = Concepts::new(&rules.file.synonyms);
        // One-word containment and proximity phrases ("in", "near") start a name's location.
        let v = &rules.file.vocabulary;
        let locatives: Vec<String> = v
            .containment
            .iter()
            .chain(v.proximity.keys())
            .map(|p| words(p))
            .filter(|w| w.len() == 1)
            .flatten()
            .collect();
        let senses = Concepts::with_prefix(&rules.file.senses, "~");
        let index = TermIndex::build(&map, [&concepts, &senses], &locatives);
        let graph = DoorGraph::new(&map);
        let kinds = MapKinds::build(&map, &rules.file.kinds, &rules.file.synonyms, &concepts);
        let relation_words = crate::rules::relation_words(&rules.file.vocabulary);
        let k = &rules.file.kinds;
        let place_words = rules
            .file
            .synonyms
            .iter()
            .chain(&rules.file.senses)
            .flatten()
            .chain(k.glosses.keys())
            .chain(k.contents.keys())
            .chain(k.contents.values().flatten())
            .flat_map(|p| words(p))
            .collect();
        World {
            map,
            index,
            concepts,
            senses,
            kinds,
            graph,
            outline: OnceLock::new(),
            relation_words,
            place_words,
        }
    }

    /// Plans between two area indices; `None` when no door path joins them.
    pub fn plan_between(&self, from: usize, to: usize, planner: Planner) -> Option<Plan> {
        self.graph.plan(&self.map, from, to, planner)
    }

    /// Why no plan can reach the goal `to` (an id) from `from`, or `None` when one can: no
    /// start area is known, or no door path joins them (another level with no stairs or
    /// elevator linked, an area drawn with no door). An `ok` answer without a plan says why.
    pub fn no_plan_reason(&self, from: Option<usize>, to: &str) -> Option<String> {
        let to_i = self.map.index_of(to)?;
        let Some(from) = from else {
            return Some(
                "no plan: the map names no start area; give the robot's area (--from AREA, or `from`)"
                    .into(),
            );
        };
        if self.graph.joined(from, to_i) {
            return None;
        }
        let (a, b) = (&self.map.areas[from], &self.map.areas[to_i]);
        let levels = match (&a.level, &b.level) {
            (Some(x), Some(y)) if x != y => format!(
                " (`{}` is on level `{x}`, `{}` on level `{y}`, and no stairs or elevator joins them)",
                a.id, b.id
            ),
            _ => String::new(),
        };
        Some(format!(
            "no plan: no door path leads from `{}` to `{}`{levels}",
            a.id, b.id
        ))
    }
}
