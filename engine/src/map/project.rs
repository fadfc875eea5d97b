//! WGS84 longitude/latitude to local metres, for the loaders of geographic formats (GeoJSON,
//! IMDF, OSM).
//!
//! Buildings span at most a few hundred metres, so an equirectangular projection on the plane
//! tangent at an origin is accurate to millimetres there and needs no projection library:
//! `x = R·cos(lat0)·(lon − lon0)`, `y = R·(lat − lat0)` with angles in radians, north = +y.
//!
//! The little planar geometry the loaders do on projected rings (areas, point in ring, which
//! two areas a door line joins) lives here too, so that the loaders need no geometry crate.
#![allow(clippy::result_large_err)] // MapError carries the file text for miette (error.rs)

use super::error::MapError;
use super::raw::Pt;

/// Mean Earth radius (IUGG), metres.
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// A local tangent-plane projection about a fixed origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projector {
    lon0: f64,
    lat0: f64,
    /// Metres per degree, cached because every vertex of a map goes through `project`.
    mx: f64,
    my: f64,
}

impl Projector {
    /// A projector about `(origin_lon, origin_lat)` in degrees.
    pub fn new(origin_lon: f64, origin_lat: f64) -> Result<Self, MapError> {
        check_lon_lat(origin_lon, origin_lat, "the projection origin")?;
        let my = EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
        Ok(Projector {
            lon0: origin_lon,
            lat0: origin_lat,
            mx: my * origin_lat.to_radians().cos(),
            my,
        })
    }

    /// A projector about the mean of `points` (`(lon, lat)` pairs in degrees).
    ///
    /// Longitudes are averaged as offsets from the first point, so a building straddling the
    /// antimeridian gets an origin inside it rather than on the other side of the globe.
    pub fn from_points<I>(points: I) -> Result<Self, MapError>
    where
        I: IntoIterator<Item = (f64, f64)>,
    {
        let mut first: Option<f64> = None;
        let (mut sum_dlon, mut sum_lat, mut n) = (0.0, 0.0, 0usize);
        for (lon, lat) in points {
            check_lon_lat(lon, lat, "a map coordinate")?;
            let base = *first.get_or_insert(lon);
            sum_dlon += wrap_degrees(lon - base);
            sum_lat += lat;
            n += 1;
        }
        let Some(base) = first else {
            return Err(MapError::invalid(
                "the map has no coordinates to centre the projection on",
                Some("add at least one polygon area to the map".into()),
            ));
        };
        let lon0 = wrap_degrees(base + sum_dlon / n as f64);
        Projector::new(lon0, sum_lat / n as f64)
    }

    /// The origin as `(lon, lat)` in degrees.
    pub fn origin(&self) -> (f64, f64) {
        (self.lon0, self.lat0)
    }

    /// Projects a coordinate already known to be valid (see [`check_lon_lat`]).
    pub fn project(&self, lon: f64, lat: f64) -> Pt {
        (
            self.mx * wrap_degrees(lon - self.lon0),
            self.my * (lat - self.lat0),
        )
    }

    /// The inverse of [`Projector::project`]: map metres back to `(lon, lat)` in degrees.
    pub fn unproject(&self, x: f64, y: f64) -> (f64, f64) {
        (
            wrap_degrees(self.lon0 + x / self.mx),
            self.lat0 + y / self.my,
        )
    }

    /// Checks then projects; `what` names the coordinate's owner in the error ("feature 3").
    pub fn try_project(&self, lon: f64, lat: f64, what: &str) -> Result<Pt, MapError> {
        check_lon_lat(lon, lat, what)?;
        Ok(self.project(lon, lat))
    }
}

/// Rejects non-finite and out-of-range WGS84 coordinates; `what` says whose coordinate it is.
pub fn check_lon_lat(lon: f64, lat: f64, what: &str) -> Result<(), MapError> {
    let problem = if !lon.is_finite() || !lat.is_finite() {
        "is not a finite number"
    } else if !(-90.0..=90.0).contains(&lat) {
        "has a latitude outside [-90, 90]"
    } else if !(-180.0..=180.0).contains(&lon) {
        "has a longitude outside [-180, 180]"
    } else {
        return Ok(());
    };
    let help = if lat.abs() > 90.0 && lon.abs() <= 90.0 {
        "the pair looks swapped: positions are written [longitude, latitude]".to_string()
    } else if lon.abs() > 180.0 || lat.abs() > 90.0 {
        "these look like metres, not degrees: write a map already in metres as a `.ron` map"
            .to_string()
    } else {
        "positions are [longitude, latitude] in WGS84 degrees".to_string()
    };
    Err(MapError::invalid(
        format!("coordinate `[{lon}, {lat}]` of {what} {problem}"),
        Some(help),
    ))
}

