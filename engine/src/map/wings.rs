//! The wings of a building: its straight arms, as a person reading the plan names them ("the
//! west wing", "the north end of the east wing", "the east side of the east wing").
//!
//! No map draws a wing as an area, and its rooms are not the ones farthest west: the rooms of
//! a west wing running north-south reach east as far as the main corridor meets it. A wing is
//! read from the shape of the floor instead, in four steps:
//!
//! 1. The level is sampled on a grid laid in the plan's frame (`Grid`).
//! 2. Each cell takes the mean direction of the chords through it, each counted by its shorter
//!    half, when those directions agree (`runs`): in an arm the chords that run on both sides
//!    of a cell run along the arm; where arms cross, or in a hall as wide as it is long, they
//!    disagree, and the cell takes the run of the nearest cell that is clear.
//! 3. Cells running one way are grouped, each group grown from its clearest cell (`groups`);
//!    neighbouring groups alike in direction merge (`join_alike`), the two halves of an arm
//!    that another crosses merge again (`join_across`), the ends of an arm that lie in line
//!    with another arm go to it (`give_ends`), and groups that are small, stubby or do not
//!    stick out of their neighbour join the neighbour they border most.
//! 4. Each area belongs to the group of most of its cells (`Wings::add_level`).
//!
//! A plain rectangle is one run and so has no wings; a U-shaped building has three. The
//! reading is rough where a block stands across the end of a long corridor (the corridor's
//! chords cut it), so the evaluator reports a wing reading as a guess.
//!
//! It is computed on first use (`Map::wings`): most commands never name a wing.

use std::collections::{BTreeMap, VecDeque};

use super::geometry::P2;
use super::Map;

/// At most this many grid cells over the whole map, shared among its levels (but at least
/// `MIN_LEVEL_CELLS` each): the cell grows on larger plans, so the cost stays some tens of
/// milliseconds for a level, and bounded for a map of a hundred.
const MAX_CELLS: f64 = 20_000.0;
const MIN_LEVEL_CELLS: f64 = 2_000.0;
/// At most this many cells along either side, so that no chord is longer (a plan drawn as a
/// thin line would otherwise have a grid as long as the line).
const MAX_SIDE: f64 = 400.0;
/// A chord is followed at most this many cells each way: an arm this long is long, whatever
/// lies beyond.
const MAX_REACH: usize = 120;
/// The finest cell (metres): finer than a wall's gap only adds cost.
const MIN_CELL: f64 = 0.5;
/// Chord directions sampled over half a turn (7.5 degrees apart).
const ANGLES: usize = 24;
/// How much more a long chord counts than a short one in a cell's direction.
const SHARPNESS: i32 = 4;
/// A cell lies in one run when its chords' directions agree this well (0 to 1).
const CLEAR: f64 = 0.5;
/// Neighbouring cells whose runs differ by at most this much (degrees) run one way.
const SAME_WAY: f64 = 20.0;
/// Cells are read at every `STRIDE`-th cell each way; the cells between take the run of their
/// neighbours, as the cells where two runs cross do.
const STRIDE: usize = 2;
/// A wing is at least this many times longer along its direction than across it.
const ELONGATION: f64 = 1.5;
/// A wing sticks out of the group it meets: it is longer than that group is wide by this.
const STICK_OUT: f64 = 1.3;
/// A run with fewer than this share of the level's cells is no wing of its own: it joins the
/// neighbour it borders most (a bay window, a short stub).
const MIN_SHARE: f64 = 0.04;

/// Each area's wing, and each wing's areas, centre and direction.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Wings {
    /// Wing of each area; `None` for an area the grid did not reach.
    pub of: Vec<Option<usize>>,
    /// Areas of each wing, in map order.
    pub members: Vec<Vec<usize>>,
    /// Floor area of each wing (square metres).
    pub size: Vec<f64>,
    /// Centre of each wing: its areas' centroids weighted by their size.
    pub centre: Vec<P2>,
    /// The direction each wing runs in, degrees in map axes (counter-clockwise from the map's
    /// x axis), in `[0, 180)`.
    pub axis: Vec<f64>,
}

