//! "counting from the west end, the second office on the south side": a part of the
//! destination that is only how to count (RON `orders` "counting from X", `travel` "going
//! east") orders the count of the part that has one. People put it first, or between the
//! parts; read as an apposition of its own it counted nothing ("number 1 from the west end"
//! became a second place the answer had to be), and the ordinal counted from nowhere.

use super::{Description, Relation};

/// Moves the constraints of every part of `d` that is only a count's order (no head, only
/// `Order` and `Travel` relations) into the nearest part written after it, else before it,
/// that counts (an ordinal) and has no order of its own.
pub(super) fn attach_orders(d: &mut Description) {
    // Most destinations have no such part: nothing to take apart then.
    if !std::iter::once(&*d).chain(&d.appositions).any(only_order) {
        return;
    }
    let rest = std::mem::take(&mut d.appositions);
    let mut parts: Vec<Description> = std::iter::once(d.clone()).chain(rest).collect();
    let mut k = 0;
    while k < parts.len() {
        if !only_order(&parts[k]) {
            k += 1;
            continue;
        }
        let after = (k + 1..parts.len()).find(|&j| counts_unordered(&parts[j]));
        let Some(j) = after.or_else(|| (0..k).rev().find(|&j| counts_unordered(&parts[j]))) else {
            k += 1;
            continue;
        };
        let moved = parts.remove(k);
        let j = if j > k { j - 1 } else { j };
        let target = &mut parts[j];
        target.constraints.extend(moved.constraints);
        target.head.dummies.extend(moved.head.dummies);
        // `k` now holds the part after the one moved.
    }
    let mut parts = parts.into_iter();
    let mut head = parts.next().expect("a destination has a first part");
    head.appositions = parts.collect();
    *d = head;
}

/// No head, no ordinal, and only relations that order a count.
fn only_order(p: &Description) -> bool {
    p.head.is_empty()
        && p.head.ordinal.is_none()
        && p.head.count.is_none()
        && !p.constraints.is_empty()
        && p.constraints
            .iter()
            .all(|c| matches!(c.relation, Relation::Order { .. } | Relation::Travel { .. }))
}

/// An ordinal with no order of its own.
fn counts_unordered(p: &Description) -> bool {
    p.head.ordinal.is_some()
        && !p
            .constraints
            .iter()
            .any(|c| matches!(c.relation, Relation::Order { .. } | Relation::Travel { .. }))
}
