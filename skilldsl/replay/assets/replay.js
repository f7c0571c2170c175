// The replay of one skilldsl run: the tree coloured by status, the blackboard, the events and the plots at
// the time of the slider, which the video (when there is one) drives while it plays. Plain JS, no network --
// except for a live run (data.live, skilldsl run --live): then the run so far comes over a WebSocket of the
// page's own server, grows as it ticks, and the page sends the controller's commands back (the live section at
// the end); when the run ends the page is its replay.
"use strict";

const COLOURS = {SUCCESS: "#a5d6a7", FAILURE: "#ef9a9a", RUNNING: "#ffe082", SKIPPED: "#b3e5fc", INVALID: "#eeeeee"};
const data = JSON.parse(document.getElementById("replay-data").textContent);
const events = data.events;
let duration = data.duration;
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
  const status = {}, message = {}, blackboard = {}, forced = {}, pending = {};
  const end = eventsUntil(t);
  for (let i = 0; i < end; i++) {
    const e = events[i];
    if (e.event === "forced") {
      pending[e.node] = e.status;
    } else if (e.event === "status") {
      status[e.node] = e.to;
      message[e.node] = e.message || "";
      forced[e.node] = pending[e.node] === e.to;   // the status a forced event announced
      delete pending[e.node];
    } else if (e.event === "feedback") {
      message[e.node] = e.message || "";
    } else if (e.event === "blackboard") {
      blackboard[e.key] = {value: e.value, writer: e.writer};
    }
  }
  return {status, message, blackboard, forced};
}

// -- the tree ---------------------------------------------------------------------------------------------
const rows = {};
const kinds = {};

function buildTree() {
  const container = document.getElementById("tree");
  container.replaceChildren();
  for (const key of Object.keys(rows)) delete rows[key];
  for (const node of data.outline) {
    kinds[node.node] = node;
    const row = element("div", {class: "node", "data-path": node.node, "data-status": "INVALID"});
    row.style.paddingLeft = (node.depth * 16) + "px";
    const marks = element("span", {class: "marks"}, "");
    const label = element("span", {class: "label", title: node.node}, lastName(node.node));
    const type = element("span", {class: "type"}, node.kind || node.type || "");
    const message = element("span", {class: "message"}, "");
    row.append(marks, label, type, message);
    label.addEventListener("click", () => selectNode(node.node));
    container.append(row);
    rows[node.node] = {row, label, message, marks};
  }
}

function buildLegend() {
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
    parts.label.classList.toggle("forced", Boolean(state.forced[path]));
    parts.row.dataset.forced = state.forced[path] ? "true" : "false";
    parts.message.textContent = state.message[path] || "";
    parts.message.title = parts.message.textContent;
  }
}