/// One level's floor sampled on a grid: the area at each cell's centre.
struct Grid {
    /// The grid's corner, in the plan's frame (metres east and north).
    lo: P2,
    cell: f64,
    nx: usize,
    ny: usize,
    owner: Vec<Option<usize>>,
    north: nalgebra::Vector2<f64>,
    east: nalgebra::Vector2<f64>,
}

impl Grid {
    fn new(map: &Map, areas: &[usize], budget: f64) -> Grid {
        // The grid is laid in the plan's own frame (north up), so that a map turned with its
        // north gives the same grid and the same wings.
        let (north, east) = (map.north, nalgebra::Vector2::new(map.north.y, -map.north.x));
        let to_frame = |p: &P2| P2::new(p.coords.dot(&east), p.coords.dot(&north));
        let bounds = |i: usize| {
            let pts = map.areas[i]
                .shapes
                .iter()
                .flat_map(|s| s.outer.iter())
                .map(to_frame);
            pts.fold(
                (
                    P2::new(f64::INFINITY, f64::INFINITY),
                    P2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
                ),
                |(l, h), p| (l.inf(&p), h.sup(&p)),
            )
        };
        let boxes: Vec<(P2, P2)> = areas.iter().map(|&i| bounds(i)).collect();
        let (mut lo, mut hi) = boxes[0];
        for b in &boxes {
            lo = lo.inf(&b.0);
            hi = hi.sup(&b.1);
        }
        let (w, h) = ((hi.x - lo.x).max(MIN_CELL), (hi.y - lo.y).max(MIN_CELL));
        let cell = (w * h / budget)
            .sqrt()
            .max(w.max(h) / MAX_SIDE)
            .max(MIN_CELL);
        let (nx, ny) = ((w / cell).ceil() as usize, (h / cell).ceil() as usize);
        let mut owner = vec![None; nx * ny];
        for (&i, (alo, ahi)) in areas.iter().zip(&boxes) {
            let a = &map.areas[i];
            let cx = |x: f64| (((x - lo.x) / cell).floor().max(0.0) as usize).min(nx - 1);
            let cy = |y: f64| (((y - lo.y) / cell).floor().max(0.0) as usize).min(ny - 1);
            for y in cy(alo.y)..=cy(ahi.y) {
                for x in cx(alo.x)..=cx(ahi.x) {
                    let (fx, fy) = (
                        lo.x + (x as f64 + 0.5) * cell,
                        lo.y + (y as f64 + 0.5) * cell,
                    );
                    let p = P2::from(east * fx + north * fy);
                    let k = y * nx + x;
                    if owner[k].is_none() && a.shapes.iter().any(|s| s.contains(&p)) {
                        owner[k] = Some(i);
                    }
                }
            }
        }
        Grid {
            lo,
            cell,
            nx,
            ny,
            owner,
            north,
            east,
        }
    }

    /// A map point in grid cells.
    fn cell_of(&self, p: &P2) -> (f64, f64) {
        (
            ((p.coords.dot(&self.east) - self.lo.x) / self.cell).floor(),
            ((p.coords.dot(&self.north) - self.lo.y) / self.cell).floor(),
        )
    }

    /// A direction of the grid (radians from its x axis, east) as degrees in map axes.
    fn map_degrees(&self, t: f64) -> f64 {
        let v = self.east * t.cos() + self.north * t.sin();
        v.y.atan2(v.x).to_degrees().rem_euclid(180.0)
    }

    fn full(&self, x: f64, y: f64) -> bool {
        if x < 0.0 || y < 0.0 {
            return false;
        }
        let (cx, cy) = (x as usize, y as usize);
        cx < self.nx && cy < self.ny && self.owner[cy * self.nx + cx].is_some()
    }

