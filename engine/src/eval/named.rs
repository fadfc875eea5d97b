//! Adjectives that are words of a name: "the middle corridor", "the north corridor", "the
//! first aid room".
//!
//! The grammar reads "middle" as an ordinal (the middle one of a group), "north" as a direction
//! that ranks the candidates, "big" as a size. When such a word, with the words after it in the
//! noun phrase, spells the whole name or an alias of an area of this map (two words or more,
//! compared as normalised words), it is a word of that name: before evaluation it moves into
//! the noun phrase's words and stops selecting. "The middle corridor" is then the corridor named
//! so, not the middle one of the corridors; "the north corridor" the corridor named so, not the
//! northernmost corridor. The whole name is also one term of the index (`index.rs`), so an area
//! named exactly so outranks one that only shares its words ("north entrance hall", a corridor).

use beliefnav_grammar::{Description, NounPhrase, Token};

use crate::ctx::Ctx;
use crate::text::words;

/// Which list of the noun phrase an adjective came from.
#[derive(Clone, Copy, PartialEq)]
enum Slot {
    Word,
    Direction,
    Size,
    Orientation,
    Shape,
    Depth,
    Ordinal,
}

impl Ctx<'_> {
    /// `d` with every adjective that is a word of a name moved into its noun phrase's words;
    /// `None`, and no copy, when no noun phrase has one.
    pub(super) fn with_names(&self, d: &Description) -> Option<Description> {
        if !self.index.has_names() || !mentions_name(self, d) {
            return None;
        }
        let mut out = d.clone();
        fold(self, &mut out);
        Some(out)
    }

    /// The adjectives of `np` that begin a whole area name with the words after them.
    fn name_start(&self, np: &NounPhrase) -> Option<Vec<(Slot, usize)>> {
        let items = items(np);
        let texts: Vec<Vec<String>> = items.iter().map(|(_, t, _)| words(&t.text)).collect();
        // The longest name first: the first adjective from which the rest spells a name.
        (0..items.len())
            .filter(|&k| items[k].0 != Slot::Word)
            .find(|&k| {
                let rest: Vec<&str> = texts[k..].iter().flatten().map(String::as_str).collect();
                rest.len() >= 2 && self.index.is_name(&rest)
            })
            .map(|k| {
                items[k..]
                    .iter()
                    .filter(|x| x.0 != Slot::Word)
                    .map(|x| (x.0, x.2))
                    .collect()
            })
    }
}

/// The noun phrase's words and adjectives in the order written, each with its slot and its
/// index in that slot's list.
fn items(np: &NounPhrase) -> Vec<(Slot, &Token, usize)> {
    let mut v: Vec<(Slot, &Token, usize)> = Vec::new();
    v.extend(np.words.iter().enumerate().map(|(i, t)| (Slot::Word, t, i)));
    v.extend(
        np.directions
            .iter()
            .enumerate()
            .map(|(i, d)| (Slot::Direction, &d.token, i)),
    );
    v.extend(
        np.sizes
            .iter()
            .enumerate()
            .map(|(i, s)| (Slot::Size, &s.token, i)),
    );
    v.extend(
        np.orientations
            .iter()
            .enumerate()
            .map(|(i, d)| (Slot::Orientation, &d.token, i)),
    );
    v.extend(
        np.shapes
            .iter()
            .enumerate()
            .map(|(i, s)| (Slot::Shape, &s.0, i)),
    );
    v.extend(
        np.depths
            .iter()
            .enumerate()
            .map(|(i, s)| (Slot::Depth, &s.0, i)),
    );
    v.extend(np.ordinal.iter().map(|o| (Slot::Ordinal, &o.0, 0)));
    v.sort_by_key(|x| x.1.span.start);
    v
}

/// Whether any noun phrase of `d` holds a name-starting adjective (no copy made to find out).
fn mentions_name(e: &Ctx, d: &Description) -> bool {
    e.name_start(&d.head).is_some()
        || d.constraints
            .iter()
            .flat_map(|c| c.relation.landmarks())
            .chain(&d.appositions)
            .any(|l| mentions_name(e, l))
}

fn fold(e: &Ctx, d: &mut Description) {
    if let Some(moved) = e.name_start(&d.head) {
        fold_np(&mut d.head, &moved);
    }
    for c in &mut d.constraints {
        for l in c.relation.landmarks_mut() {
            fold(e, l);
        }
    }
    for a in &mut d.appositions {
        fold(e, a);
    }
}

/// Moves the adjectives `moved` (slot, index) into the words, in the order written.
fn fold_np(np: &mut NounPhrase, moved: &[(Slot, usize)]) {
    let mut tokens: Vec<Token> = Vec::new();
    take(
        &mut np.directions,
        Slot::Direction,
        moved,
        |d| &d.token,
        &mut tokens,
    );
    take(&mut np.sizes, Slot::Size, moved, |s| &s.token, &mut tokens);
    take(
        &mut np.orientations,
        Slot::Orientation,
        moved,
        |d| &d.token,
        &mut tokens,
    );
    take(&mut np.shapes, Slot::Shape, moved, |s| &s.0, &mut tokens);
    take(&mut np.depths, Slot::Depth, moved, |s| &s.0, &mut tokens);
    if moved.contains(&(Slot::Ordinal, 0)) {
        tokens.extend(np.ordinal.take().map(|o| o.0));
    }
    np.words.extend(tokens);
    np.words.sort_by_key(|t| t.span.start);
}

/// Removes from `list` (the noun phrase's `slot` list) the entries `moved` names, their tokens
/// added to `out`.
fn take<T>(
    list: &mut Vec<T>,
    slot: Slot,
    moved: &[(Slot, usize)],
    token: impl Fn(&T) -> &Token,
    out: &mut Vec<Token>,
) {
    let mut k = 0;
    list.retain(|x| {
        k += 1;
        let go = moved.contains(&(slot, k - 1));
        if go {
            out.push(token(x).clone());
        }
        !go
    });
}
