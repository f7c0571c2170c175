// The replay of one skilldsl run: the tree coloured by status, the blackboard, the events and the plots at
// the time of the slider, which the video (when there is one) drives while it plays. Plain JS, no network.
"use strict";

const COLOURS = {SUCCESS: "#a5d6a7", FAILURE: "#ef9a9a", RUNNING: "#ffe082", SKIPPED: "#b3e5fc", INVALID: "#eeeeee"};
const data = JSON.parse(document.getElementById("replay-data").textContent);
const events = data.events;
const duration = data.duration;
const video = document.getElementById("video");
const slider = document.getElementById("slider");
const playButton = document.getElementById("play");
const SVG = "http://www.w3.org/2000/svg";
let current = 0;
let playing = false;
let lastFrame = null;

function element(tag, attributes, text) {
  const node = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes || {})) node.setAttribute(name, value);
  if (text !== undefined) node.textContent = text;
  return node;
}

function svgElement(tag, attributes) {
  const node = document.createElementNS(SVG, tag);
  for (const [name, value] of Object.entries(attributes || {})) node.setAttribute(name, value);
  return node;
}

function lastName(path) {
  return path.slice(path.lastIndexOf("/") + 1);
}

// -- the state of the run at a time: every event at or before it, in order ---------------------------------
function eventsUntil(t) {
  let low = 0, high = events.length;
  while (low < high) {
    const middle = (low + high) >> 1;
    if (events[middle].t <= t + 1e-9) low = middle + 1; else high = middle;
  }
  return low;
}

function stateAt(t) {
  const status = {}, message = {}, blackboard = {};
  const end = eventsUntil(t);
  for (let i = 0; i < end; i++) {
    const e = events[i];
    if (e.event === "status") {
      status[e.node] = e.to;
      message[e.node] = e.message || "";
    } else if (e.event === "feedback") {
      message[e.node] = e.message || "";
    } else if (e.event === "blackboard") {
      blackboard[e.key] = {value: e.value, writer: e.writer};
    }
  }
  return {status, message, blackboard};
}

// -- the tree ---------------------------------------------------------------------------------------------
const rows = {};

function buildTree() {
  const container = document.getElementById("tree");
  for (const node of data.outline) {
    const row = element("div", {class: "node", "data-path": node.node, "data-status": "INVALID"});
    row.style.paddingLeft = (node.depth * 16) + "px";
    const label = element("span", {class: "label", title: node.node}, lastName(node.node));
    const type = element("span", {class: "type"}, node.kind || node.type || "");
    const message = element("span", {class: "message"}, "");
    row.append(label, type, message);
    container.append(row);
    rows[node.node] = {row, label, message};
  }
  const legend = document.getElementById("legend");
  for (const [status, colour] of Object.entries(COLOURS)) {
    const key = element("span", {}, status);
    key.style.background = colour;
    legend.append(key);
  }
}

function showTree(state) {
  for (const [path, parts] of Object.entries(rows)) {
    const status = state.status[path] || "INVALID";
    parts.row.dataset.status = status;
    parts.label.style.background = COLOURS[status] || COLOURS.INVALID;
    parts.message.textContent = state.message[path] || "";
    parts.message.title = parts.message.textContent;
  }
}

// -- the blackboard ------------------------------------------------------------------------------------------
function showBlackboard(state) {
  const body = document.querySelector("#blackboard tbody");
  body.replaceChildren();
  for (const key of Object.keys(state.blackboard).sort()) {
    const entry = state.blackboard[key];
    const row = element("tr", {"data-key": key});
    row.append(element("td", {class: "key"}, key), element("td", {class: "value"}, JSON.stringify(entry.value)),
               element("td", {class: "writer"}, entry.writer || ""));
    body.append(row);
  }
}

// -- the event list: halts, failures with their reasons, learning, skills' ends, the end of the run -----------
const kinds = {};
for (const node of data.outline) kinds[node.node] = node;

function notable(e) {
  const node = kinds[e.node] || {};
  if (e.event === "halted") return {css: "halted", text: `${lastName(e.node)} halted: ${e.reason}`};
  if (e.event === "summary") {
    return {css: e.status === "SUCCESS" ? "" : "failure", text: `run ended ${e.status}${e.reason ? ": " + e.reason : ""}`};
  }
  if (e.event !== "status") return null;
  if (/Learn/.test(node.type || "") && (e.to === "SUCCESS" || e.to === "FAILURE")) {
    return {css: "learn", text: `${lastName(e.node)} ${e.to}${e.message ? ": " + e.message : ""}`};
  }
  if (e.to === "FAILURE" && node.kind !== "condition" && (e.message || node.depth === 0)) {
    return {css: "failure", text: `${lastName(e.node)} FAILURE${e.message ? ": " + e.message : ""}`};
  }
  if (node.kind === "skill" && e.to === "SUCCESS") return {css: "", text: `${lastName(e.node)} SUCCESS`};
  return null;
}