    /// The shorter of the two runs of floor from cell `k` along direction `d` and against it
    /// (in cells), at most `cap`; one empty cell is stepped over, as a wall between two rooms
    /// may leave a gap on the grid. The second run is walked no farther than the first.
    fn half_chord(&self, k: usize, d: (f64, f64), cap: usize) -> usize {
        let (x0, y0) = ((k % self.nx) as f64 + 0.5, (k / self.nx) as f64 + 0.5);
        let walk = |s: f64, cap: usize| {
            let (mut n, mut t) = (0, 1.0);
            while n < cap {
                let (x, y) = (x0 + s * t * d.0, y0 + s * t * d.1);
                if self.full(x, y) {
                    n += 1;
                } else if !self.full(x + s * d.0, y + s * d.1) {
                    break;
                }
                t += 1.0;
            }
            n
        };
        let ahead = walk(1.0, cap);
        walk(-1.0, ahead)
    }

    fn neighbours(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let (x, y) = (k % self.nx, k / self.nx);
        let nx = self.nx;
        [
            (x > 0).then(|| k - 1),
            (x + 1 < nx).then(|| k + 1),
            (y > 0).then(|| k - nx),
            (y + 1 < self.ny).then(|| k + nx),
        ]
        .into_iter()
        .flatten()
        .filter(|&j| self.owner[j].is_some())
    }
}

/// Angle between two undirected directions (radians in `[0, pi)`), in degrees.
fn apart(a: f64, b: f64) -> f64 {
    let d = (a - b).abs().to_degrees() % 180.0;
    d.min(180.0 - d)
}

/// The undirected direction (radians in `[0, pi)`) of a doubled-angle sum `(cos, sin)`.
fn half_angle((c, s): (f64, f64)) -> f64 {
    (0.5 * s.atan2(c)).rem_euclid(std::f64::consts::PI)
}

/// The mean of undirected directions: the half angle of their doubled-angle sum.
fn mean_direction(angles: impl Iterator<Item = f64>) -> f64 {
    half_angle(angles.fold((0.0, 0.0), |(c, s), a| {
        (c + (2.0 * a).cos(), s + (2.0 * a).sin())
    }))
}

/// The run each cell lies in, as a direction (radians): the mean of the directions of the
/// chords through it, each weighted by its length to the power `SHARPNESS` (doubled angles,
/// as directions have no sign). A cell is clear when those directions agree (the resultant
/// is at least `CLEAR` of the weights): in an arm the long chords all run along it; where two
/// arms cross, or in a hall as wide as it is long, they do not, and the cell takes the run of
/// the nearest clear cell (breadth first over the floor). Also how clear each cell is.
fn runs(g: &Grid) -> (Vec<Option<f64>>, Vec<f64>) {
    let dirs: Vec<(f64, f64, f64)> = (0..ANGLES)
        .map(|a| {
            let t = std::f64::consts::PI * a as f64 / ANGLES as f64;
            (t.cos(), t.sin(), t)
        })
        .collect();
    let mut run = vec![None; g.owner.len()];
    let mut clear = vec![0.0; g.owner.len()];
    let mut queue = VecDeque::new();
    let sampled = (0..g.owner.len()).filter(|&k| {
        g.owner[k].is_some()
            && (k % g.nx).is_multiple_of(STRIDE)
            && (k / g.nx).is_multiple_of(STRIDE)
    });
    for k in sampled {
        // A chord counts by its shorter half: a cell lies in the arm that runs on both sides
        // of it. The main corridor ends where it meets a wing, so from the wing's cells its
        // chord runs one way only, and the wing's own chord wins; at the end of a wing the
        // cells are few and join it.
        let len: Vec<f64> = dirs
            .iter()
            .map(|&(x, y, _)| (2 * g.half_chord(k, (x, y), MAX_REACH) + 1) as f64)
            .collect();
        let top = len.iter().copied().fold(1.0, f64::max);
        let (mut c, mut s, mut total) = (0.0, 0.0, 0.0);
        for (l, &(_, _, t)) in len.iter().zip(&dirs) {
            let w = (l / top).powi(SHARPNESS);
            c += w * (2.0 * t).cos();
            s += w * (2.0 * t).sin();
            total += w;
        }
        let agree = (c * c + s * s).sqrt() / total;
        if agree >= CLEAR {
            run[k] = Some(half_angle((c, s)));
            clear[k] = agree;
            queue.push_back(k);
        }
    }
    while let Some(k) = queue.pop_front() {
        for j in g.neighbours(k).collect::<Vec<_>>() {
            if run[j].is_none() {
                run[j] = run[k];
                queue.push_back(j);
            }
        }
    }
    (run, clear)
}