/// Brings a longitude difference into [-180, 180).
fn wrap_degrees(d: f64) -> f64 {
    (d + 180.0).rem_euclid(360.0) - 180.0
}

// Planar geometry on projected rings, shared by the loaders.

/// Drops repeated consecutive corners and the closing copy of the first corner.
pub(crate) fn clean_ring(points: impl IntoIterator<Item = Pt>) -> Vec<Pt> {
    let mut ring: Vec<Pt> = Vec::new();
    for p in points {
        if ring.last() != Some(&p) {
            ring.push(p);
        }
    }
    while ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    ring
}

/// Signed shoelace area, positive for counter-clockwise rings.
pub(crate) fn ring_area(ring: &[Pt]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum::<f64>()
        / 2.0
}

pub(crate) fn dist(a: Pt, b: Pt) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

/// Even-odd rule point-in-ring test.
pub(crate) fn in_ring(ring: &[Pt], p: Pt) -> bool {
    let mut inside = false;
    let mut j = ring.len().wrapping_sub(1);
    for (i, &a) in ring.iter().enumerate() {
        let b = ring[j];
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < (b.0 - a.0) * (p.1 - a.1) / (b.1 - a.1) + a.0 {
            inside = !inside;
        }
        j = i;
    }
    inside
}

pub(crate) fn ring_distance(ring: &[Pt], p: Pt) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| segment_distance(p, ring[i], ring[(i + 1) % n]))
        .fold(f64::MAX, f64::min)
}

pub(crate) fn segment_distance(p: Pt, a: Pt, b: Pt) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 == 0.0 {
        0.0
    } else {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    };
    dist(p, (a.0 + t * dx, a.1 + t * dy))
}

/// A projected area outline: outer rings (the polygon and its parts) and holes.
pub(crate) struct Outline {
    pub outers: Vec<Vec<Pt>>,
    pub holes: Vec<Vec<Pt>>,
    size: f64,
}

impl Outline {
    pub(crate) fn new(outers: Vec<Vec<Pt>>, holes: Vec<Vec<Pt>>) -> Self {
        let size = outers.iter().map(|r| ring_area(r).abs()).sum::<f64>()
            - holes.iter().map(|r| ring_area(r).abs()).sum::<f64>();
        Outline {
            outers,
            holes,
            size,
        }
    }

    fn contains(&self, p: Pt) -> bool {
        self.outers.iter().any(|r| in_ring(r, p)) && !self.holes.iter().any(|r| in_ring(r, p))
    }

    fn gap(&self, p: Pt) -> f64 {
        let rings = self.outers.iter().chain(&self.holes);
        rings.map(|r| ring_distance(r, p)).fold(f64::MAX, f64::min)
    }
}

