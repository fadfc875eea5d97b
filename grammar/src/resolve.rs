//! RON meanings the structure alone does not give, resolved once after parsing, so that the
//! evaluator reads the tree and never the vocabulary: "past" is a proximity phrase that means
//! beyond, "end" makes a side an end, "smaller" compares two, "the building" is the whole map,
//! "door" asks for the door into the area, "along the south wall of" names a wall, and a
//! destination that is one relation and nothing else ("the middle of the lobby", "halfway
//! between A and B") asks for the point it names.
//!
//! Each is a flag on the node it qualifies; the tests that set them are the ones the evaluator
//! applied to the text before, word for word.

use std::collections::HashSet;

use crate::ast::{Command, Description, DirMode, NounPhrase, PlaceRelation, Relation};
use crate::vocabulary::Vocabulary;
use crate::words::{normalize_word, words};

/// The vocabulary lists the flags compare normalised words with, normalised once when the
/// grammar is compiled rather than at every parse.
#[derive(Debug, Clone)]
pub(crate) struct Normalised {
    /// `whole_map` phrases, their words joined by spaces.
    whole_map: HashSet<String>,
    door_words: HashSet<String>,
    walls: HashSet<String>,
    place_pronouns: HashSet<String>,
}

impl Normalised {
    pub fn new(v: &Vocabulary) -> Self {
        Normalised {
            whole_map: v.whole_map.iter().map(|w| words(w).join(" ")).collect(),
            door_words: v.door_words.iter().map(|d| normalize_word(d)).collect(),
            walls: v.walls.iter().map(|w| normalize_word(w)).collect(),
            place_pronouns: v.place_pronouns.iter().map(|w| normalize_word(w)).collect(),
        }
    }
}

/// Sets the flags of `cmd` from the vocabulary.
pub(crate) fn resolve(cmd: &mut Command, v: &Vocabulary, n: &Normalised) {
    let r = Resolver {
        v,
        n,
        input: &cmd.input,
    };
    let mut whole = false;
    r.description(&mut cmd.destination, &mut whole);
    cmd.door = r.asks_for_door(&cmd.destination);
    cmd.whole_map = whole;
    if !cmd.door {
        r.mark_point(&mut cmd.destination);
    }
}

struct Resolver<'a> {
    v: &'a Vocabulary,
    n: &'a Normalised,
    input: &'a str,
}

