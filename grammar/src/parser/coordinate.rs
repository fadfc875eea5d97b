//! "the larger room just above 1086 and 1087", "the hallway outside 1049 and 1050": a bare
//! noun phrase joined by a conjunction to a description that ends in a relation is a second
//! landmark of that relation, not the same place described again. People coordinate
//! landmarks this way; read as an apposition, the second name became the answer itself
//! (`ok` with 1087, the landmark). The relation is repeated for it ("above 1086 and above
//! 1087"), so the evaluator's product of constraints asks for a place that stands in the
//! relation to both.

use super::{Description, PlaceRelation, Relation};

/// Joins `a` to the relation `part` ends with, the deepest one first ("the room next to the
/// kitchen above 1086 and 1087": above both). Gives `a` back when it is not a bare noun
/// phrase or `part` does not end in a relation that two landmarks can share.
pub(super) fn coordinate(part: &mut Description, a: Description) -> Result<(), Description> {
    if !bare(&a) {
        return Err(a);
    }
    let end = a.span.end;
    let mut a = Some(a);
    if join_last(part, &mut a, end) {
        Ok(())
    } else {
        Err(a.expect("given back when not joined"))
    }
}

/// A noun phrase that names something and says nothing more: no relation, no count, no
/// "other" and no extreme of its own ("and the second one" picks, it does not name).
fn bare(a: &Description) -> bool {
    let h = &a.head;
    a.constraints.is_empty()
        && a.appositions.is_empty()
        && !h.words.is_empty()
        && h.ordinal.is_none()
        && h.count.is_none()
        && h.other.is_none()
        && h.nearest.is_none()
        && !h.farthest
}

/// Relations a place can hold to two landmarks at once, each as it would to one: near both,
/// above both, opening onto both. Not "in" (nothing is in two rooms), counted or metric steps,
/// "between" (it has its own "and"), nor the picking relations.
fn shared(r: &Relation) -> bool {
    match r {
        Relation::Proximity { .. }
        | Relation::Adjacency { .. }
        | Relation::Across { crossed: None, .. } => true,
        Relation::Directional { count, .. } => count.is_none(),
        // "with the microwaves and the fridge": both are what the place holds (or, for a
        // relation with no rule, both go unread together).
        Relation::Unknown {
            landmark: Some(_), ..
        } => true,
        Relation::Place {
            relation,
            landmarks,
        } => {
            landmarks.len() == 1
                && matches!(
                    relation,
                    PlaceRelation::LandmarkFrame { .. }
                        | PlaceRelation::Vertical { .. }
                        | PlaceRelation::Outside
                        | PlaceRelation::Passes
                        | PlaceRelation::On
                        | PlaceRelation::Diagonal
                )
        }
        _ => false,
    }
}

fn join_last(d: &mut Description, a: &mut Option<Description>, end: usize) -> bool {
    let here = d.span.end;
    let Some(c) = d.constraints.last_mut().filter(|c| c.span.end == here) else {
        return false;
    };
    let deeper = match c.relation.landmarks_mut().pop() {
        Some(l) if l.span.end == here => join_last(l, a, end),
        _ => false,
    };
    if !deeper {
        if !shared(&c.relation) {
            return false;
        }
        let mut second = c.clone();
        let landmark = a.take().expect("joined once");
        second.span = landmark.span;
        second.dummies.clear();
        second.point = false;
        match second.relation.landmarks_mut().as_mut_slice() {
            [l] => **l = landmark,
            _ => unreachable!("shared relations have one landmark"),
        }
        d.constraints.push(second);
    } else {
        c.span.end = end;
    }
    d.span.end = end;
    true
}