/// Connected groups of cells running the same way, joined and folded into wings (step 3 of
/// the module's reading).
fn groups(g: &Grid, run: &[Option<f64>], clear: &[f64]) -> Vec<Option<usize>> {
    let n = run.len();
    let mut group = vec![None; n];
    let mut ids = 0;
    // Each group grows from its clearest cell and takes the cells running its way: compared
    // with that cell, not with each neighbour, so that directions turning a little at a time
    // round a corner do not chain two arms into one.
    let mut seeds: Vec<usize> = (0..n).filter(|&k| clear[k] > 0.0).collect();
    seeds.sort_by(|&a, &b| clear[b].total_cmp(&clear[a]).then(a.cmp(&b)));
    for s in seeds.into_iter().chain(0..n) {
        if run[s].is_none() || group[s].is_some() {
            continue;
        }
        let id = ids;
        ids += 1;
        group[s] = Some(id);
        let r = run[s].unwrap_or(0.0);
        let mut queue = VecDeque::from([s]);
        while let Some(k) = queue.pop_front() {
            for j in g.neighbours(k).collect::<Vec<_>>() {
                if group[j].is_none() && run[j].is_some_and(|q| apart(q, r) <= SAME_WAY) {
                    group[j] = Some(id);
                    queue.push_back(j);
                }
            }
        }
    }
    join_alike(g, run, &mut group);
    // Before the small groups go: the two halves of an arm that another crosses may each be
    // small.
    join_across(g, run, &mut group);
    give_ends(g, run, &mut group);
    fold_in(g, run, &mut group, ids);
    group
}

/// Groups that are no wing of their own join the neighbour they border most, smallest first,
/// until every group left is one. The borders between groups are counted once and carried
/// along as groups merge, and a group's strip is read again only when it grew: a campus of
/// many buildings has many groups.
fn fold_in(g: &Grid, run: &[Option<f64>], group: &mut [Option<usize>], ids: usize) {
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); ids];
    let mut border: Vec<BTreeMap<usize, usize>> = vec![BTreeMap::new(); ids];
    for (k, w) in group.iter().enumerate() {
        let Some(a) = *w else { continue };
        cells[a].push(k);
        for j in g.neighbours(k) {
            if let Some(b) = group[j].filter(|&b| b != a) {
                *border[a].entry(b).or_default() += 1;
            }
        }
    }
    let total: usize = cells.iter().map(Vec::len).sum();
    let mut strips: Vec<Option<Strip>> = vec![None; ids];
    let most = |border: &BTreeMap<usize, usize>| {
        border
            .iter()
            .max_by_key(|(&o, &n)| (n, std::cmp::Reverse(o)))
            .map(|(&o, _)| o)
    };
    loop {
        // A group that is small, no longer its own way than across, or no longer than the
        // group it borders most is wide (the cells at the end of an arm, where its own chords
        // are short, do not stick out of it), is no wing.
        let mut pick: Option<usize> = None;
        for c in (0..ids).filter(|&c| !cells[c].is_empty()) {
            let no_wing = (cells[c].len() as f64) < MIN_SHARE * total as f64 || {
                let s = strips[c]
                    .get_or_insert_with(|| Strip::of(g, run, &cells[c]))
                    .clone();
                let long = s.along.1 - s.along.0;
                long < ELONGATION * (s.across.1 - s.across.0)
                    || most(&border[c]).is_some_and(|o| {
                        let t = strips[o].get_or_insert_with(|| Strip::of(g, run, &cells[o]));
                        long <= STICK_OUT * (t.across.1 - t.across.0)
                    })
            };
            if no_wing && pick.is_none_or(|p| cells[c].len() < cells[p].len()) {
                pick = Some(c);
            }
        }
        let Some(c) = pick else { break };
        let to = most(&border[c]);
        let moved = std::mem::take(&mut cells[c]);
        for &k in &moved {
            group[k] = to;
        }
        for (x, n) in std::mem::take(&mut border[c]) {
            border[x].remove(&c);
            if let Some(o) = to.filter(|&o| o != x) {
                *border[o].entry(x).or_default() += n;
                *border[x].entry(o).or_default() += n;
            }
        }
        if let Some(o) = to {
            cells[o].extend(moved);
            strips[o] = None;
        }
    }
}