/// The two outlines a short line (a door) joins, as indices into `outlines`: the smallest
/// outline just either side of its middle, since rooms are often drawn on top of the corridor
/// around them; failing that, the outlines whose boundary passes within `tolerance` of it.
pub(crate) fn joined_by(
    line: &[Pt],
    outlines: &[Outline],
    tolerance: f64,
) -> Option<(usize, usize)> {
    let (first, last) = (*line.first()?, *line.last()?);
    let mid = ((first.0 + last.0) / 2.0, (first.1 + last.1) / 2.0);
    let (dx, dy) = (last.0 - first.0, last.1 - first.1);
    let len = dx.hypot(dy);
    let mut ends: Vec<usize> = Vec::new();
    for side in [1.0, -1.0].into_iter().filter(|_| len > 0.0) {
        let shift = side * tolerance / len;
        let probe = (mid.0 - dy * shift, mid.1 + dx * shift);
        let inside = (0..outlines.len()).filter(|&i| outlines[i].contains(probe));
        let smallest = inside.min_by(|&a, &b| outlines[a].size.total_cmp(&outlines[b].size));
        ends.extend(smallest.filter(|a| !ends.contains(a)));
    }
    if ends.len() < 2 {
        let mut near: Vec<(f64, usize)> = outlines.iter().map(|o| o.gap(mid)).zip(0..).collect();
        near.retain(|&(d, i)| d <= tolerance && !ends.contains(&i));
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        ends.extend(near.into_iter().map(|(_, i)| i).take(2 - ends.len()));
    }
    match ends[..] {
        [a, b] => Some((a, b)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn origin_projects_to_zero_and_north_is_up() {
        let p = Projector::new(30.0, 60.0).expect("valid origin");
        assert_eq!(p.project(30.0, 60.0), (0.0, 0.0));
        let (x, y) = p.project(30.0, 60.001);
        assert!(x.abs() < 1e-9);
        assert!(
            (y - 111.195).abs() < 0.01,
            "1 mdeg of latitude is ~111 m, got {y}"
        );
        let (x, _) = p.project(30.001, 60.0);
        // cos(60°) = 0.5: a degree of longitude is half as long as at the equator.
        assert!((x - 55.597).abs() < 0.01, "got {x}");
    }

    #[test]
    fn unproject_inverts_project() {
        let p = Projector::new(-122.4, 37.8).expect("valid origin");
        let (x, y) = p.project(-122.4012, 37.8007);
        let (lon, lat) = p.unproject(x, y);
        assert!((lon + 122.4012).abs() < 1e-12 && (lat - 37.8007).abs() < 1e-12);
        let q = Projector::new(179.9999, 0.0).expect("valid origin");
        let (x, y) = q.project(-179.9999, 0.0);
        let (lon, _) = q.unproject(x, y);
        assert!(
            (lon + 179.9999).abs() < 1e-9,
            "wraps across the antimeridian: {lon}"
        );
    }

    #[test]
    fn from_points_uses_the_mean() {
        let p = Projector::from_points([(10.0, 40.0), (10.002, 40.002)]).expect("points");
        let (lon, lat) = p.origin();
        assert!((lon - 10.001).abs() < 1e-12 && (lat - 40.001).abs() < 1e-12);
    }

    #[test]
    fn antimeridian_mean_stays_local() {
        let p = Projector::from_points([(179.9999, 0.0), (-179.9999, 0.0)]).expect("points");
        let (x, _) = p.project(-179.9999, 0.0);
        assert!(
            x.abs() < 20.0,
            "both sides of the antimeridian are metres apart, got {x}"
        );
    }

    #[test]
    fn rejects_bad_coordinates() {
        assert!(Projector::new(f64::NAN, 0.0).is_err());
        assert!(Projector::new(0.0, 91.0).is_err());
        assert!(Projector::from_points(std::iter::empty()).is_err());
        let err = check_lon_lat(12.0, 95.0, "feature 2").expect_err("out of range");
        let text = err.to_string();
        assert!(
            text.contains("`[12, 95]`") && text.contains("feature 2"),
            "{text}"
        );
        let err = check_lon_lat(1200.0, 3400.0, "feature 0").expect_err("metres");
        assert!(format!("{err:?}").contains("metres"));
    }

    #[test]
    fn doors_join_the_outlines_either_side() {
        let square = |x: f64| {
            Outline::new(
                vec![vec![(x, 0.0), (x + 1.0, 0.0), (x + 1.0, 1.0), (x, 1.0)]],
                vec![],
            )
        };
        let units = [square(0.0), square(1.0), square(5.0)];
        assert_eq!(
            joined_by(&[(1.0, 0.2), (1.0, 0.8)], &units, 0.3),
            Some((0, 1))
        );
        assert_eq!(
            joined_by(&[(5.5, 0.0), (5.6, 0.0)], &units, 0.3),
            None,
            "one outline"
        );
        assert_eq!(
            joined_by(&[(1.0, 0.5), (1.0, 0.5)], &units, 0.3),
            Some((0, 1)),
            "a point"
        );
        // A room drawn on top of a bigger corridor: the room wins on its side.
        let corridor = Outline::new(
            vec![vec![(-5.0, -5.0), (5.0, -5.0), (5.0, 5.0), (-5.0, 5.0)]],
            vec![],
        );
        let room = square(0.0);
        assert_eq!(
            joined_by(&[(0.2, 0.0), (0.8, 0.0)], &[corridor, room], 0.3),
            Some((1, 0))
        );
    }
}