impl Resolver<'_> {
    fn description(&self, d: &mut Description, whole: &mut bool) {
        self.doors_to_head(d);
        self.np(&mut d.head);
        *whole |= d.head.whole_map;
        for c in &mut d.constraints {
            // The words of the phrase as written: "at the north end of" names an end.
            let said = c.phrase.span.text(self.input).to_lowercase();
            let names_end = said
                .split_whitespace()
                .any(|w| self.v.end_nouns.iter().any(|n| n == w));
            let text = c.phrase.text.to_lowercase();
            match &mut c.relation {
                Relation::Proximity { beyond, .. } => *beyond = self.v.beyond.contains(&text),
                Relation::Directional { end, .. } | Relation::Region { end, .. } => {
                    *end = names_end
                }
                _ => {}
            }
            if self.v.wall_prepositions.contains(&c.phrase.text) {
                self.mark_wall(&mut c.relation);
            }
            for l in c.relation.landmarks_mut() {
                self.description(l, whole);
            }
        }
        for a in &mut d.appositions {
            self.description(a, whole);
        }
    }

    /// "the alarm door at the far west end": a door word read in front of the head's first
    /// relation belongs to the head, where a synonym ("alarm door") may take it. Only when
    /// nothing but spaces lies between: "the alarm, door at..." keeps it.
    fn doors_to_head(&self, d: &mut Description) {
        let Some(first) = d.constraints.first_mut() else {
            return;
        };
        let mut end = d.head.span.map(|s| s.end);
        while let (Some(t), Some(e)) = (first.dummies.first(), end) {
            let between = self.input.get(e..t.span.start).unwrap_or(",");
            if !between.trim().is_empty() || !self.n.door_words.contains(&normalize_word(&t.text)) {
                break;
            }
            end = Some(t.span.end);
            let t = first.dummies.remove(0);
            // The relation now starts after it, and the head ends with it.
            first.span.start = first
                .dummies
                .first()
                .map_or(first.phrase.span.start, |n| n.span.start);
            if let Some(h) = d.head.span.as_mut() {
                h.end = t.span.end;
            }
            d.head.dummies.push(t);
        }
    }

    /// "the front doors of the building": a head's last words after "of" that are a `whole_map`
    /// phrase say where the place is, the whole map, not what it is.
    fn whole_map_tail(&self, np: &mut NounPhrase) {
        for cut in 1..np.words.len() {
            let tail: Vec<String> = np.words[cut..]
                .iter()
                .flat_map(|t| words(&t.text))
                .collect();
            if !self.n.whole_map.contains(&tail.join(" ")) {
                continue;
            }
            let (before, after) = (np.words[cut - 1].span.end, np.words[cut].span.start);
            let link = self.input.get(before..after).unwrap_or("");
            if words(link).iter().any(|w| w == "of") {
                let moved: Vec<_> = np.words.drain(cut..).collect();
                np.dummies.extend(moved);
                np.dummies.sort_by_key(|t| t.span.start);
                return;
            }
        }
    }

    /// "along the south wall of the building", "next to the north wall of X": the landmark of
    /// a wall preposition that is only a side whose phrase holds a wall word is a wall.
    fn mark_wall(&self, r: &mut Relation) {
        let landmark = match r {
            Relation::Proximity { landmark, .. } => &mut **landmark,
            Relation::Place {
                relation: PlaceRelation::On,
                landmarks,
            } if landmarks.len() == 1 => &mut landmarks[0],
            _ => return,
        };
        if !landmark.head.is_empty() || landmark.constraints.len() != 1 {
            return;
        }
        let side = &mut landmark.constraints[0];
        let said = words(&side.phrase.text);
        let walls = said.iter().any(|s| self.n.walls.contains(s));
        if let Relation::Directional {
            count: None, wall, ..
        } = &mut side.relation
        {
            *wall = walls;
        }
    }

    fn np(&self, np: &mut NounPhrase) {
        self.whole_map_tail(np);
        for s in &mut np.sizes {
            s.compares = self.v.comparatives.contains(&s.token.text.to_lowercase());
            s.extreme = self
                .v
                .size_superlatives
                .contains(&s.token.text.to_lowercase());
        }
        if !np.words.is_empty() {
            let said: Vec<String> = np.words.iter().flat_map(|t| words(&t.text)).collect();
            let said = said.join(" ");
            np.whole_map = self.n.whole_map.contains(&said);
        }
    }

    /// "the middle of working area 303", "halfway between A and B", "the spot between A and B":
    /// a destination that is one relation with a point reading ([`names_a_point`]), with no
    /// head of its own, no description after it and no word standing for a place of its own
    /// (RON `place_pronouns`: "the one between A and B" is a room there), asks for that point.
    /// The door case is the caller's.
    fn mark_point(&self, d: &mut Description) {
        let h = &d.head;
        let headless = h.is_empty() && h.count.is_none() && h.other.is_none() && !h.whole_map;
        if !headless || !d.appositions.is_empty() {
            return;
        }
        let [c] = d.constraints.as_mut_slice() else {
            return;
        };
        if !names_a_point(&c.relation) {
            return;
        }
        let pronoun = h
            .dummies
            .iter()
            .chain(&c.dummies)
            .flat_map(|t| words(&t.text))
            .any(|w| self.n.place_pronouns.contains(&w));
        c.point = !pronoun;
    }

    /// Whether the destination's own head names a door ("the kitchen door"). A dummy word may
    /// also open the head's first relation ("the third door on the north side": `door` is read
    /// in front of "on").
    fn asks_for_door(&self, d: &Description) -> bool {
        d.head
            .words
            .iter()
            .chain(&d.head.dummies)
            .chain(d.constraints.iter().flat_map(|c| &c.dummies))
            .flat_map(|t| words(&t.text))
            .any(|w| self.n.door_words.contains(&w))
    }
}

/// Whether a relation has a point reading: the middle of the gap between two places, an end, a
/// side or corner within a place, its middle, a distance past it along a way, a distance said
/// without a number. ("three metres east of X" is a point whatever it stands in.)
fn names_a_point(r: &Relation) -> bool {
    match r {
        Relation::Between { .. } | Relation::End { .. } => true,
        // "a bit north of the kitchen" alone; with a place of its own, a direction (engine).
        Relation::Offset { vague, .. } => *vague,
        Relation::Directional {
            mode, count: None, ..
        } => *mode != DirMode::Outside,
        Relation::Place { relation, .. } => {
            matches!(relation, PlaceRelation::Middle | PlaceRelation::Past { .. })
        }
        _ => false,
    }
}