/// Neighbouring groups whose cells run the same way on the whole are one: each group grew
/// from one cell, and an arm read near its two ends leans a little one way at one end and
/// the other way at the other. Groups are joined pair by pair along their borders, each
/// joined group's direction the mean of all its cells, until no two neighbours are alike.
fn join_alike(g: &Grid, run: &[Option<f64>], group: &mut [Option<usize>]) {
    let ids = group.iter().flatten().max().map_or(0, |m| m + 1);
    let mut sum = vec![(0.0f64, 0.0f64); ids];
    let mut pairs = std::collections::BTreeSet::new();
    for (k, w) in group.iter().enumerate() {
        let Some(a) = *w else { continue };
        if let Some(r) = run[k] {
            sum[a].0 += (2.0 * r).cos();
            sum[a].1 += (2.0 * r).sin();
        }
        for j in g.neighbours(k) {
            if let Some(b) = group[j].filter(|&b| b != a) {
                pairs.insert((a.min(b), a.max(b)));
            }
        }
    }
    let mut root: Vec<usize> = (0..ids).collect();
    fn find(root: &mut [usize], mut i: usize) -> usize {
        while root[i] != i {
            root[i] = root[root[i]];
            i = root[i];
        }
        i
    }
    loop {
        let mut joined = false;
        for &(a, b) in &pairs {
            let (ra, rb) = (find(&mut root, a), find(&mut root, b));
            if ra != rb && apart(half_angle(sum[ra]), half_angle(sum[rb])) <= SAME_WAY {
                let (keep, gone) = (ra.min(rb), ra.max(rb));
                root[gone] = keep;
                sum[keep] = (sum[keep].0 + sum[gone].0, sum[keep].1 + sum[gone].1);
                joined = true;
            }
        }
        if !joined {
            break;
        }
    }
    for w in group.iter_mut() {
        if let Some(a) = *w {
            *w = Some(find(&mut root, a));
        }
    }
}

/// The cells of each group, and each group seen along its own direction (`None` for a group
/// left without cells).
fn strips_of(
    g: &Grid,
    run: &[Option<f64>],
    group: &[Option<usize>],
) -> (Vec<Vec<usize>>, Vec<Option<Strip>>) {
    let ids = group.iter().flatten().max().map_or(0, |m| m + 1);
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); ids];
    for (k, w) in group.iter().enumerate() {
        if let Some(w) = w {
            cells[*w].push(k);
        }
    }
    let strips = cells
        .iter()
        .map(|c| (!c.is_empty()).then(|| Strip::of(g, run, c)))
        .collect();
    (cells, strips)
}

