// The beliefnav page: draws the map from /v1/map (in map metres) and each answer of
// /v1/ground as heatmaps. Plain DOM, no framework, nothing loaded from elsewhere.
"use strict";

const NS = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);
let MAP = null;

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

function onLevel(level) {
  return MAP.features.filter((f) => (f.properties.level ?? null) === level);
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
  if (opts.labels) {
    const size = Math.max(w, h) / 70;
    for (const f of feats) {
      const [x, y] = px(f.properties.centroid);
      const t = el("text", { x, y, "text-anchor": "middle", "font-size": size }, svg);
      t.textContent = f.properties.id;
    }
  }
  return { px, w };
}

function drawAnswer(g) {
  const goal = g.goal ? g.goal.id : null;
  const goalFeat = goal && MAP.features.find((f) => f.properties.id === goal);
  const level = goalFeat ? goalFeat.properties.level ?? null : MAP.features[0].properties.level ?? null;
  const mass = Object.fromEntries((g.belief || []).map((b) => [b.id, b.p]));
  const { px, w } = drawAreas($("map"), level, mass, { goal, labels: true });
  const svg = $("map");
  if (g.plan) {
    el("polyline", {
      points: g.plan.waypoints.map((p) => px(p).join(",")).join(" "),
      fill: "none", stroke: "#1f77b4", "stroke-width": w / 200, "stroke-dasharray": `${w / 80} ${w / 160}`,
    }, svg);
  }
  if (g.goal) {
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
    drawAreas(svg, feat ? feat.properties.level ?? null : MAP.features[0].properties.level ?? null, mass, { goal: first && first.id });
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
  drawAnswer(g);
  drawSteps(g);
}

function showError(e) {
  $("answer").hidden = true;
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
  drawAreas($("map"), map.features[0].properties.level ?? null, {}, { labels: true });
  $("ask").addEventListener("submit", ask);
  document.body.dataset.ready = "1";
}

start().catch(showError);
