//! "the last room before you reach the lobby", "the office just before the kitchen": on the
//! near side of the landmark as seen from where the robot is (its pose, else its area `--from`,
//! else the map's start), counted from the landmark: the counted step of `counted.rs` in the
//! direction from the landmark's strong support to the robot, `n = |ordinal|` for "the last"
//! (1) or "the next-to-last" (2), else 1. With no robot position there is no near side: the
//! counted step on each of the four sides is taken, so the rest of the phrase may pick one
//! ("the last classroom on the south side before the east stairs", with the stairs at the end
//! of the row), and the part is reported as a guess, so the answer asks.

use super::facing::compass;
use super::{Context, Counted, Declared, Spatial, Spread};
use crate::belief::Belief;
use crate::map::geometry::P2;
use crate::result::StepKind;

pub(crate) const RON: Declared = Declared {
    phrases: &["before"],
    params: &["directional_spread", "uncounted_categories", "max_support"],
};

pub(crate) struct Before {
    /// Where the robot is, map metres; `None` when unknown.
    pub from: Option<P2>,
    /// The direction of travel the phrase names ("going east"), compass degrees: with no
    /// robot position, before X is X's side it comes from.
    pub heading: Option<f64>,
    /// Which one before the landmark, from 1 (the last one before it).
    pub n: usize,
}

impl Spatial for Before {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let Some(from) = self.from else {
            if let Some(heading) = self.heading {
                let counted = Counted {
                    angle: heading + 180.0,
                    n: self.n,
                    like: None,
                };
                let seen = format!("frame: direction of travel, {heading:.0} deg");
                return Ok(counted.apply(cx, landmarks)?.framed(seen));
            }
            return self.either_side(cx, landmarks);
        };
        let at = super::support_centre(cx.map, cx.p.max_support, landmark)
            .ok_or(super::NO_AREA)?
            .coords;
        let v = from.coords - at;
        if v.norm() < 1e-6 {
            return Err("the robot is at the landmark: before it from which side?".into());
        }
        let map_deg = v.y.atan2(v.x).to_degrees();
        let counted = Counted {
            angle: compass(cx.map, map_deg),
            n: self.n,
            like: None,
        };
        let s = counted.apply(cx, landmarks)?;
        let seen = format!(
            "frame: robot approach; number {} before the landmark coming from ({:.1}, {:.1}), {:.0} deg in the map frame",
            self.n,
            from.x,
            from.y,
            map_deg.rem_euclid(360.0)
        );
        Ok(s.framed(seen))
    }
}

impl Before {
    /// With no robot position: the `n`-th area on every side of the landmark, each as likely.
    fn either_side(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        const WHERE: &str = "before it coming from where? give --from or the robot's pose (--at)";
        let mut w = vec![0.0f64; cx.map.len()];
        for angle in [0.0, 90.0, 180.0, 270.0] {
            let counted = Counted {
                angle,
                n: self.n,
                like: None,
            };
            if let Ok(s) = counted.apply(cx, landmarks) {
                for (x, y) in w.iter_mut().zip(&s.b.w) {
                    *x = x.max(*y);
                }
            }
        }
        if w.iter().all(|x| *x <= 0.0) {
            return Err(WHERE.into());
        }
        let note = format!(
            "frame: none (no robot position); number {} from the landmark on each side",
            self.n
        );
        let mut s = Spread::noted(w, note)?;
        s.doubt = Some(format!("{WHERE}: read as on either side of it"));
        Ok(s)
    }
}
