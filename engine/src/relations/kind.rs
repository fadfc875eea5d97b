//! The head decides the kind: when the destination's head names a kind of place the map has
//! ("phone room", "restroom"), the goal is one of them, whatever its modifiers' words match. A
//! kind term is a word or synonym concept of some area's category or subcategory; generic heads
//! (RON `matching.generic_heads`: "area", "place") constrain nothing.

use crate::index::TermIndex;

/// The areas whose kind has one of `terms` (term ids with their similarity), or `None` when
/// no term is a kind term on this map.
pub(crate) fn kind_mask(index: &TermIndex, n: usize, terms: &[(usize, f64)]) -> Option<Vec<bool>> {
    let mut mask = vec![false; n];
    let mut any = false;
    for &(t, sim) in terms {
        // Only confident matches decide a kind: a loose embedding neighbour must not.
        if sim < 0.8 {
            continue;
        }
        for &a in &index.kind_postings[t] {
            mask[a] = true;
            any = true;
        }
    }
    any.then_some(mask)
}
