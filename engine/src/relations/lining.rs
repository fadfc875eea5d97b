//! "the fourth room on the south side of corridor F10", "the rooms on the east side of the
//! hallway": a side of a corridor is the row that lines it on that side. The side's directional
//! belief ([`Directional`], the half-plane beyond the corridor) is kept to what borders the
//! corridor ([`On`]: a door onto it, or a shared wall); areas on that side that do not line it
//! (behind the row, or past the corridor's end) keep a small share, `LINING_FLOOR`, so a place
//! that only lies that way is still found when nothing lines the corridor there.

use super::{Context, Declared, Directional, On, Spatial, Spread};
use crate::belief::Belief;
use crate::result::StepKind;

/// The weight, relative to the row, of what lies on the side without lining the corridor: below
/// `support_cutoff` (0.02), so no later step spreads from it or counts it ("the last room at the
/// east end of the row on the south side of F10"), and above 0, to answer when no row exists.
const LINING_FLOOR: f64 = 0.01;

pub(crate) struct Lining {
    /// Compass degrees counter-clockwise from east, north at 90.
    pub angle: f64,
    /// The tighteners' factor.
    pub tight: f64,
}

impl Spatial for Lining {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        super::directional::RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let side = Directional {
            angle: self.angle,
            tight: self.tight,
        }
        .apply(cx, landmarks)?;
        let on = On {
            tight: self.tight,
            side: false,
        }
        .apply(cx, landmarks)?;
        let top = on.b.max();
        if top <= 0.0 {
            return Ok(side);
        }
        let w: Vec<f64> = side
            .b
            .w
            .iter()
            .zip(&on.b.w)
            .map(|(&s, &o)| s * (LINING_FLOOR + (1.0 - LINING_FLOOR) * o / top))
            .collect();
        let mut out = Spread::of(w)?;
        let note = side.note.map_or_else(String::new, |n| format!("{n}; "));
        out.note = Some(format!("{note}kept to the row that lines the corridor"));
        Ok(out)
    }
}
