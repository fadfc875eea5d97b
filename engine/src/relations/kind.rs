//! The head decides the kind: when the destination's head names two kinds of place that no
//! area shares ("the phone room the north exit": a phone room and an exit), the grammar could
//! not separate a landmark from the head, and the first kind named is the one wanted: the goal
//! is one of those areas, whatever the landmark's words match. A head naming one kind, or kinds
//! that overlap ("tourist information", "meeting room"), constrains nothing more than its words
//! do: a shop named "kebab" is still "the kebab shop". A kind term is a word or synonym concept
//! of some area's category or subcategory; generic heads (RON `matching.generic_heads`:
//! "area", "place") are never kind terms.

use crate::index::TermIndex;

/// The areas of the first kind the head's words name by a confident match (similarity at least
/// 0.8), whatever else they name.
pub(crate) fn named_kind(
    index: &TermIndex,
    n: usize,
    terms: &[Vec<(usize, f64)>],
) -> Option<Vec<bool>> {
    kinds(index, n, terms).into_iter().next()
}

/// Per head word with a confident kind match, the areas of that kind.
fn kinds(index: &TermIndex, n: usize, terms: &[Vec<(usize, f64)>]) -> Vec<Vec<bool>> {
    terms
        .iter()
        .filter_map(|word| {
            let mut mask = vec![false; n];
            let mut any = false;
            // Only confident matches decide a kind: a loose embedding neighbour must not.
            for &(t, _) in word.iter().filter(|m| m.1 >= 0.8) {
                for &a in &index.kind_postings[t] {
                    mask[a] = true;
                    any = true;
                }
            }
            any.then_some(mask)
        })
        .collect()
}

/// The areas of the first kind the head names, when it also names a disjoint one; `terms` holds,
/// per head word, its matched terms with their similarity.
pub(crate) fn kind_mask(
    index: &TermIndex,
    n: usize,
    terms: &[Vec<(usize, f64)>],
) -> Option<Vec<bool>> {
    let kinds = kinds(index, n, terms);
    let (first, rest) = kinds.split_first()?;
    let disjoint = |other: &Vec<bool>| !first.iter().zip(other).any(|(a, b)| *a && *b);
    rest.iter().any(disjoint).then(|| first.clone())
}
