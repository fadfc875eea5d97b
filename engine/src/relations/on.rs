//! "the office on the north corridor", "the phone room off the hallway", "along the main
//! corridor" (RON `on_corridor`): what lies on a corridor is what opens onto it.
//!
//! When the landmark's best area is a corridor (`corridor_categories`), each area `j` bordering a
//! corridor area `i` of the support gets `max_i L(i)/max L * (1 if a door joins them, else
//! on_wall_weight)`; the corridor's own areas are not on it. A landmark that is no corridor ("along
//! the west wing") reads as proximity, as these words did before they had a rule of their own;
//! a side with no head of its own ("along the east side of the east wing") as containment.

use std::collections::HashSet;

use super::opens::{door_source, doors_at};
use super::{Containment, Context, Declared, Proximity, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["on_corridor", "tighteners"],
    params: &[
        "on_wall_weight",
        "corridor_categories",
        "support_cutoff",
        "max_support",
    ],
};

pub(crate) struct On {
    /// The tighteners' factor, for the proximity reading ("right along the west wing").
    pub tight: f64,
    /// The landmark is a side with no head of its own ("along the east side of the east wing"):
    /// the place is in it, as with "in".
    pub side: bool,
}

impl Spatial for On {
    fn kind(&self) -> StepKind {
        StepKind::On
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        if self.side {
            let within = Containment { tight: self.tight }.apply(cx, landmarks)?;
            return Spread::with(within.b, "a side: the areas in it".into());
        }
        if landmark.group {
            // "the office on the top row": a row is the areas of it, not what opens onto it.
            let within = Containment { tight: self.tight }.apply(cx, landmarks)?;
            return Spread::with(within.b, "a group: the areas in it".into());
        }
        let support = cx.support(landmark);
        let corridors: Vec<(usize, f64)> = support
            .iter()
            .copied()
            .filter(|&(i, _)| cx.is_corridor(i))
            .collect();
        if support.first().is_none_or(|&(i, _)| !cx.is_corridor(i)) {
            let near = Proximity { spread: self.tight }.apply(cx, landmarks)?;
            let note = format!("{} is no corridor: near it", cx.label(support[0].0));
            return Spread::with(near.b, note);
        }
        let ends: HashSet<usize> = corridors.iter().map(|s| s.0).collect();
        let doors = doors_at(cx, &ends);
        let lmax = corridors.iter().map(|s| s.1).fold(0.0, f64::max);
        let mut out = vec![0.0f64; cx.map.len()];
        for &(i, li) in &corridors {
            for &(j, _, _) in &cx.map.touching[i] {
                let door = doors.contains(&(i, j));
                let w = if door { 1.0 } else { cx.p.on_wall_weight };
                out[j] = out[j].max(li / lmax * w);
            }
            // A door listed between areas that share no wall (a map's own door list) counts too.
            for &(a, b) in &doors {
                if a == i {
                    out[b] = out[b].max(li / lmax);
                }
            }
        }
        cx.exclude_support(&mut out, landmark);
        let n = out.iter().filter(|&&x| x > 0.0).count();
        let note = format!(
            "the {n} areas along {}{}",
            cx.label(corridors[0].0),
            door_source(cx)
        );
        Spread::noted(out, note)
    }
}
