// The trial view page. The data is embedded as JSON; the page's own script draws the
// robot, the time plots and the landscape from it, so the file opens from disk with no network.
#include "view.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "format.h"
#include "model/frames.h"
#include "model/number_format.h"

namespace selfright::compare {

namespace {

/// A number for the embedded data: 9 significant digits (0.1 um on a 0.1 m robot; the tests
/// read positions back to 0.1 mm).
double Round9(double v) {
  if (!std::isfinite(v) || v == 0) return std::isfinite(v) ? v : 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return std::strtod(buf, nullptr);
}

std::string Fixed4(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

std::string Escape(const std::string& s) { return HtmlEscape(s); }

nlohmann::json EngineJson(const ViewEngine& e) {
  nlohmann::json s;
  const char* keys[] = {"t",  "bx",   "bz", "lx", "lz",  "rx",  "rz", "gx", "gz",
                        "cz", "roll", "tw", "tl", "twr", "tlr", "ke", "pe"};
  for (const char* k : keys) s[k] = nlohmann::json::array();
  s["ml"] = nlohmann::json::array();
  s["mr"] = nlohmann::json::array();
  for (const ViewSample& v : e.samples) {
    const double vals[] = {v.t,           v.body[0],        v.body[1],       v.left_tip[0],
                           v.left_tip[1], v.right_tip[0],   v.right_tip[1],  v.leg_tip[0],
                           v.leg_tip[1],  v.com[1],         v.roll,          v.theta_W,
                           v.theta_L,     v.wing_reference, v.leg_reference, v.kinetic,
                           v.potential};
    for (std::size_t i = 0; i < std::size(keys); ++i) s[keys[i]].push_back(Round9(vals[i]));
    s["ml"].push_back(v.left_mode);
    s["mr"].push_back(v.right_mode);
  }
  nlohmann::json events = nlohmann::json::array();
  for (const auto& ev : e.result.events)
    events.push_back({{"t", Round9(ev.t)},
                      {"kind", model::EventKindName(ev.kind)},
                      {"tip", model::Name(ev.tip)}});
  nlohmann::json land = nlohmann::json::array();
  for (const auto& [roll, pe] : e.landscape) land.push_back({Round9(roll), Round9(pe)});
  const model::EnergyBudget& b = e.result.budget;
  return {{"name", e.name},
          {"outcome", model::OutcomeName(e.result.outcome)},
          {"reason", e.result.reason},
          {"side", e.result.side},
          {"t_success", e.result.t_success},
          {"success_stroke", e.result.success_stroke},
          {"W_wing", b.W_wing},
          {"W_leg", b.W_leg},
          {"E_collision", b.E_collision},
          {"E_cum", b.E_cum},
          {"E_barrier", b.E_barrier},
          {"margin", b.margin},
          {"window", {e.window_start, e.window_end}},
          {"landscape", land},
          {"barrier_top", e.barrier_top},
          {"events", events},
          {"s", s}};
}

// The page's script. DATA is defined before it.
constexpr const char* kScript = R"JS(
"use strict";
const errors = [];
window.addEventListener("error", (e) => { errors.push(String(e.message)); showErrors(); });
function showErrors() { document.getElementById("errors").textContent = errors.join("\n"); }
const SVGNS = "http://www.w3.org/2000/svg";
const COLOURS = ["#222222", "#1f77b4", "#d62728", "#2ca02c"];
const MODE_COLOURS = { stick: "#1f4e9e", slide: "#ff8c00", off: "#b0b0b0" };
const E = DATA.engines;
const HZ = DATA.sample_hz;
const TMIN = Math.min(...E.map((e) => e.s.t[0]));
const TMAX = Math.max(...E.map((e) => e.s.t[e.s.t.length - 1]));
let now = TMIN, playing = false, lastFrame = null;
function el(tag, attrs, parent) {
  const n = document.createElementNS(SVGNS, tag);
  for (const k in attrs) n.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(n);
  return n;
}
function niceTicks(lo, hi, count) {
  const span = hi - lo, raw = span / Math.max(1, count), mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) || raw;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push(Math.abs(v) < 1e-12 * step ? 0 : v);
  return out;
}
function fmt(v) { return Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toPrecision(3) : v.toPrecision(2); }
// Index of the sample drawn at time t: the last one at or before t.
function indexAt(e, t) {
  const n = e.s.t.length;
  let i = Math.floor((t - e.s.t[0]) * HZ + 1e-6);
  i = Math.max(0, Math.min(n - 1, i));
  while (i + 1 < n && e.s.t[i + 1] <= t + 1e-12) i++;
  while (i > 0 && e.s.t[i] > t + 1e-12) i--;
  return i;
}

// ---- robot
const robotSvg = document.getElementById("robot");
const RW = 900, RH = 300, PAD = 20;
let bounds = { x0: Infinity, x1: -Infinity, z0: 0, z1: -Infinity };
for (const e of E) {
  for (const k of ["bx", "lx", "rx", "gx"]) for (const v of e.s[k]) { bounds.x0 = Math.min(bounds.x0, v); bounds.x1 = Math.max(bounds.x1, v); }
  for (const k of ["bz", "lz", "rz", "gz"]) for (const v of e.s[k]) { bounds.z0 = Math.min(bounds.z0, v); bounds.z1 = Math.max(bounds.z1, v); }
}
const parts = [];
function layoutRobot() {
  while (robotSvg.firstChild) robotSvg.removeChild(robotSvg.firstChild);
  parts.length = 0;
  const overlay = document.getElementById("overlay").checked;
  const n = overlay ? 1 : E.length, pw = RW / n;
  const scale = Math.min((pw - 2 * PAD) / (bounds.x1 - bounds.x0), (RH - 2 * PAD) / (bounds.z1 - bounds.z0));
  E.forEach((e, i) => {
    const ox = (overlay ? 0 : i * pw) + PAD, oy = RH - PAD;
    const g = el("g", { id: "robot-" + e.name, "data-ox": ox, "data-oy": oy, "data-scale": scale, "data-x0": bounds.x0, "data-z0": bounds.z0 }, robotSvg);
    el("line", { x1: ox - PAD / 2, x2: ox + pw - 1.5 * PAD, y1: oy + scale * bounds.z0, y2: oy + scale * bounds.z0, stroke: "#7a5c3a", "stroke-width": 2 }, g);
    if (!overlay) el("text", { x: ox, y: 14, fill: COLOURS[i % 4] }, g).textContent = e.name;
    const c = COLOURS[i % 4];
    const p = {
      g, ox, oy, scale,
      wl: el("line", { stroke: c, "stroke-width": 3 }, g), wr: el("line", { stroke: c, "stroke-width": 3 }, g),
      lg: el("line", { stroke: c, "stroke-width": 1.5 }, g),
      body: el("circle", { r: 6, fill: c, class: "body" }, g), left: el("circle", { r: 5, class: "left-tip", stroke: c }, g),
      right: el("circle", { r: 5, class: "right-tip", stroke: c }, g), leg: el("circle", { r: 4, fill: c, class: "leg-tip" }, g),
    };
    parts.push(p);
  });
  if (overlay) {
    E.forEach((e, i) => el("text", { x: PAD + 90 * i, y: 14, fill: COLOURS[i % 4] }, robotSvg).textContent = e.name);
  }
  draw();
}
function px(p, x) { return p.ox + p.scale * (x - bounds.x0); }
function pz(p, z) { return p.oy - p.scale * (z - bounds.z0); }
function drawRobot() {
  E.forEach((e, i) => {
    const p = parts[i], k = indexAt(e, now), s = e.s;
    const B = [px(p, s.bx[k]), pz(p, s.bz[k])], L = [px(p, s.lx[k]), pz(p, s.lz[k])], R = [px(p, s.rx[k]), pz(p, s.rz[k])], G = [px(p, s.gx[k]), pz(p, s.gz[k])];
    const line = (n, a, b) => { n.setAttribute("x1", a[0]); n.setAttribute("y1", a[1]); n.setAttribute("x2", b[0]); n.setAttribute("y2", b[1]); };
    line(p.wl, B, L); line(p.wr, B, R); line(p.lg, B, G);
    const dot = (n, a) => { n.setAttribute("cx", a[0]); n.setAttribute("cy", a[1]); };
    dot(p.body, B); dot(p.left, L); dot(p.right, R); dot(p.leg, G);
    p.left.setAttribute("fill", MODE_COLOURS[s.ml[k]] || "#ffffff");
    p.right.setAttribute("fill", MODE_COLOURS[s.mr[k]] || "#ffffff");
    p.g.setAttribute("data-sample", k);
  });
}

// ---- time plots and landscapes: static curves, a cursor that moves
const cursors = [];
let firstPlot = null;
// Full-height lines on every time plot: each engine's roll-over (solid) and, per anchor, the first
// divergence of its landings from the template's (dashed; from explain).
function timeMarks() {
  const marks = [];
  E.forEach((e, i) => {
    if (e.t_success >= 0) marks.push({ t: e.t_success, colour: COLOURS[i % 4], dash: "", kind: "success", engine: e.name, label: e.name + " rolls over at " + e.t_success.toFixed(4) + " s (stroke " + e.success_stroke + ")" });
  });
  if (DATA.why) for (const c of DATA.why.comparisons) {
    if (!c.divergence) continue;
    const i = E.findIndex((e) => e.name === c.anchor);
    marks.push({ t: c.divergence.t_s, colour: COLOURS[Math.max(0, i) % 4], dash: "6 3", kind: "divergence", engine: c.anchor, label: "first divergence, " + c.anchor + ": " + c.divergence.what });
  }
  return marks;
}

// ---- the budget bars: W_wing, W_leg and -E_collision in a waterfall to their sum, E_cum beside
// it, E_barrier dashed across; one group per engine
const bars = [];
let budgetY = null;
function buildBudget() {
  const svg = document.getElementById("budget");
  const W = 900, H = 260, L = 60, R = 10, T = 22, Bm = 44, gw = (W - L - R) / E.length, bw = Math.min(46, gw / 6);
  const TERM_COLOURS = { W_wing: "#4c9be8", W_leg: "#55a868", "-E_collision": "#c44e52" };
  let lo = 0, hi = 0;
  const groups = E.map((e) => {
    const s1 = 1e3 * e.W_wing, s2 = s1 + 1e3 * e.W_leg, s3 = s2 - 1e3 * e.E_collision;
    const g = [["W_wing", 0, s1], ["W_leg", s1, s2], ["-E_collision", s2, s3], ["E_cum", 0, 1e3 * e.E_cum]];
    for (const [, a, b] of g) { lo = Math.min(lo, a, b); hi = Math.max(hi, a, b); }
    lo = Math.min(lo, 1e3 * e.E_barrier); hi = Math.max(hi, 1e3 * e.E_barrier);
    return g;
  });
  const pad = 0.06 * (hi - lo || 1); lo -= pad; hi += pad;
  const Y = (v) => T + (H - T - Bm) * (hi - v) / (hi - lo);
  budgetY = (px) => hi - (px - T) * (hi - lo) / (H - T - Bm);
  el("text", { x: L, y: 14, class: "title" }, svg).textContent = "energy budget (mJ): W_wing + W_leg - E_collision (waterfall) and E_cum, against E_barrier (dashed)";
  for (const v of niceTicks(lo, hi, 5)) {
    el("line", { x1: L, x2: W - R, y1: Y(v), y2: Y(v), class: v === 0 ? "zero" : "grid" }, svg);
    el("text", { x: L - 4, y: Y(v) + 4, class: "tick", "text-anchor": "end" }, svg).textContent = fmt(v);
  }
  E.forEach((e, i) => {
    const gx = L + i * gw + bw;
    groups[i].forEach(([term, a, b], k) => {
      const x = gx + k * 1.3 * bw;
      const r = el("rect", { x, y: Math.min(Y(a), Y(b)), width: bw, height: Math.max(0.5, Math.abs(Y(a) - Y(b))), fill: TERM_COLOURS[term] || COLOURS[i % 4], class: "bar", "data-engine": e.name, "data-term": term, "data-from": Y(a), "data-to": Y(b) }, svg);
      el("title", {}, r).textContent = e.name + " " + term + " = " + (b - a).toFixed(3) + " mJ";
      el("text", { x: x + bw / 2, y: Math.min(Y(a), Y(b)) - 3, class: "tick", "text-anchor": "middle" }, svg).textContent = (b - a).toFixed(2);
      el("text", { x: x + bw / 2, y: H - Bm + 12, class: "tick", "text-anchor": "middle" }, svg).textContent = term;
    });
    const ln = el("line", { x1: gx - 0.3 * bw, x2: gx + 5.2 * bw, y1: Y(1e3 * e.E_barrier), y2: Y(1e3 * e.E_barrier), stroke: "#333", "stroke-dasharray": "6 3", class: "barrier", "data-engine": e.name }, svg);
    el("title", {}, ln).textContent = e.name + " E_barrier = " + (1e3 * e.E_barrier).toFixed(3) + " mJ";
    el("text", { x: gx, y: H - Bm + 28, class: "axis", fill: COLOURS[i % 4] }, svg).textContent = e.name + ": " + e.outcome + ", margin " + (e.margin >= 0 ? "+" : "") + (1e3 * e.margin).toFixed(3) + " mJ";
  });
}
function plot(container, title, ylabel, series, opts) {
  const W = opts.w || 900, H = opts.h || 170, L = 60, R = 10, T = 22, Bm = 30;
  const svg = el("svg", { width: W, height: H, viewBox: "0 0 " + W + " " + H, class: "plot" }, container);
  let x0 = opts.x0, x1 = opts.x1, y0 = Infinity, y1 = -Infinity;
  for (const s of series) for (let i = 0; i < s.y.length; i++) { if (s.x[i] < x0 || s.x[i] > x1) continue; y0 = Math.min(y0, s.y[i]); y1 = Math.max(y1, s.y[i]); }
  if (opts.extraY) for (const v of opts.extraY) { y0 = Math.min(y0, v); y1 = Math.max(y1, v); }
  if (!(y1 > y0)) { y0 -= 1; y1 += 1; }
  const pad = 0.05 * (y1 - y0); y0 -= pad; y1 += pad;
  const X = (x) => L + (W - L - R) * (x - x0) / (x1 - x0), Y = (y) => T + (H - T - Bm) * (y1 - y) / (y1 - y0);
  el("text", { x: L, y: 14, class: "title" }, svg).textContent = title;
  const yl = el("text", { x: 12, y: (T + H - Bm) / 2, class: "axis", transform: "rotate(-90 12 " + (T + H - Bm) / 2 + ")", "text-anchor": "middle" }, svg);
  yl.textContent = ylabel;
  if (opts.shade) for (const sh of opts.shade) el("rect", { x: X(sh.a), y: T, width: Math.max(0, X(sh.b) - X(sh.a)), height: H - T - Bm, fill: sh.colour, opacity: 0.12 }, svg);
  for (const v of niceTicks(y0, y1, 4)) {
    el("line", { x1: L, x2: W - R, y1: Y(v), y2: Y(v), class: "grid" }, svg);
    el("text", { x: L - 4, y: Y(v) + 4, class: "tick", "text-anchor": "end" }, svg).textContent = fmt(v);
  }
  for (const v of niceTicks(x0, x1, 8)) el("text", { x: X(v), y: H - Bm + 14, class: "tick", "text-anchor": "middle" }, svg).textContent = fmt(v);
  el("text", { x: (L + W - R) / 2, y: H - 4, class: "axis", "text-anchor": "middle" }, svg).textContent = opts.xlabel;
  for (const s of series) {
    let d = "";
    for (let i = 0; i < s.y.length; i++) if (s.x[i] >= x0 && s.x[i] <= x1) d += (d ? " " : "") + X(s.x[i]).toFixed(1) + "," + Y(s.y[i]).toFixed(1);
    const pl = el("polyline", { points: d, fill: "none", stroke: s.colour, "stroke-width": s.width || 1.3 }, svg);
    if (s.dash) pl.setAttribute("stroke-dasharray", s.dash);
    el("title", {}, pl).textContent = s.label;
  }
  if (opts.hlines) for (const h of opts.hlines) { const ln = el("line", { x1: L, x2: W - R, y1: Y(h.y), y2: Y(h.y), stroke: h.colour, "stroke-dasharray": "6 3" }, svg); el("title", {}, ln).textContent = h.label; }
  if (opts.events) for (const ev of opts.events) {
    const m = el("line", { x1: X(ev.t), x2: X(ev.t), y1: T, y2: T + 8, stroke: ev.colour, "stroke-width": 1.5 }, svg);
    el("title", {}, m).textContent = ev.label;
  }
  if (opts.bands) for (const b of opts.bands) {
    const a = Math.max(x0, b.t_start), z = Math.min(x1, b.t_end);
    if (!(z > a)) continue;
    const r = el("rect", { x: X(a), y: H - Bm - 5, width: X(z) - X(a), height: 5, fill: b.number >= 1 ? "#777" : "#ccc", class: "stroke-band", "data-number": b.number }, svg);
    el("title", {}, r).textContent = b.number >= 1 ? "leg stroke " + b.number + (b.number === 1 ? " (the budget's)" : "") : "leg stroke before the budget's";
    if (b.number >= 1) el("text", { x: (X(a) + X(z)) / 2, y: H - Bm - 8, class: "tick", "text-anchor": "middle" }, svg).textContent = "stroke " + b.number;
  }
  if (opts.marks) for (const mk of opts.marks) {
    const ln = el("line", { x1: X(mk.t), x2: X(mk.t), y1: T, y2: H - Bm, stroke: mk.colour, "stroke-width": 1.4, "stroke-dasharray": mk.dash, class: "mark", "data-kind": mk.kind, "data-engine": mk.engine }, svg);
    el("title", {}, ln).textContent = mk.label;
  }
  if (opts.legend) {
    let lx = L + 8;
    for (const s of series) { if (!s.legend) continue; el("line", { x1: lx, x2: lx + 18, y1: T + 14, y2: T + 14, stroke: s.colour, "stroke-dasharray": s.dash || "" }, svg); el("text", { x: lx + 22, y: T + 18, class: "tick" }, svg).textContent = s.label; lx += 30 + 6.5 * s.label.length; }
  }
  return { svg, X, Y, Xinv: (px) => x0 + (px - L) * (x1 - x0) / (W - L - R) };
}
function buildPlots() {
  const box = document.getElementById("plots");
  const deg = (v) => v * 180 / Math.PI;
  const events = [];
  E.forEach((e, i) => { for (const ev of e.events) events.push({ t: ev.t, colour: COLOURS[i % 4], label: e.name + ": " + ev.kind + (ev.tip ? " (" + ev.tip + ")" : "") + " at " + ev.t.toFixed(4) + " s" }); });
  const shade = E.map((e, i) => ({ a: e.window[0], b: e.window[1], colour: COLOURS[i % 4] }));
  const common = { x0: TMIN, x1: TMAX, xlabel: "time (s)", events, shade, legend: true, bands: DATA.strokes, marks: timeMarks() };
  const sets = [
    ["wing and leg angles: reference (dashed) and simulated", "angle (deg)", (e, c) => [
      { x: e.s.t, y: e.s.tw.map(deg), colour: c, label: e.name + " wing", legend: true }, { x: e.s.t, y: e.s.twr.map(deg), colour: c, dash: "4 3", label: e.name + " wing reference" },
      { x: e.s.t, y: e.s.tl.map(deg), colour: c, width: 0.8, label: e.name + " leg" }, { x: e.s.t, y: e.s.tlr.map(deg), colour: c, dash: "2 3", width: 0.8, label: e.name + " leg reference" }]],
    ["body roll", "roll (deg)", (e, c) => [{ x: e.s.t, y: e.s.roll.map(deg), colour: c, label: e.name, legend: true }]],
    ["CoM height", "z_C (mm)", (e, c) => [{ x: e.s.t, y: e.s.cz.map((v) => 1e3 * v), colour: c, label: e.name, legend: true }]],
    ["energy: kinetic (dotted), potential (dashed), total", "energy (mJ)", (e, c) => [
      { x: e.s.t, y: e.s.ke.map((v) => 1e3 * v), colour: c, dash: "1 2", label: e.name + " kinetic" }, { x: e.s.t, y: e.s.pe.map((v) => 1e3 * v), colour: c, dash: "5 3", label: e.name + " potential" },
      { x: e.s.t, y: e.s.ke.map((v, i) => 1e3 * (v + e.s.pe[i])), colour: c, label: e.name + " total", legend: true }]],
  ];
  for (const [title, ylabel, f] of sets) {
    const series = [];
    E.forEach((e, i) => series.push(...f(e, COLOURS[i % 4])));
    const p = plot(box, title, ylabel, series, common);
    if (!firstPlot) firstPlot = p;
    const cur = el("line", { y1: 22, y2: 140, stroke: "#000", "stroke-width": 0.8 }, p.svg);
    cursors.push({ node: cur, X: p.X });
  }
  const land = document.getElementById("landscapes");
  E.forEach((e, i) => {
    const lim = Math.PI / 4;
    const lx = e.landscape.map((p) => deg(p[0])), ly = e.landscape.map((p) => 1e3 * p[1]);
    const path = { x: [], y: [] };
    // From the wing stop on (Fig. 5): before it the wings lift the body from the closed pose.
    for (let k = 0; k < e.s.t.length; k++) if (e.s.t[k] >= e.window[0] && Math.abs(e.s.roll[k]) <= lim) { path.x.push(deg(e.s.roll[k])); path.y.push(1e3 * (e.s.ke[k] + e.s.pe[k])); }
    const p = plot(land, e.name + ": energy from wing stop on the landscape", "energy (mJ)",
      [{ x: lx, y: ly, colour: "#1f4e9e", label: "potential energy landscape", legend: true }, { x: path.x, y: path.y, colour: "#d01010", label: "mechanical energy (trajectory)", legend: true }],
      { x0: -45, x1: 45, xlabel: "body roll (deg, positive clockwise)", w: 440, h: 240, legend: true, hlines: [{ y: 1e3 * e.barrier_top, colour: "#555", label: "barrier crest: E_min + E_barrier" }], extraY: [1e3 * e.barrier_top] });
    const dot = el("circle", { r: 4, fill: "#d01010", stroke: "#000" }, p.svg);
    cursors.push({ dot, X: p.X, Y: p.Y, e });
  });
}
function drawCursors() {
  for (const c of cursors) {
    if (c.node) { const x = c.X(now); c.node.setAttribute("x1", x); c.node.setAttribute("x2", x); continue; }
    const k = indexAt(c.e, now), roll = c.e.s.roll[k] * 180 / Math.PI;
    c.dot.setAttribute("cx", c.X(Math.max(-45, Math.min(45, roll))));
    c.dot.setAttribute("cy", c.Y(1e3 * (c.e.s.ke[k] + c.e.s.pe[k])));
  }
}

// ---- controls
const slider = document.getElementById("time");
slider.min = TMIN; slider.max = TMAX; slider.step = 1 / HZ; slider.value = TMIN;
function setTime(t) { now = Math.max(TMIN, Math.min(TMAX, t)); slider.value = now; draw(); }
function draw() {
  drawRobot(); drawCursors();
  document.getElementById("clock").textContent = "t = " + now.toFixed(3) + " s";
}
const allEvents = [...new Set(E.flatMap((e) => e.events.map((ev) => ev.t)))].sort((a, b) => a - b);
document.getElementById("play").onclick = () => { playing = !playing; lastFrame = null; document.getElementById("play").textContent = playing ? "pause" : "play"; if (playing) requestAnimationFrame(tick); };
document.getElementById("prev").onclick = () => { const t = allEvents.filter((v) => v < now - 1e-9).pop(); if (t !== undefined) setTime(t); };
document.getElementById("next").onclick = () => { const t = allEvents.find((v) => v > now + 1e-9); if (t !== undefined) setTime(t); };
slider.oninput = () => setTime(parseFloat(slider.value));
document.getElementById("overlay").onchange = layoutRobot;
function tick(ts) {
  if (!playing) return;
  if (lastFrame !== null) {
    const dt = (ts - lastFrame) / 1000 * parseFloat(document.getElementById("speed").value);
    if (now + dt >= TMAX) { setTime(TMAX); playing = false; document.getElementById("play").textContent = "play"; return; }
    setTime(now + dt);
  }
  lastFrame = ts;
  requestAnimationFrame(tick);
}

// ---- the probe: drawn positions read back from the drawing, in metres (for tests)
function probe() {
  const out = { t: now, errors, engines: [] };
  E.forEach((e, i) => {
    const p = parts[i], back = (n) => [(parseFloat(n.getAttribute("cx")) - p.ox) / p.scale + bounds.x0, (p.oy - parseFloat(n.getAttribute("cy"))) / p.scale + bounds.z0];
    const k = parseInt(p.g.getAttribute("data-sample"), 10);
    out.engines.push({ name: e.name, sample: k, sample_t: e.s.t[k], body: back(p.body), left_tip: back(p.left), right_tip: back(p.right), leg_tip: back(p.leg) });
  });
  out.bars = [...document.querySelectorAll("#budget rect.bar")].map((r) => ({ engine: r.getAttribute("data-engine"), term: r.getAttribute("data-term"), from: 1e-3 * budgetY(parseFloat(r.getAttribute("data-from"))), to: 1e-3 * budgetY(parseFloat(r.getAttribute("data-to"))) }));
  out.barriers = [...document.querySelectorAll("#budget line.barrier")].map((l) => ({ engine: l.getAttribute("data-engine"), E_barrier: 1e-3 * budgetY(parseFloat(l.getAttribute("y1"))) }));
  const fp = firstPlot.svg;
  out.marks = [...fp.querySelectorAll("line.mark")].map((l) => ({ kind: l.getAttribute("data-kind"), engine: l.getAttribute("data-engine"), t: firstPlot.Xinv(parseFloat(l.getAttribute("x1"))) }));
  out.strokes = [...fp.querySelectorAll("rect.stroke-band")].map((r) => ({ number: parseInt(r.getAttribute("data-number"), 10), t_start: firstPlot.Xinv(parseFloat(r.getAttribute("x"))), t_end: firstPlot.Xinv(parseFloat(r.getAttribute("x")) + parseFloat(r.getAttribute("width"))) }));
  document.getElementById("probe").textContent = JSON.stringify(out);
}
buildBudget();
buildPlots();
layoutRobot();
const m = /t=([0-9.eE+-]+)/.exec(location.hash);
setTime(m ? parseFloat(m[1]) : TMIN);
probe();
window.addEventListener("hashchange", () => { const h = /t=([0-9.eE+-]+)/.exec(location.hash); if (h) { setTime(parseFloat(h[1])); probe(); } });
)JS";

constexpr const char* kStyle = R"CSS(
body { font: 13px sans-serif; margin: 16px; color: #111; }
table { border-collapse: collapse; margin: 8px 0; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: right; }
th { background: #f3f3f3; }
#controls { margin: 8px 0; }
#controls button, #controls select { margin-right: 6px; }
#time { width: 500px; vertical-align: middle; }
svg.plot { display: block; margin: 4px 0; }
#landscapes svg.plot { display: inline-block; }
.title { font-weight: bold; font-size: 12px; }
.tick { font-size: 10px; fill: #444; }
.axis { font-size: 11px; }
.grid { stroke: #e4e4e4; }
.zero { stroke: #888; }
#why li { margin: 4px 0; }
#errors { color: #b00; }
#probe { display: none; }
.legend span { margin-right: 14px; }
)CSS";

/// The "Why they differ" section: the budget bars (drawn by the script) and, when the page holds
/// the template against anchors, explain's cause and deciding term per anchor.
std::string WhySection(const ViewInput& in) {
  std::ostringstream h;
  h << "<h2>Why they differ</h2>\n<svg id=\"budget\" width=\"900\" height=\"260\" viewBox=\"0 0 "
       "900 260\"></svg>\n";
  if (in.why.is_null()) {
    h << "<p>No cause named: the page holds no template and anchor to compare (<code>--engine "
         "all</code> does).</p>\n";
    return h.str();
  }
  h << "<ul id=\"why\">\n";
  for (const nlohmann::json& c : in.why["comparisons"]) {
    const std::string an = c["anchor"].get<std::string>();
    h << "<li><b>" << Escape(an) << "</b> " << Escape(c["anchor_outcome"].get<std::string>())
      << ", template " << Escape(c["template_outcome"].get<std::string>()) << ": cause <code>"
      << Escape(c["cause"].get<std::string>()) << "</code>";
    if (c["differs"].get<bool>()) {
      h << ", deciding term: " << Escape(c["deciding_term"].get<std::string>()) << ". "
        << Escape(c["because"].get<std::string>()) << ". Confirmed by: "
        << Escape(c.value("confirmed_by", nlohmann::json()).is_string()
                      ? c["confirmed_by"].get<std::string>()
                      : std::string("none"));
    }
    if (!c["divergence"].is_null()) {
      char at[32];
      std::snprintf(at, sizeof at, "%.3f", c["divergence"]["t_s"].get<double>());
      h << ". First divergence of the tips' contacts at " << at
        << " s (dashed on the time plots): " << Escape(c["divergence"]["what"].get<std::string>());
    }
    h << ".</li>\n";
  }
  h << "</ul>\n<p>The causes are those of <code>selfright explain --causes</code> "
       "(docs/compare.md); <code>selfright explain</code> prints the same with each engine's state "
       "at the divergence. Solid lines on the time plots: each engine's roll-over; grey bars: the "
       "leg strokes, numbered from the budget's.</p>\n";
  return h.str();
}

}  // namespace

std::string TrialViewHtml(const ViewInput& in) {
  nlohmann::json data;
  data["sample_hz"] = in.sample_hz;
  data["engines"] = nlohmann::json::array();
  for (const ViewEngine& e : in.engines) data["engines"].push_back(EngineJson(e));
  data["strokes"] = nlohmann::json::array();
  for (const ViewStroke& st : in.strokes)
    data["strokes"].push_back(
        {{"t_start", st.t_start}, {"t_end", st.t_end}, {"number", st.number}});
  data["why"] = in.why;
  std::string json = data.dump();
  // "</" inside the script would end it: write it as "<\/", which JSON reads back as "</".
  for (std::size_t p = json.find("</"); p != std::string::npos; p = json.find("</", p + 3))
    json.replace(p, 2, "<\\/");

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>selfright "
       "trial: "
    << Escape(in.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  h << "<h1>selfright trial: " << Escape(in.title) << "</h1>\n<p><code>" << Escape(in.command)
    << "</code></p>\n";
  h << "<table>\n<tr><th>engine</th><th>outcome</th><th>side</th><th>t (s)</th><th>E_cum "
       "(mJ)</th><th>E_barrier (mJ)</th>"
       "<th>E_cum - E_barrier (mJ)</th><th>reason</th></tr>\n";
  for (const ViewEngine& e : in.engines) {
    const model::EnergyBudget& b = e.result.budget;
    char row[256];
    std::snprintf(row, sizeof row, "<td>%+.3f</td><td>%.3f</td><td>%+.3f</td>", 1e3 * b.E_cum,
                  1e3 * b.E_barrier, 1e3 * b.margin);
    h << "<tr><td style=\"text-align:left\">" << Escape(e.name) << "</td><td>"
      << model::OutcomeName(e.result.outcome) << "</td><td>" << Escape(e.result.side) << "</td><td>"
      << (e.result.t_success >= 0 ? Fixed4(e.result.t_success) : std::string()) << "</td>" << row
      << "<td style=\"text-align:left\">" << Escape(e.result.reason) << "</td></tr>\n";
  }
  h << "</table>\n" << WhySection(in);
  h << "<div id=\"controls\"><button id=\"play\">play</button><button id=\"prev\">&#9664; "
       "event</button>"
       "<button id=\"next\">event &#9654;</button> speed <select "
       "id=\"speed\"><option>0.1</option><option>0.25</option>"
       "<option selected>0.5</option><option>1</option><option>2</option></select> <input "
       "id=\"time\" type=\"range\"> "
       "<span id=\"clock\"></span> <label><input id=\"overlay\" type=\"checkbox\" checked> "
       "overlay</label></div>\n";
  h << "<p class=\"legend\">Wing tips: <span style=\"color:#1f4e9e\">&#9679; stuck</span><span "
       "style=\"color:#ff8c00\">&#9679; "
       "sliding</span><span style=\"color:#b0b0b0\">&#9679; off the ground</span>. Ticks at the "
       "top of each plot: events "
       "(hover for kind and time); shaded: each engine's energy-budget window. Landscapes: the "
       "potential energy over body "
       "roll at wing angle A_W and the leg angle where the first stroke ends (the one E_barrier is "
       "measured on), its crest "
       "dashed, and the mechanical energy from wing stop on. Samples at "
    << model::FormatDouble(in.sample_hz) << " Hz.</p>\n";
  h << "<svg id=\"robot\" width=\"900\" height=\"300\" viewBox=\"0 0 900 300\"></svg>\n<div "
       "id=\"plots\"></div>\n"
       "<div id=\"landscapes\"></div>\n<pre id=\"errors\"></pre>\n<pre id=\"probe\"></pre>\n";
  h << "<script>\nconst DATA = " << json << ";\n" << kScript << "</script>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace selfright::compare
