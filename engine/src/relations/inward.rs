//! "the workroom on the inner side of the west wing", "along the outer side of the ring
//! corridor" (RON `relations`: `Inner`, `Outer`): the landmark's side that faces the middle of
//! its floor, or faces away from it. The middle is the floor's centre of area (the areas of the
//! landmark's level, each by its size): the courtyard of a U-shaped building, the core a ring
//! corridor runs round. The side is then read as "on the <that way> side of X" is, with the
//! direction from the landmark's centre (a group's or a wing's support by weight, else its
//! likeliest area) to that middle: the row lining a corridor on that side (lining.rs), the
//! half of a wing on that side of its centre line (inside.rs), or what lies beyond the
//! landmark that way (directional.rs). The middle is read from the plan's shape, so the
//! reading is a guess: the answer is at most `partial`.

use beliefnav_grammar::{Constraint, DirMode};
use nalgebra::Vector2;

use super::{Build, Context, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::TIE_METRES;
use crate::result::{RelationStep, StepKind};

pub(crate) static INNER: RelationStep = RelationStep {
    name: "inner side",
    did: "kept the side of {} that faces the middle of its floor",
};

pub(crate) static OUTER: RelationStep = RelationStep {
    name: "outer side",
    did: "kept the side of {} that faces away from the middle of its floor",
};

pub(crate) struct Inward {
    /// The side facing away from the middle ("the outer side"), not towards it.
    outer: bool,
    /// The side as a directional relation and the note saying which way it faces, or why the
    /// landmark has no such side.
    side: Result<(Box<dyn Spatial>, String), String>,
}

impl Inward {
    /// The inner (or outer) side of the constraint's landmark, its direction found from the
    /// landmark's belief.
    pub(crate) fn build(outer: bool, c: &Constraint, cx: &Context, b: &Build) -> Inward {
        let side =
            b.l.first()
                .ok_or_else(|| "it has no landmark".to_string())
                .and_then(|l| facing(cx, l))
                .map(|(towards, middle)| {
                    let e = if outer { -towards } else { towards };
                    let map_deg = e[1].atan2(e[0]).to_degrees();
                    let angle = super::compass(cx.map, map_deg).rem_euclid(360.0);
                    let note = format!(
                        "the middle of the floor is at ({:.1}, {:.1}): this side faces {angle:.0} \
                     degrees (counter-clockwise from east, north at 90)",
                        middle[0], middle[1]
                    );
                    (super::toward(angle, DirMode::Auto, c, cx, b), note)
                });
        Inward { outer, side }
    }
}

/// The unit vector from the landmark's centre to the middle of its floor, and that middle.
fn facing(cx: &Context, landmark: &Belief) -> Result<(Vector2<f64>, Vector2<f64>), String> {
    let support = cx.support(landmark);
    let Some(&(top, _)) = support.first() else {
        return Err("its landmark holds no area".into());
    };
    // A group or a wing is where all its areas are; any other landmark is its likeliest
    // reading ("the west wing corridor" is that corridor, not the mean of the corridors it
    // might be).
    let at = if landmark.group || landmark.axis.is_some() {
        mean(support.iter().copied(), cx)
    } else {
        Some(cx.map.areas[top].centroid.coords)
    };
    let floor = (0..cx.map.len())
        .filter(|&j| cx.map.same_level(top, j))
        .map(|j| (j, cx.map.areas[j].size));
    let (Some(at), Some(middle)) = (at, mean(floor, cx)) else {
        return Err("its landmark has no extent to take a side of".into());
    };
    let towards = middle - at;
    if towards.norm() <= TIE_METRES {
        return Err(
            "its landmark lies in the middle of its floor, so no side of it faces the middle"
                .into(),
        );
    }
    Ok((towards.normalize(), middle))
}

/// The weighted mean of the areas' centroids; `None` when the weights sum to nothing.
fn mean(areas: impl Iterator<Item = (usize, f64)>, cx: &Context) -> Option<Vector2<f64>> {
    let (sum, total) = areas.fold((Vector2::zeros(), 0.0), |(s, t), (i, w)| {
        (s + cx.map.areas[i].centroid.coords * w, t + w)
    });
    (total > 0.0 && total.is_finite()).then(|| sum / total)
}

impl Spatial for Inward {
    fn kind(&self) -> StepKind {
        StepKind::Relation(if self.outer { &OUTER } else { &INNER })
    }

    fn declared(&self) -> Declared {
        Declared {
            phrases: &["relations", "directions"],
            params: &["support_cutoff", "max_support"],
        }
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let (side, note) = self.side.as_ref().map_err(Clone::clone)?;
        let mut spread = side.apply(cx, landmarks)?;
        spread.note = Some(match spread.note.take() {
            Some(n) => format!("{note}; {n}"),
            None => note.clone(),
        });
        // The middle is read from the plan's shape, not from anything the map says: a person
        // who means another courtyard, or a floor drawn in part, reads another side. So the
        // answer asks rather than goes.
        spread.doubt.get_or_insert_with(|| {
            "which side faces the middle of the floor is read from the plan's shape".into()
        });
        Ok(spread)
    }
}
