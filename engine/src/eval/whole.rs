//! Landmarks that name the whole map: "the exit on the south side of the building", "along the
//! south wall of the building", "the biggest meeting room in the building".
//!
//! A landmark whose head is only a phrase of RON `vocabulary.whole_map` ("building", "floor")
//! and whose words name no area of this map (a campus whose areas are buildings keeps them as
//! landmarks; a word in front of what an area is, "plan" of an "open-plan studio", names none)
//! is the whole map. Before evaluation the destination is rewritten:
//!
//! | written | read as |
//! |---|---|
//! | "on the south side of the building", "at the west end of the building" (a side *within*) | the region "on the south side": the head ranked by how far south it lies |
//! | "in the building", "on this floor" | nothing: every area is in it (an identity step) |
//! | "along the south wall of the building" (a wall preposition, a wall word) | "along the south wall" (the building's outline) |
//!
//! A side *outside* ("north of the building") and every other relation are left as written:
//! no area lies outside the whole map, and the evaluator says the landmark matched nothing.

use beliefnav_grammar::{
    Command, Constraint, Description, DirMode, DirWord, PlaceRelation, Relation, Span,
};

use crate::ctx::Ctx;

/// A part of the phrase the rewrite read as the whole map: its span and its rule, for the chain.
pub(super) struct WholeNote {
    pub span: Span,
    pub rule: String,
}

