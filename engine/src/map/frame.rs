//! The robot's own map frame: how map metres land in the SLAM map a robot localises in
//! (`--robot-frame`, a map file's `robot_frame`), read and checked here so a map can carry one.

use std::path::Path;

use miette::{Diagnostic, NamedSource, SourceSpan};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::map::geometry::P2;

/// Map metres to robot-frame metres: `robot = scale · R(rotation_deg) · map + translation`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Transform {
    /// Where the map's `(0, 0)` lands in the robot frame, metres.
    #[serde(default)]
    pub translation: (f64, f64),
    /// Counter-clockwise rotation of the map's axes in the robot frame, degrees.
    #[serde(default)]
    pub rotation_deg: f64,
    /// Robot-frame metres per map metre (1 unless the map was drawn to another scale).
    #[serde(default = "one")]
    pub scale: f64,
}

/// Largest translation accepted, metres: a quarter of the Earth's circumference, far beyond
/// any SLAM map, and small enough that poses stay exact to the millimetre in f64.
pub const MAX_TRANSLATION_M: f64 = 1e7;
/// Largest rotation accepted, degrees (ten turns: a larger number is a unit mix-up).
pub const MAX_ROTATION_DEG: f64 = 3600.0;
/// Scale bounds: a map drawn in micrometres or in thousands of kilometres is a mistake, and
/// outside them a pose over- or underflows.
pub const MIN_SCALE: f64 = 1e-6;
pub const MAX_SCALE: f64 = 1e6;

fn one() -> f64 {
    1.0
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            translation: (0.0, 0.0),
            rotation_deg: 0.0,
            scale: 1.0,
        }
    }
}

/// A transform that cannot be used.
#[derive(Debug, Error, Diagnostic)]
pub enum PoseError {
    #[error("cannot read the robot frame file `{path}`: {source}")]
    #[diagnostic(
        code(beliefnav::pose::io),
        help("check the path given to --robot-frame-file")
    )]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("robot frame file `{path}` is not valid {format}: {message}")]
    #[diagnostic(
        code(beliefnav::pose::syntax),
        help("write it as (translation: (x, y), rotation_deg: 0.0, scale: 1.0) in RON, or {{\"translation\": [x, y], \"rotation_deg\": 0, \"scale\": 1}} in JSON")
    )]
    Syntax {
        path: String,
        format: &'static str,
        message: String,
        #[source_code]
        src: NamedSource<String>,
        #[label("here")]
        span: SourceSpan,
    },
    #[error("invalid robot frame `{given}`: {message}")]
    #[diagnostic(code(beliefnav::pose::invalid))]
    Invalid {
        given: String,
        message: String,
        #[help]
        help: String,
    },
}

impl Transform {
    /// Parses the `--robot-frame` flag: `TX,TY[,ROTATION_DEG[,SCALE]]`.
    pub fn parse(text: &str) -> Result<Transform, PoseError> {
        let invalid = |message: String| PoseError::Invalid {
            given: text.to_string(),
            message,
            help: "give TX,TY[,ROTATION_DEG[,SCALE]], e.g. `12.5,-3,90` or `0,0,0,0.05`".into(),
        };
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if !(2..=4).contains(&parts.len()) {
            return Err(invalid(format!(
                "expected 2 to 4 comma-separated numbers, found {}",
                parts.len()
            )));
        }
        let mut v = [0.0, 0.0, 0.0, 1.0];
        for (k, p) in parts.iter().enumerate() {
            v[k] = p
                .parse()
                .map_err(|_| invalid(format!("`{p}` is not a number")))?;
        }
        Transform {
            translation: (v[0], v[1]),
            rotation_deg: v[2],
            scale: v[3],
        }
        .checked(text)
    }

    /// Reads a transform from a `.ron` or `.json` file.
    pub fn load(path: &Path) -> Result<Transform, PoseError> {
        let name = path.display().to_string();
        // A transform is a few numbers: 1 MiB is plenty, and a stream is refused.
        let text =
            crate::limits::read_regular_text(path, 1 << 20).map_err(|source| PoseError::Io {
                path: name.clone(),
                source,
            })?;
        let json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let t: Transform = if json {
            serde_json::from_str(&text).map_err(|e| {
                let offset = crate::rules::offset_of(&text, e.line(), e.column());
                syntax(&name, "JSON", e.to_string(), &text, offset)
            })?
        } else {
            ron::from_str(&text).map_err(|e| {
                let offset = crate::rules::offset_of(&text, e.span.start.line, e.span.start.col);
                let message = format!("{} (at {}:{})", e.code, e.span.start.line, e.span.start.col);
                syntax(&name, "RON", message, &text, offset)
            })?
        };
        t.checked(&name)
    }

    /// The transform, when its numbers are finite and of sane size: a translation within
    /// [`MAX_TRANSLATION_M`], a rotation within [`MAX_ROTATION_DEG`], a scale within
    /// [`MIN_SCALE`]..=[`MAX_SCALE`]. Finite is not enough: `1e308` as a translation or `1e-320`
    /// as a scale overflows to infinity in the first pose, which JSON then writes as `null`.
    pub fn checked(self, given: &str) -> Result<Transform, PoseError> {
        let (tx, ty) = self.translation;
        let problem = if ![tx, ty, self.rotation_deg, self.scale]
            .iter()
            .all(|x| x.is_finite())
        {
            "every number must be finite".to_string()
        } else if tx.abs() > MAX_TRANSLATION_M || ty.abs() > MAX_TRANSLATION_M {
            format!(
                "the translation ({tx}, {ty}) is more than {MAX_TRANSLATION_M:e} m from the origin"
            )
        } else if self.rotation_deg.abs() > MAX_ROTATION_DEG {
            format!(
                "the rotation {} is more than {MAX_ROTATION_DEG} degrees",
                self.rotation_deg
            )
        } else if self.scale <= 0.0 {
            "the scale must be greater than 0".to_string()
        } else if !(MIN_SCALE..=MAX_SCALE).contains(&self.scale) {
            format!(
                "the scale {} is outside {MIN_SCALE:e} to {MAX_SCALE:e}",
                self.scale
            )
        } else {
            return Ok(self);
        };
        Err(PoseError::Invalid {
            given: given.to_string(),
            message: problem,
            help: format!(
                "translation in metres (at most {MAX_TRANSLATION_M:e}), rotation in degrees (at most {MAX_ROTATION_DEG}), scale from {MIN_SCALE:e} to {MAX_SCALE:e} (1 for the same metres)"
            ),
        })
    }

    /// A map point in the robot frame.
    pub fn apply(&self, p: P2) -> P2 {
        let (s, c) = self.rotation_deg.to_radians().sin_cos();
        P2::new(
            self.scale * (c * p.x - s * p.y) + self.translation.0,
            self.scale * (s * p.x + c * p.y) + self.translation.1,
        )
    }

    /// A robot-frame point back in map metres.
    pub fn invert(&self, p: P2) -> P2 {
        let (s, c) = self.rotation_deg.to_radians().sin_cos();
        let (x, y) = (
            (p.x - self.translation.0) / self.scale,
            (p.y - self.translation.1) / self.scale,
        );
        P2::new(c * x + s * y, -s * x + c * y)
    }
}

fn syntax(name: &str, format: &'static str, message: String, text: &str, at: usize) -> PoseError {
    PoseError::Syntax {
        path: name.to_string(),
        format,
        message,
        src: NamedSource::new(name, text.to_string()),
        span: (at, 1).into(),
    }
}
