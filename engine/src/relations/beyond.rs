//! "the first room past the kitchen", "just beyond elbert": on the far side of the landmark as
//! seen from where the robot is. The direction is the one from the robot (its pose, else its
//! area `--from`, else the map's start) to the landmark's strong support, and the update is the
//! directional one (Eq. 13) in that direction. With no robot position but a direction of travel
//! in the phrase ("..., going east"), the directional one in that direction ([`AlongTravel`]);
//! with neither, the phrase stays the proximity it is declared as in RON.

use super::facing::compass;
use super::{Context, Declared, Directional, Spatial, Spread};
use crate::belief::Belief;
use crate::map::geometry::P2;
use crate::result::StepKind;

const RON: Declared = Declared {
    phrases: &["beyond", "proximity"],
    params: &["directional_spread", "directional_sharpness"],
};

pub(crate) struct Beyond {
    /// Where the robot is, map metres.
    pub from: P2,
    /// The tighteners' factor ("just past").
    pub tight: f64,
}

impl Spatial for Beyond {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        RON
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let landmark = super::first(landmarks)?;
        let at = super::support_centre(cx.map, cx.p.max_support, landmark)
            .ok_or(super::NO_AREA)?
            .coords;
        let v = at - self.from.coords;
        if v.norm() < 1e-6 {
            return Err("the robot is at the landmark: past it in which direction?".into());
        }
        let map_deg = v.y.atan2(v.x).to_degrees();
        let dir = Directional {
            angle: compass(cx.map, map_deg),
            tight: self.tight,
        };
        let s = dir.apply(cx, landmarks)?;
        let seen = format!(
            "frame: robot approach; beyond the landmark as seen from ({:.1}, {:.1}), {:.0} deg in the map frame",
            self.from.x,
            self.from.y,
            map_deg.rem_euclid(360.0)
        );
        Ok(s.framed(seen))
    }
}

/// "the first room past the kitchen, going east" with no robot position: the far side of the
/// landmark in the direction of travel the phrase names.
pub(crate) struct AlongTravel {
    /// Compass degrees of the direction of travel.
    pub angle: f64,
    pub tight: f64,
}

impl Spatial for AlongTravel {
    fn kind(&self) -> StepKind {
        StepKind::Directional
    }

    fn declared(&self) -> Declared {
        Declared {
            phrases: &["beyond", "travel"],
            params: RON.params,
        }
    }

    fn apply(&self, cx: &Context, landmarks: &[&Belief]) -> Result<Spread, String> {
        let dir = Directional {
            angle: self.angle,
            tight: self.tight,
        };
        let s = dir.apply(cx, landmarks)?;
        let seen = format!(
            "frame: direction of travel; beyond the landmark going {:.0} deg",
            self.angle.rem_euclid(360.0)
        );
        Ok(s.framed(seen))
    }
}