const listed = [];

function buildEvents() {
  const list = document.getElementById("events");
  for (const e of events) {
    const item = notable(e);
    if (item === null) continue;
    const li = element("li", {class: item.css, "data-t": String(e.t), title: e.node || ""},
                       `${e.t.toFixed(2)} s  ${item.text}`);
    li.addEventListener("click", () => { pause(); setTime(e.t); });
    list.append(li);
    listed.push({li, t: e.t});
  }
}

function showEvents(t) {
  for (const {li, t: when} of listed) li.classList.toggle("past", when > t + 1e-9);
}

// -- the wrist camera ---------------------------------------------------------------------------------------
function showWrist(t) {
  const figure = document.getElementById("wrist-figure");
  if (!data.wrist.length) { figure.style.display = "none"; return; }
  let latest = null;
  for (const frame of data.wrist) if (frame.t <= t + 1e-9) latest = frame;
  const image = document.getElementById("wrist");
  const caption = document.getElementById("wrist-caption");
  if (latest === null) {
    image.removeAttribute("src");
    caption.textContent = "wrist camera: no observation yet";
  } else {
    if (image.getAttribute("src") !== latest.src) image.setAttribute("src", latest.src);
    const tags = latest.markers.length ? "tags " + latest.markers.join(", ") : "no tag found";
    caption.textContent = `wrist camera at ${latest.t.toFixed(2)} s: ${tags}`;
  }
}

// -- plots: TCP path seen from above, and curves over time with a cursor --------------------------------------
const cursors = [];
const W = 270, H = 150, PAD = 36;

// the range of values, at least minSpan wide (sensor noise on a still robot should not fill a plot)
function extent(values, minSpan) {
  let low = Math.min(...values), high = Math.max(...values);
  const grow = Math.max(minSpan - (high - low), 0) / 2;
  return [low - grow, high + grow];
}

function axisLabels(svg, xr, yr) {
  const fmt = (v) => (Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) < 1e-3 ? "0" : v.toPrecision(3));
  const style = {"font-size": "9", fill: "#666"};
  svg.append(Object.assign(svgElement("text", {x: PAD, y: H - 4, ...style}), {textContent: fmt(xr[0])}));
  svg.append(Object.assign(svgElement("text", {x: W - 4, y: H - 4, "text-anchor": "end", ...style}),
                           {textContent: fmt(xr[1])}));
  svg.append(Object.assign(svgElement("text", {x: 2, y: H - PAD, ...style}), {textContent: fmt(yr[0])}));
  svg.append(Object.assign(svgElement("text", {x: 2, y: 10, ...style}), {textContent: fmt(yr[1])}));
}

function plotFrame(title) {
  const box = element("div", {class: "plot"});
  box.append(element("div", {class: "title"}, title));
  const svg = svgElement("svg", {width: W, height: H, viewBox: `0 0 ${W} ${H}`});
  box.append(svg);
  document.getElementById("plots").append(box);
  return svg;
}

function scaler(range, from, to) {
  return (v) => from + (v - range[0]) / (range[1] - range[0]) * (to - from);
}

function timePlot(title, columns, colours, minSpan) {
  const series = data.series;
  const t = series.t;
  const svg = plotFrame(title);
  const all = [].concat(...columns.map((c) => series[c]));
  const xr = [0, Math.max(duration, 1e-6)], yr = extent(all, minSpan);
  const sx = scaler(xr, PAD, W - 4), sy = scaler(yr, H - PAD, 6);
  columns.forEach((column, i) => {
    const points = t.map((time, k) => `${sx(time).toFixed(1)},${sy(series[column][k]).toFixed(1)}`).join(" ");
    svg.append(svgElement("polyline", {points, fill: "none", stroke: colours[i], "stroke-width": "1.2"}));
    svg.append(Object.assign(svgElement("text", {x: PAD + 40 + 44 * i, y: 10, "font-size": "10",
                                                  fill: colours[i]}), {textContent: column}));
  });
  axisLabels(svg, xr, yr);
  const line = svgElement("line", {y1: 4, y2: H - PAD, stroke: "#263238", "stroke-width": "1"});
  svg.append(line);
  cursors.push((time) => { const x = sx(time); line.setAttribute("x1", x); line.setAttribute("x2", x); });
}