impl Ctx<'_> {
    /// The `whole_map` phrase a landmark is, when it is one and no area is named by its words.
    fn whole_map(&self, d: &Description) -> Option<String> {
        let h = &d.head;
        let plain = d.constraints.is_empty()
            && d.appositions.is_empty()
            && h.directions.is_empty()
            && h.sizes.is_empty()
            && h.orientations.is_empty()
            && h.shapes.is_empty()
            && h.depths.is_empty()
            && h.nearest.is_none()
            && h.ordinal.is_none()
            && h.count.is_none()
            && h.other.is_none();
        if !plain || h.words.is_empty() {
            return None;
        }
        let said: Vec<String> = h
            .words
            .iter()
            .flat_map(|t| crate::text::words(&t.text))
            .collect();
        let said = said.join(" ");
        let listed = h.whole_map;
        // Exact terms, not the matcher's neighbours: whether this map names an area so must not
        // depend on the embedder.
        let named = self
            .terms(h)
            .0
            .iter()
            .any(|t| match self.index.get(&t.text) {
                Some(k) => self.index.postings[k]
                    .iter()
                    .any(|&a| self.ends_with(a, &t.text)),
                None => false,
            });
        (listed && !named).then_some(said)
    }

    /// Whether one of area `a`'s labels (name, kind, category, alias) ends with the word
    /// `term`, or the term is a concept or a whole name: what the area is, not a word in front
    /// of it ("plan" of an "open-plan studio" is no plan).
    fn ends_with(&self, a: usize, term: &str) -> bool {
        if term.starts_with('@') || term.starts_with(crate::index::NAME_PREFIX) {
            return true;
        }
        let area = &self.map.areas[a];
        let labels = area
            .name
            .iter()
            .chain(&area.subcategory)
            .chain([&area.category]);
        labels
            .chain(&area.aliases)
            .any(|l| crate::text::words(l).last().is_some_and(|w| w == term))
    }

    /// The destination of `cmd` with its whole-map landmarks rewritten (module doc), and what
    /// was read so; `None`, and no copy of the tree, when no `whole_map` phrase is in the input.
    pub(super) fn without_whole_map(&self, cmd: &Command) -> Option<(Description, Vec<WholeNote>)> {
        if !cmd.whole_map {
            return None;
        }
        let mut notes = Vec::new();
        let d = self.rewrite(&cmd.destination, &mut notes);
        Some((d, notes))
    }

    fn rewrite(&self, d: &Description, notes: &mut Vec<WholeNote>) -> Description {
        let mut out = d.clone();
        out.constraints = Vec::with_capacity(d.constraints.len());
        for c in &d.constraints {
            if let Some(c) = self.rewrite_constraint(c, notes) {
                out.constraints.push(c);
            }
        }
        out.appositions = d
            .appositions
            .iter()
            .map(|a| self.rewrite(a, notes))
            .collect();
        out
    }

    /// "along the south wall of the building": a wall preposition whose landmark is only the
    /// side of the whole map named by a wall word ("the north wall of the hallway" stays the
    /// hallway's side). Its angle, the `whole_map` phrase, and the whole-map landmark.
    fn wall_of_whole<'c>(&self, c: &'c Constraint) -> Option<(f64, String, &'c Description)> {
        // "along" and "on" are also `on_corridor` phrases, "next to" and "by" proximity ones; the
        // parser marked the side that names a wall after a wall preposition (grammar resolve.rs).
        let landmark = match &c.relation {
            Relation::Proximity { landmark, .. } => &**landmark,
            Relation::Place {
                relation: PlaceRelation::On,
                landmarks,
            } if landmarks.len() == 1 => &landmarks[0],
            _ => return None,
        };
        let [side] = landmark.constraints.as_slice() else {
            return None;
        };
        let Relation::Directional {
            angle,
            count: None,
            landmark: whole,
            wall: true,
            ..
        } = &side.relation
        else {
            return None;
        };
        let whole_said = self.whole_map(whole)?;
        Some((*angle, whole_said, whole.as_ref()))
    }

    fn rewrite_constraint(&self, c: &Constraint, notes: &mut Vec<WholeNote>) -> Option<Constraint> {
        let mut c = c.clone();
        let mut note = |l: &Description, said: String, rule: &mut String| {
            notes.push(WholeNote {
                span: l.span,
                rule: format!("whole_map[{said:?}]"),
            });
            rule.push_str(&format!(" + whole_map[{said:?}]"));
        };
        if let Some((angle, said, span)) =
            self.wall_of_whole(&c).map(|(a, said, l)| (a, said, l.span))
        {
            notes.push(WholeNote {
                span,
                rule: format!("whole_map[{said:?}]"),
            });
            c.rule.push_str(&format!(" + whole_map[{said:?}]"));
            c.relation = Relation::Place {
                relation: PlaceRelation::Wall { angle: Some(angle) },
                landmarks: Vec::new(),
            };
            return Some(c);
        }
        match &mut c.relation {
            Relation::Directional {
                angle,
                mode: DirMode::Inside | DirMode::Auto,
                count: None,
                landmark,
                end,
                ..
            } => {
                if let Some(said) = self.whole_map(landmark) {
                    let (angle, end) = (*angle, *end);
                    note(landmark, said, &mut c.rule);
                    c.relation = Relation::Region {
                        direction: DirWord {
                            token: c.phrase.clone(),
                            angle,
                        },
                        end,
                    };
                    return Some(c);
                }
            }
            Relation::Containment { landmark } => {
                if let Some(said) = self.whole_map(landmark) {
                    let mut rule = c.rule.clone();
                    note(landmark, said, &mut rule);
                    // The phrase itself ("in") is identity too: every area is in the building.
                    notes.push(WholeNote {
                        span: c.phrase.span,
                        rule,
                    });
                    return None;
                }
            }
            // "along the south wall of the building", "in the middle of the building": the
            // relation with no landmark is the whole map's.
            Relation::Place {
                relation: PlaceRelation::Wall { .. } | PlaceRelation::Middle,
                landmarks,
            } => {
                let mut kept = Vec::with_capacity(landmarks.len());
                for l in landmarks.drain(..) {
                    match self.whole_map(&l) {
                        Some(said) => note(&l, said, &mut c.rule),
                        None => kept.push(l),
                    }
                }
                *landmarks = kept;
            }
            _ => {}
        }
        // Landmarks of landmarks: "the room north of the exit on the west side of the building".
        for l in c.relation.landmarks_mut() {
            *l = self.rewrite(l, notes);
        }
        Some(c)
    }
}
