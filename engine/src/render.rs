//! An SVG picture of a grounding: each area of the goal's level filled by its belief mass (the
//! heatmap), the goal marked, the plan drawn, every area labelled by id. For auditors and for
//! checking a map by eye; no dependency, plain SVG 1.1.

use std::fmt::Write;

use crate::map::{geometry::P2, Map};
use crate::result::Grounding;

/// Renders `g` on `map` (or just the map when `g` is `None`), `width` pixels wide.
pub fn svg(map: &Map, g: Option<&Grounding>, width: f64) -> String {
    let goal = g
        .and_then(|g| g.goal.as_ref())
        .and_then(|goal| map.index_of(&goal.id));
    // One floor at a time: the goal's, else the first area's.
    let level = goal
        .map(|i| map.areas[i].level.clone())
        .unwrap_or_else(|| map.areas[0].level.clone());
    let on_level: Vec<usize> = (0..map.len())
        .filter(|&i| map.areas[i].level == level)
        .collect();
    let (mut lo, mut hi) = (map.areas[on_level[0]].lo, map.areas[on_level[0]].hi);
    for &i in &on_level {
        lo = lo.inf(&map.areas[i].lo);
        hi = hi.sup(&map.areas[i].hi);
    }
    let pad = 1.0;
    let span = (hi.x - lo.x).max(hi.y - lo.y).max(1e-6) + 2.0 * pad;
    let scale = width / span;
    let height = ((hi.y - lo.y) + 2.0 * pad) * scale;
    // Map metres to pixels: y grows down in SVG.
    let px = |p: &P2| ((p.x - lo.x + pad) * scale, (hi.y - p.y + pad) * scale);
    let mass: Vec<f64> = {
        let mut m = vec![0.0; map.len()];
        for &(i, p) in g.map(|g| g.belief.as_slice()).unwrap_or(&[]) {
            m[i] = p;
        }
        m
    };
    let top = on_level.iter().map(|&i| mass[i]).fold(0.0, f64::max);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}" font-family="sans-serif">"#
    );
    let title = g.map(|g| g.input.as_str()).unwrap_or(map.name.as_str());
    let _ = writeln!(s, "<title>{}</title>", escape(title));
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    for &i in &on_level {
        let a = &map.areas[i];
        // Heat: white to red by the square root of the relative mass, so small masses show.
        let t = if top > 0.0 {
            (mass[i] / top).sqrt()
        } else {
            0.0
        };
        let (r, gr, b) = (255.0, 255.0 - 200.0 * t, 255.0 - 215.0 * t);
        let stroke = if Some(i) == goal {
            "black\" stroke-width=\"3"
        } else {
            "#555\" stroke-width=\"0.7"
        };
        let mut d = String::new();
        for shape in &a.shapes {
            for ring in std::iter::once(&shape.outer).chain(&shape.holes) {
                for (k, p) in ring.iter().enumerate() {
                    let (x, y) = px(p);
                    let _ = write!(d, "{}{x:.1},{y:.1} ", if k == 0 { "M" } else { "L" });
                }
                d.push_str("Z ");
            }
        }
        let _ = writeln!(
            s,
            r#"<path d="{d}" fill="rgb({r:.0},{gr:.0},{b:.0})" fill-rule="evenodd" stroke="{stroke}"><title>{} p={:.4}</title></path>"#,
            escape(&a.label()),
            mass[i]
        );
    }
    for &i in &on_level {
        let (x, y) = px(&map.areas[i].centroid);
        let _ = writeln!(
            s,
            r##"<text x="{x:.1}" y="{y:.1}" font-size="9" text-anchor="middle" fill="#222">{}</text>"##,
            escape(&map.areas[i].id)
        );
    }
    if let Some(plan) = g.and_then(|g| g.plan.as_ref()) {
        let pts: Vec<String> = plan
            .waypoints
            .iter()
            .map(|w| px(&P2::new(w[0], w[1])))
            .map(|(x, y)| format!("{x:.1},{y:.1}"))
            .collect();
        let _ = writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#1f77b4" stroke-width="2.5" stroke-dasharray="6 3"/>"##,
            pts.join(" ")
        );
    }
    if let Some(goal) = g.and_then(|g| g.goal.as_ref()) {
        let (x, y) = px(&P2::new(goal.point[0], goal.point[1]));
        let _ = writeln!(
            s,
            r##"<circle cx="{x:.1}" cy="{y:.1}" r="6" fill="#2ca02c" stroke="black"><title>goal {}</title></circle>"##,
            escape(&goal.label)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