/// The ends of one arm that lie in line with another arm, beyond that arm's end, are that
/// arm's: a block across the end of the main corridor ("the west wing" of a building whose
/// main corridor runs into it) is cut by the corridor's long chords, and the block's rooms on
/// the far side of the corridor are the block's, not the corridor's.
fn give_ends(g: &Grid, run: &[Option<f64>], group: &mut [Option<usize>]) {
    let (cells, strips) = strips_of(g, run, group);
    let pos = |k: usize| ((k % g.nx) as f64, (k / g.nx) as f64);
    for (h, sh) in strips.iter().enumerate() {
        let Some(sh) = sh else { continue };
        for (o, so) in strips.iter().enumerate() {
            let Some(so) = so.as_ref().filter(|_| o != h) else {
                continue;
            };
            if apart(so.dir, sh.dir) <= SAME_WAY {
                continue;
            }
            let width = so.across.1 - so.across.0;
            for &k in &cells[h] {
                let (along_h, _) = sh.place(pos(k));
                if along_h >= sh.along.0 && along_h <= sh.along.1 {
                    continue;
                }
                let (along, across) = so.place(pos(k));
                let beyond = (along - so.along.1).max(so.along.0 - along);
                if across >= so.across.0
                    && across <= so.across.1
                    && beyond > 0.0
                    && beyond <= 2.0 * width
                {
                    group[k] = Some(o);
                }
            }
        }
    }
}

/// One group's cells seen along its own direction: its centre, direction, and the range of
/// its cells along and across it (cell units, the 5th to 95th percentile, so a room jutting
/// out does not widen it).
#[derive(Clone)]
struct Strip {
    centre: (f64, f64),
    dir: f64,
    along: (f64, f64),
    across: (f64, f64),
}

impl Strip {
    fn of(g: &Grid, run: &[Option<f64>], cells: &[usize]) -> Strip {
        let n = cells.len().max(1) as f64;
        let pos = |k: usize| ((k % g.nx) as f64, (k / g.nx) as f64);
        let (sx, sy) = cells
            .iter()
            .fold((0.0, 0.0), |(a, b), &k| (a + pos(k).0, b + pos(k).1));
        let centre = (sx / n, sy / n);
        let dir = mean_direction(cells.iter().filter_map(|&k| run[k]));
        let (u, v) = ((dir.cos(), dir.sin()), (-dir.sin(), dir.cos()));
        let mut along: Vec<f64> = Vec::with_capacity(cells.len());
        let mut across: Vec<f64> = Vec::with_capacity(cells.len());
        for &k in cells {
            let (dx, dy) = (pos(k).0 - centre.0, pos(k).1 - centre.1);
            along.push(dx * u.0 + dy * u.1);
            across.push(dx * v.0 + dy * v.1);
        }
        along.sort_by(f64::total_cmp);
        across.sort_by(f64::total_cmp);
        let q = |xs: &[f64], f: f64| xs[((xs.len() - 1) as f64 * f).round() as usize];
        Strip {
            centre,
            dir,
            along: (q(&along, 0.05), q(&along, 0.95)),
            across: (q(&across, 0.05), q(&across, 0.95)),
        }
    }

    /// Where a point lies along and across this strip.
    fn place(&self, p: (f64, f64)) -> (f64, f64) {
        let (dx, dy) = (p.0 - self.centre.0, p.1 - self.centre.1);
        let (c, s) = (self.dir.cos(), self.dir.sin());
        (dx * c + dy * s, -dx * s + dy * c)
    }
}

/// One arm crossed by another is cut in two by the cells where they cross ("the west wing"
/// met half-way by the main corridor): two groups that run the same way, on one line, with
/// no more than two widths between them, are one, and the cells between them on that line are
/// theirs.
fn join_across(g: &Grid, run: &[Option<f64>], group: &mut [Option<usize>]) {
    let (cells, strips) = strips_of(g, run, group);
    let ids = cells.len();
    let mut gone = vec![false; ids];
    for a in 0..ids {
        for b in a + 1..ids {
            if gone[a] || gone[b] {
                continue;
            }
            let (Some(sa), Some(sb)) = (&strips[a], &strips[b]) else {
                continue;
            };
            if apart(sa.dir, sb.dir) > SAME_WAY {
                continue;
            }
            let width = (sa.across.1 - sa.across.0).max(sb.across.1 - sb.across.0);
            let (along_b, across_b) = sa.place(sb.centre);
            let (_, across_a) = sb.place(sa.centre);
            let gap = if along_b > 0.0 {
                along_b + sb.along.0 - sa.along.1
            } else {
                sa.along.0 - (along_b + sb.along.1)
            };
            if across_b.abs() > width / 4.0 || across_a.abs() > width / 4.0 || gap > 2.0 * width {
                continue;
            }
            // The cells between the two on their line, whatever group took them, join them.
            let (lo, hi) = if along_b > 0.0 {
                (sa.along.1, along_b + sb.along.0)
            } else {
                (along_b + sb.along.1, sa.along.0)
            };
            let across = (sa.across.0.min(sb.across.0), sa.across.1.max(sb.across.1));
            for (k, w) in group.iter_mut().enumerate() {
                let p = sa.place(((k % g.nx) as f64, (k / g.nx) as f64));
                let between = p.0 >= lo && p.0 <= hi && p.1 >= across.0 && p.1 <= across.1;
                if *w == Some(b) || (w.is_some() && between) {
                    *w = Some(a);
                }
            }
            gone[b] = true;
        }
    }
}