function pathPlot() {
  const series = data.series;
  const svg = plotFrame("TCP path from above (x, y) [m]");
  const xr = extent(series.x, 0.1), yr = extent(series.y, 0.1);
  const span = Math.max(xr[1] - xr[0], yr[1] - yr[0]);
  const mid = [(xr[0] + xr[1]) / 2, (yr[0] + yr[1]) / 2];
  const xs = [mid[0] - span / 2, mid[0] + span / 2], ys = [mid[1] - span / 2, mid[1] + span / 2];
  // x away from the robot drawn upwards, y to the left: the view of someone standing behind the arm
  const px = scaler(ys, W - 4, PAD), py = scaler(xs, H - PAD, 6);
  const points = series.t.map((_, k) => `${px(series.y[k]).toFixed(1)},${py(series.x[k]).toFixed(1)}`).join(" ");
  svg.append(svgElement("polyline", {points, fill: "none", stroke: "#1565c0", "stroke-width": "1.2"}));
  axisLabels(svg, [ys[1], ys[0]], xs);
  svg.append(Object.assign(svgElement("text", {x: W / 2, y: H - 4, "font-size": "9", fill: "#666"}),
                           {textContent: "y"}));
  svg.append(Object.assign(svgElement("text", {x: 4, y: H / 2, "font-size": "9", fill: "#666"}), {textContent: "x"}));
  const dot = svgElement("circle", {r: 4, fill: "#e65100"});
  svg.append(dot);
  cursors.push((time) => {
    const k = sampleAt(time);
    dot.setAttribute("cx", px(series.y[k]));
    dot.setAttribute("cy", py(series.x[k]));
  });
}

function sampleAt(time) {
  const t = data.series.t;
  let low = 0, high = t.length - 1;
  while (low < high) {
    const middle = (low + high + 1) >> 1;
    if (t[middle] <= time + 1e-9) low = middle; else high = middle - 1;
  }
  return low;
}

function buildPlots() {
  if (!data.series || !data.series.t || !data.series.t.length) return;
  pathPlot();
  timePlot("TCP height z [m] and gripper opening", ["z", "gripper"], ["#1565c0", "#6a1b9a"], 0.1);
  timePlot("force [N]", ["fx", "fy", "fz"], ["#c62828", "#2e7d32", "#1565c0"], 1.0);
  timePlot("torque [N m]", ["tx", "ty", "tz"], ["#c62828", "#2e7d32", "#1565c0"], 0.1);
}

// -- time: the slider, play/pause and the video ----------------------------------------------------------------
function setTime(t, fromVideo) {
  current = Math.min(Math.max(t, 0), duration);
  slider.value = String(current);
  document.getElementById("time").textContent = `${current.toFixed(2)} s / ${duration.toFixed(2)} s`;
  document.body.dataset.time = String(current);
  const state = stateAt(current);
  showTree(state);
  showBlackboard(state);
  showEvents(current);
  showWrist(current);
  for (const cursor of cursors) cursor(current);
  if (video && !fromVideo && Math.abs(video.currentTime - current) > 1e-3) video.currentTime = current;
}

function tick(now) {
  if (!playing) return;
  if (video) {
    setTime(video.currentTime, true);
    if (video.ended || video.currentTime >= duration) { pause(); return; }
  } else {
    const elapsed = lastFrame === null ? 0 : (now - lastFrame) / 1000;
    lastFrame = now;
    setTime(current + elapsed);
    if (current >= duration) { pause(); return; }
  }
  requestAnimationFrame(tick);
}

function play() {
  if (current >= duration) setTime(0);
  playing = true;
  lastFrame = null;
  playButton.textContent = "Pause";
  if (video) {
    video.play().then(() => requestAnimationFrame(tick)).catch((error) => {
      console.warn("the video does not play:", error.message);
      pause();
    });
  } else {
    requestAnimationFrame(tick);
  }
}

function pause() {
  playing = false;
  playButton.textContent = "Play";
  if (video && !video.paused) video.pause();
}

function start() {
  document.getElementById("title").textContent = data.title;
  document.getElementById("outcome").textContent = data.outcome;
  slider.max = String(duration);
  buildTree();
  buildEvents();
  buildPlots();
  slider.addEventListener("input", () => { pause(); setTime(parseFloat(slider.value)); });
  playButton.addEventListener("click", () => (playing ? pause() : play()));
  if (video) video.addEventListener("ended", pause);
  setTime(0);
}

start();
