// The beliefnav page: draws the map from /v1/map (in map metres) and each answer of
// /v1/ground as heatmaps. Plain DOM, no framework, nothing loaded from elsewhere.
"use strict";

const NS = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);
let MAP = null;
// The level drawn on the main map, and the answer on it (redrawn when the level changes).
let LEVEL = null;
let LAST = null;

function el(name, attrs, parent) {
  const e = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

// White to red by the square root of the relative mass, as the engine's SVG renderer does.
function heat(t) {
  const s = Math.sqrt(Math.max(0, Math.min(1, t)));
  return `rgb(255,${Math.round(255 - 200 * s)},${Math.round(255 - 215 * s)})`;
}

function rings(geometry) {
  return geometry.type === "Polygon" ? [geometry.coordinates] : geometry.coordinates;
}

// An area labelled "-1;0" is on both levels.
function levelsOf(f) {
  const l = f.properties.level;
  return l === null || l === undefined ? [null] : String(l).split(";").map((x) => x.trim());
}

function onLevel(level) {
  return MAP.features.filter((f) => levelsOf(f).includes(level));
}

// The map's levels, lowest first where they are numbers ("Academic building №3:1" by its "1").
function mapLevels() {
  const all = [...new Set(MAP.features.flatMap(levelsOf))];
  const num = (l) => {
    const n = parseFloat(String(l ?? "").split(":").pop());
    return Number.isFinite(n) ? n : Infinity;
  };
  return all.sort((a, b) => num(a) - num(b) || String(a).localeCompare(String(b)));
}

// What to write on an area: its name; else its id when short enough to read; else its label
// (the kind, for IMDF units whose ids are UUIDs). Long texts are cut.
function shortLabel(f) {
  const p = f.properties;
  const t = (p.name && p.name.trim()) || (p.id.length <= 12 ? p.id : p.label);
  return t.length > 24 ? t.slice(0, 23) + "…" : t;
}

// Draws the areas of one level into `svg`, coloured by `mass` (id -> p); returns a function
// mapping map metres to SVG coordinates (y flipped: north up).
function drawAreas(svg, level, mass, opts) {
  svg.replaceChildren();
  const feats = onLevel(level);
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (const f of feats)
    for (const poly of rings(f.geometry))
      for (const [x, y] of poly[0]) {
        x0 = Math.min(x0, x); y0 = Math.min(y0, y);
        x1 = Math.max(x1, x); y1 = Math.max(y1, y);
      }
  const pad = 1, w = x1 - x0 + 2 * pad, h = y1 - y0 + 2 * pad;
  svg.setAttribute("viewBox", `0 0 ${w} ${h}`);
  const px = ([x, y]) => [x - x0 + pad, y1 - y + pad];
  const top = Math.max(0, ...feats.map((f) => mass[f.properties.id] || 0));
  for (const f of feats) {
    let d = "";
    for (const poly of rings(f.geometry))
      for (const ring of poly)
        d += ring.map((p, k) => (k ? "L" : "M") + px(p).join(",")).join(" ") + " Z ";
    const p = mass[f.properties.id] || 0;
    const path = el("path", {
      d, "fill-rule": "evenodd",
      fill: top > 0 ? heat(p / top) : "#fafafa",
      stroke: f.properties.id === opts.goal ? "#000" : "#777",
      "stroke-width": f.properties.id === opts.goal ? w / 250 : w / 900,
      "data-id": f.properties.id,
    }, svg);
    el("title", {}, path).textContent = `${f.properties.label} p=${p.toFixed(4)}`;
  }
  if (opts.labels) drawLabels(svg, feats, px, Math.max(w, h) / 70);
  return { px, w };
}

// Labels biggest area first; one that would cover a label already placed is left out (its
// name is in the area's tooltip), so that crowded maps do not pile texts on each other.
function drawLabels(svg, feats, px, size) {
  const boxArea = (f) => {
    let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
    for (const poly of rings(f.geometry))
      for (const [x, y] of poly[0]) {
        x0 = Math.min(x0, x); y0 = Math.min(y0, y);
        x1 = Math.max(x1, x); y1 = Math.max(y1, y);
      }
    return (x1 - x0) * (y1 - y0);
  };
  const placed = [];
  for (const f of [...feats].sort((a, b) => boxArea(b) - boxArea(a))) {
    const text = shortLabel(f);
    const [x, y] = px(f.properties.centroid);
    // A generous estimate of the text's box: 0.6 em a character, 1 em high.
    const half = (text.length * size * 0.6) / 2;
    const box = [x - half, y - size, x + half, y + size * 0.2];
    if (placed.some((b) => b[0] < box[2] && box[0] < b[2] && b[1] < box[3] && box[1] < b[3])) continue;
    placed.push(box);
    const t = el("text", { x, y, "text-anchor": "middle", "font-size": size, class: "label" }, svg);
    t.textContent = text;
  }
}

function firstLevel(id) {
  const f = id && MAP.features.find((x) => x.properties.id === id);
  return f ? levelsOf(f)[0] : null;
}

function setLevel(level) {
  LEVEL = level;
  $("level").value = level === null ? "" : String(level);
}

function drawAnswer(g, level) {
  const goal = g.goal ? g.goal.id : null;
  if (level === undefined) {
    // The goal's level, else the top area's, else the level on screen.
    const to = goal || (g.top && g.top[0] && g.top[0].id);
    level = to ? firstLevel(to) : LEVEL;
    setLevel(level);
  }
  const mass = Object.fromEntries((g.belief || []).map((b) => [b.id, b.p]));
  const { px, w } = drawAreas($("map"), level, mass, { goal, labels: true });
  const svg = $("map");
  if (g.plan) {
    el("polyline", {
      points: g.plan.waypoints.map((p) => px(p).join(",")).join(" "),
      fill: "none", stroke: "#1f77b4", "stroke-width": w / 200, "stroke-dasharray": `${w / 80} ${w / 160}`,
    }, svg);
  }
  // On another level than the goal's, the goal is not drawn (its point would sit on a room
  // of this level).
  if (g.goal && onLevel(level).some((f) => f.properties.id === goal)) {
    const [x, y] = px(g.goal.point);
    const c = el("circle", { cx: x, cy: y, r: w / 90, fill: "#2ca02c", stroke: "#000", "stroke-width": w / 600, id: "goal-marker" }, svg);
    el("title", {}, c).textContent = "goal " + g.goal.label;
    if (g.pose) {
      // The heading arrow, in map metres (the pose itself may be in the robot frame).
      const yaw = Math.atan2(g.pose.pose.orientation.z, g.pose.pose.orientation.w) * 2;
      const len = w / 25;
      el("line", { x1: x, y1: y, x2: x + len * Math.cos(yaw), y2: y - len * Math.sin(yaw), stroke: "#2ca02c", "stroke-width": w / 300 }, svg);
    }
  }
}

function drawSteps(g) {
  const box = $("steps");
  box.replaceChildren();
  for (const s of g.trace || []) {
    const div = document.createElement("div");
    div.className = "step";
    const title = document.createElement("b");
    title.textContent = `${s.step}. ${s.type}: “${s.text}”`;
    const rule = document.createElement("span");
    rule.textContent = s.rule + (s.note ? ` (${s.note})` : "");
    div.append(title, rule);
    const svg = document.createElementNS(NS, "svg");
    div.appendChild(svg);
    const mass = Object.fromEntries((s.top || []).map((t) => [t.id, t.p]));
    const first = (s.top || [])[0];
    const feat = first && MAP.features.find((f) => f.properties.id === first.id);
    drawAreas(svg, feat ? levelsOf(feat)[0] : LEVEL, mass, { goal: first && first.id });
    const best = document.createElement("span");
    best.textContent = first ? `top: ${first.label} (${first.p.toFixed(3)})` : "no area";
    div.appendChild(best);
    box.appendChild(div);
  }
  $("steps-section").hidden = !(g.trace || []).length;
}

function showAnswer(g) {
  $("error").hidden = true;
  $("answer").hidden = false;
  const st = $("status");
  st.textContent = g.status.replace("_", " ");
  st.className = "badge " + g.status;
  $("goal").textContent = g.goal ? `${g.goal.label}` : "no goal";
  $("question").hidden = !g.question;
  $("question").textContent = g.question || "";
  const p = g.pose;
  $("pose").textContent = p
    ? `${p.pose.frame_id} x=${p.pose.position.x} y=${p.pose.position.y} yaw=${p.yaw_deg}°` +
      (p.wgs84 ? ` · lon ${p.wgs84[0]}, lat ${p.wgs84[1]}` : "")
    : "—";
  $("plan").textContent = g.plan ? `${g.plan.areas.join(" → ")} (${g.plan.length} m)` : "—";
  $("matcher").textContent = g.matcher;
  const body = $("top").tBodies[0];
  body.replaceChildren();
  for (const t of g.top) {
    const tr = body.insertRow();
    tr.insertCell().textContent = t.label;
    tr.insertCell().textContent = t.p.toFixed(3);
  }
  LAST = g;
  drawAnswer(g);
  drawSteps(g);
}

// The map alone on the level shown, without an answer on it.
function drawPlain() {
  drawAreas($("map"), LEVEL, {}, { labels: true });
}

function showError(e) {
  // Nothing of the previous answer may stay on screen: it would read as this phrase's.
  LAST = null;
  $("answer").hidden = true;
  $("steps").replaceChildren();
  $("steps-section").hidden = true;
  if (MAP) drawPlain();
  $("error").hidden = false;
  let text = e.message || String(e);
  if (e.help) text += "\n" + e.help;
  if (e.span && e.text !== undefined) text += `\nat characters ${e.span[0]}–${e.span[1]}: “${e.text.slice(e.span[0], e.span[1])}”`;
  $("error").textContent = text;
}

async function ask(ev) {
  ev.preventDefault();
  const text = $("phrase").value;
  const body = { text };
  if ($("from").value) body.from = $("from").value;
  $("go").disabled = true;
  try {
    const res = await fetch("/v1/ground", {
      method: "POST",
      headers: { "content-type": "application/json" },
      body: JSON.stringify(body),
    });
    const json = await res.json();
    if (res.ok) showAnswer(json);
    else showError({ ...json, text });
  } catch (e) {
    showError(e);
  } finally {
    $("go").disabled = false;
    document.body.dataset.answered = String(Number(document.body.dataset.answered || 0) + 1);
  }
}

async function start() {
  const [map, health] = await Promise.all([
    fetch("/v1/map?frame=map").then((r) => r.json()),
    fetch("/v1/health").then((r) => r.json()),
  ]);
  MAP = map;
  $("mapname").textContent = `${map.name}: ${map.features.length} areas`;
  const h = $("health");
  h.textContent = health.status === "ok" ? `rules ${health.rules.sha256.slice(0, 8)} · map ${health.map.sha256.slice(0, 8)}` : "last reload failed: still serving the previous version";
  h.className = health.status;
  const sel = $("from");
  const none = document.createElement("option");
  none.value = "";
  none.textContent = map.start ? `start (${map.start})` : "map start";
  sel.appendChild(none);
  for (const f of [...map.features].sort((a, b) => a.properties.id.localeCompare(b.properties.id))) {
    const o = document.createElement("option");
    o.value = f.properties.id;
    o.textContent = f.properties.label;
    sel.appendChild(o);
  }
  const levels = mapLevels();
  const levelSel = $("level");
  for (const l of levels) {
    const o = document.createElement("option");
    o.value = l === null ? "" : String(l);
    o.textContent = l === null ? "(no level)" : String(l);
    levelSel.appendChild(o);
  }
  $("level-box").hidden = levels.length < 2;
  levelSel.addEventListener("change", () => {
    const l = levels.find((x) => (x === null ? "" : String(x)) === levelSel.value) ?? null;
    LEVEL = l;
    if (LAST) drawAnswer(LAST, l);
    else drawPlain();
  });
  const startLevel = map.start ? firstLevel(map.start) : undefined;
  setLevel(startLevel !== undefined && startLevel !== null ? startLevel : levels[0] ?? null);
  drawPlain();
  $("ask").addEventListener("submit", ask);
  document.body.dataset.ready = "1";
}

start().catch(showError);