impl Wings {
    pub fn of_map(map: &Map) -> Wings {
        let mut levels: Vec<(Option<&str>, Vec<usize>)> = Vec::new();
        for (i, a) in map.areas.iter().enumerate() {
            let key = a
                .level
                .as_deref()
                .map(|l| l.split(';').next().unwrap_or(l).trim());
            match levels.iter_mut().find(|l| l.0 == key) {
                Some(l) => l.1.push(i),
                None => levels.push((key, vec![i])),
            }
        }
        let mut wings = Wings {
            of: vec![None; map.len()],
            ..Wings::default()
        };
        let budget = (MAX_CELLS / levels.len().max(1) as f64).max(MIN_LEVEL_CELLS);
        for (_, areas) in &levels {
            wings.add_level(map, areas, budget);
        }
        wings
    }

    fn add_level(&mut self, map: &Map, areas: &[usize], budget: f64) {
        let g = Grid::new(map, areas, budget);
        let (run, clear) = runs(&g);
        let group = groups(&g, &run, &clear);
        let groups = group.iter().flatten().max().map_or(0, |m| m + 1);
        // Each area's cells vote (the level's areas only, in their order here); an area too
        // small to hold a cell takes the cell under its centroid, or none.
        let mut slot = std::collections::HashMap::with_capacity(areas.len());
        for (n, &i) in areas.iter().enumerate() {
            slot.insert(i, n);
        }
        let mut votes = vec![vec![0usize; groups]; areas.len()];
        for (k, o) in g.owner.iter().enumerate() {
            if let (Some(i), Some(w)) = (o, group[k]) {
                votes[slot[i]][w] += 1;
            }
        }
        let first = self.members.len();
        let mut index = vec![usize::MAX; groups];
        for (&i, votes) in areas.iter().zip(&votes) {
            let w = (0..groups)
                .filter(|&w| votes[w] > 0)
                .max_by_key(|&w| votes[w]);
            let w = w.or_else(|| {
                let (x, y) = g.cell_of(&map.areas[i].centroid);
                (x >= 0.0 && y >= 0.0 && (x as usize) < g.nx && (y as usize) < g.ny)
                    .then(|| group[y as usize * g.nx + x as usize])
                    .flatten()
            });
            let Some(w) = w else { continue };
            if index[w] == usize::MAX {
                index[w] = self.members.len();
                self.members.push(Vec::new());
                let dir = mean_direction(
                    (0..g.owner.len())
                        .filter(|&k| group[k] == Some(w))
                        .filter_map(|k| run[k]),
                );
                self.axis.push(g.map_degrees(dir));
            }
            self.of[i] = Some(index[w]);
            self.members[index[w]].push(i);
        }
        for m in &self.members[first..] {
            let size: f64 = m.iter().map(|&j| map.areas[j].size).sum();
            let sum: nalgebra::Vector2<f64> = m
                .iter()
                .map(|&j| map.areas[j].centroid.coords * map.areas[j].size)
                .sum();
            self.size.push(size);
            self.centre
                .push(P2::from(sum / size.max(f64::MIN_POSITIVE)));
        }
    }
}