// a node clicked in the tree: only a live page does something with it (the live section)
let selectNode = () => {};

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
function notable(e) {
  const node = kinds[e.node] || {};
  if (e.event === "halted") return {css: "halted", text: `${lastName(e.node)} halted: ${e.reason}`};
  if (e.event === "forced") return {css: "forced", text: `${lastName(e.node)} forced ${e.status}${e.once ? " (once)" : ""}`};
  if (e.event === "paused") {
    const where = e.node ? `${e.when} ${lastName(e.node)}` : "between ticks";
    return {css: "paused", text: `paused ${where} (${e.reason})`};
  }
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
let eventsListed = 0;

function buildEvents() {
  const list = document.getElementById("events");
  for (; eventsListed < events.length; eventsListed++) {
    const e = events[eventsListed];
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
  figure.style.display = data.wrist.length ? "" : "none";
  if (!data.wrist.length) return;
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

// -- the overview camera's stills (a live run without a video) ---------------------------------------------
function showOverview(t) {
  const frames = data.overview || [];
  const figure = document.getElementById("overview-figure");
  figure.hidden = video !== null || !frames.length;
  if (figure.hidden) return;
  let latest = frames[0];
  for (const frame of frames) if (frame.t <= t + 1e-9) latest = frame;
  const image = document.getElementById("overview");
  if (image.getAttribute("src") !== latest.src) image.setAttribute("src", latest.src);
  document.getElementById("overview-caption").textContent = `overview camera at ${latest.t.toFixed(2)} s`;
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
  document.getElementById("plots").replaceChildren();
  cursors.length = 0;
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
  showOverview(current);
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
  buildLegend();
  buildTree();
  buildEvents();
  buildPlots();
  slider.addEventListener("input", () => { pause(); setTime(parseFloat(slider.value)); });
  playButton.addEventListener("click", () => (playing ? pause() : play()));
  if (video) video.addEventListener("ended", pause);
  setTime(0);
  if (data.live) startLive(data.live);
}

// -- a live run: the page's own server sends the run so far, then what comes; the page sends commands back ----
let socket = null;
let following = true;   // the slider stays at the run's latest time until the user moves it
let control = {stopped: null, breakpoints: [], forces: []};
let selected = null;
let ended = false;
let drawPending = false;
let plotsDrawn = 0;
const PLOT_PERIOD = 500;   // [ms] between two redraws of the growing plots

function send(command) {
  if (socket !== null && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(command));
}

// append the items of ``part`` ({start, items}) that ``list`` does not hold yet
function appendPart(list, part) {
  if (!part) return;
  for (let i = list.length - part.start; i < part.items.length; i++) if (i >= 0) list.push(part.items[i]);
}

function titleOf(start) {
  return `${start.task || "run"} on ${start.robot || "a robot"}, seed ${start.seed === undefined ? "-" : start.seed}`;
}

function takeOutline() {
  if (data.outline.length || !events.length || events[0].event !== "start") return;
  data.outline = events[0].tree || [];
  data.title = titleOf(events[0]);
  buildTree();
}

function applySnapshot(snapshot) {
  events.length = 0;
  for (const e of snapshot.events) events.push(e);
  Object.assign(data, {title: snapshot.title, outcome: snapshot.outcome, outline: snapshot.outline || [],
                       series: snapshot.series, wrist: snapshot.wrist || [], overview: snapshot.overview || []});
  control = snapshot.control && snapshot.control.breakpoints ? snapshot.control : control;
  ended = ended || Boolean(snapshot.ended);
  document.getElementById("events").replaceChildren();
  listed.length = 0;
  eventsListed = 0;
  buildTree();
  takeOutline();
  buildEvents();
  plotsDrawn = 0;
  redraw();
}

function applyUpdate(update) {
  appendPart(events, update.events);
  takeOutline();
  if (update.series) {
    if (!data.series || !data.series.t) data.series = Object.fromEntries(Object.keys(update.series.columns).map((c) => [c, []]));
    for (const [column, values] of Object.entries(update.series.columns)) {
      appendPart(data.series[column], {start: update.series.start, items: values});
    }
  }
  appendPart(data.wrist, update.wrist);
  appendPart(data.overview, update.overview);
  if (update.control) control = update.control;
  if (update.outcome) data.outcome = update.outcome;
  if (update.ended) ended = true;
  buildEvents();
  redraw();
}

function latestTime() {
  let latest = events.length ? events[events.length - 1].t || 0 : 0;
  if (data.series && data.series.t && data.series.t.length) latest = Math.max(latest, data.series.t[data.series.t.length - 1]);
  return latest;
}

// at most one redraw per 50 ms however fast the messages come
function redraw() {
  if (drawPending) return;
  drawPending = true;
  setTimeout(() => { drawPending = false; draw(); }, 50);
}

function draw() {
  duration = latestTime();
  slider.max = String(duration);
  document.getElementById("title").textContent = data.title;
  document.getElementById("outcome").textContent = ended
    ? `${data.outcome || "ended"}: the run has ended, this page is its replay` : data.outcome;
  const now = Date.now();
  if (ended || now - plotsDrawn >= PLOT_PERIOD) {
    buildPlots();
    plotsDrawn = now;
  }
  setTime(following || ended && current > duration ? duration : current);
  showControl();
}

function showControl() {
  const stopped = ended ? null : control.stopped;
  document.body.dataset.liveState = ended ? "ended" : stopped ? "paused" : "running";
  document.getElementById("live-bar").hidden = ended;
  document.getElementById("follow").hidden = ended || following;
  let text = "running";
  if (stopped) {
    const where = stopped.node ? `${stopped.when} '${stopped.node}'` : "between ticks";
    text = `paused ${where} (${stopped.reason}) at ${stopped.t.toFixed(2)} s, tick ${stopped.tick}`;
  }
  document.getElementById("live-state").textContent = ended ? "" : text;
  document.getElementById("live-pause").disabled = Boolean(stopped);
  for (const id of ["live-step", "live-finish", "live-resume"]) document.getElementById(id).disabled = !stopped;
  const breaks = {}, forces = {};
  for (const b of control.breakpoints || []) (breaks[b.node] = breaks[b.node] || new Set()).add(b.when);
  for (const f of control.forces || []) forces[f.node] = f;
  for (const [path, parts] of Object.entries(rows)) {
    const when = breaks[path] || new Set(), force = forces[path];
    parts.marks.textContent = (when.has("before") ? "\u25cf" : "") + (when.has("after") ? "\u25cb" : "") + (force ? "\u2691" : "");
    parts.marks.title = [...when].map((w) => `breakpoint ${w}`).concat(force ? [`forced ${force.status}${force.once ? " once" : ""}`] : []).join(", ");
    parts.row.dataset.breakpoints = [...when].sort().join(" ");
    parts.row.dataset.force = force ? force.status + (force.once ? ":once" : "") : "";
    parts.row.classList.toggle("stopped", Boolean(stopped && stopped.node === path));
    // stopped in the middle of a tick: the ancestors are being ticked, their status comes when the tick ends
    parts.row.classList.toggle("on-path", Boolean(stopped && stopped.node && stopped.node.startsWith(path + "/")));
    parts.row.classList.toggle("selected", path === selected);
  }
  const tools = document.getElementById("node-tools");
  tools.hidden = ended || selected === null;
  if (!tools.hidden) {
    document.getElementById("node-tools-name").textContent = selected;
    const when = breaks[selected] || new Set(), force = forces[selected];
    for (const button of tools.querySelectorAll("button")) {
      const action = button.dataset.action;
      const on = action === "break-before" ? when.has("before") : action === "break-after" ? when.has("after")
        : action.startsWith("force-") ? Boolean(force && action === `force-${force.status}`) : false;
      button.classList.toggle("on", on);
    }
  }
}

function nodeAction(action) {
  if (selected === null) return;
  const breaks = new Set((control.breakpoints || []).filter((b) => b.node === selected).map((b) => b.when));
  if (action === "break-before" || action === "break-after") {
    const when = action.slice(6);
    send({command: "break", node: selected, when, on: !breaks.has(when)});
  } else if (action.startsWith("force-")) {
    send({command: "force", node: selected, status: action.slice(6), once: document.getElementById("force-once").checked});
  } else if (action === "unforce") {
    send({command: "force", node: selected, status: null});
  } else if (action === "finish") {
    send({command: "finish", node: selected});
  }
}

function connect(live) {
  const token = new URLSearchParams(location.search).get("token") || "";
  socket = new WebSocket(`ws://${location.host}${live.socket}?token=${encodeURIComponent(token)}`);
  socket.addEventListener("message", (message) => {
    const received = JSON.parse(message.data);
    if (received.type === "snapshot") applySnapshot(received.data);
    else if (received.type === "update") applyUpdate(received);
    else if (received.type === "error") document.getElementById("live-message").textContent = received.message;
  });
  socket.addEventListener("close", () => {
    if (!ended) {
      ended = true;
      data.outcome = "the connection to the run was lost";
      redraw();
    }
  });
}

function startLive(live) {
  document.body.classList.add("live");
  document.getElementById("live-bar").hidden = false;
  for (const verb of ["pause", "step", "finish", "resume", "halt"]) {
    document.getElementById(`live-${verb}`).addEventListener("click", () => {
      document.getElementById("live-message").textContent = "";
      send({command: verb});
    });
  }
  for (const button of document.querySelectorAll("#node-tools button")) {
    button.addEventListener("click", () => nodeAction(button.dataset.action));
  }
  slider.addEventListener("input", () => { following = ended ? following : false; showControl(); });
  document.getElementById("follow").addEventListener("click", () => { following = true; redraw(); });
  selectNode = (path) => { selected = selected === path ? null : path; showControl(); };
  connect(live);
}

start();
