// pbi-display's page: a live view of the robots, tasks, feed, programs and intention,
// and the GUI's controls (click: Goto, drag: Move, Stop, the iconic editor, Accept /
// Decline). Everything comes from the server's WebSocket frames (see
// include/display_service/core.hpp for the channels) and every action goes back as one
// JSON message; the page keeps no state that the frames do not carry.

type Json = any; // eslint-disable-line @typescript-eslint/no-explicit-any

interface Pose { x: number; y: number; theta: number; }
interface MapView { width: number; height: number; resolution: number; origin: Pose; image: HTMLCanvasElement; }
interface Ghost { suggestion_id: string; program_name: string; period: number; poses: number[][]; steps: Json[]; complete: boolean; }

const states = new Map<string, Map<string, Json>>(); // channel -> key -> data
let client = "";
let ws: WebSocket | null = null;
let selected = "";
let tool = "control";
const editor: Json[] = [];
let pendingCorner: { x: number; y: number } | null = null;
const maps = new Map<string, MapView>();
let ghostStart = performance.now();
let dirty = true;

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const canvas = $<HTMLCanvasElement>("map");
const ctx = canvas.getContext("2d") as CanvasRenderingContext2D;

function state(ch: string): Map<string, Json> {
  let m = states.get(ch);
  if (!m) { m = new Map(); states.set(ch, m); }
  return m;
}

function fmt(v: number, d = 2): string { return Number(v).toFixed(d); }

function callText(c: Json): string {
  const ps = (c.parameters || []).map((p: Json) => {
    if (p.kind === "PARAMETER_POINT" && p.points.length) return `${p.name}=(${fmt(p.points[0].x)}, ${fmt(p.points[0].y)})`;
    if (p.kind === "PARAMETER_WORD") return `${p.name}=${p.word}`;
    if (p.values && p.values.length) return `${p.name}=${p.values.map((v: number) => fmt(v)).join(",")}`;
    return p.name;
  });
  return `${c.primitive}(${ps.join(", ")})`;
}

// ------------------------------------------------------------------ connection

function connect(): void {
  const url = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws";
  ws = new WebSocket(url);
  ws.onopen = () => { $("conn").textContent = "live"; $("conn").className = "ok"; };
  ws.onclose = () => {
    $("conn").textContent = "reconnecting"; $("conn").className = "bad";
    ws = null;
    setTimeout(connect, 1000);
  };
  ws.onmessage = (e: MessageEvent) => {
    let f: Json;
    try { f = JSON.parse(String(e.data)); } catch { return; }
    onFrame(f);
  };
}

// The display's access token, when the page was opened as /?token=...: sent with every
// command (without it, a display that has a token lets this browser only watch).
const accessToken: string | null = new URLSearchParams(location.search).get("token");

function send(msg: Json): void {
  if (!ws || ws.readyState !== WebSocket.OPEN) { feed("gui", "not connected: not sent", true); return; }
  ws.send(JSON.stringify(accessToken ? { ...msg, token: accessToken } : msg));
}

function onFrame(f: Json): void {
  if (f.ch === "hello") {
    client = f.data.client;
    $("client").textContent = client;
    document.body.dataset.client = client;
    states.clear();
    trellisHistory.length = 0;
    maps.clear();
    $("feed").innerHTML = "";
    programsDirty = true;
    render();
    return;
  }
  if (f.ch === "reply") {
    const d = f.data;
    if (!d.ok) feed("gui", `${d.op || "?"} refused: ${d.error}`, true);
    else feed("gui", `${d.op} sent ${d.id || ""}`);
    window.dispatchEvent(new CustomEvent("pbi-reply", { detail: d }));
    return;
  }
  if (f.ev) { onEvent(f.ch, f.data); return; }
  if (f.data === null) state(f.ch).delete(f.key); else state(f.ch).set(f.key, f.data);
  if (f.ch === "robot/map" && f.data) buildMap(f.key, f.data);
  if (f.ch === "intention/ghost") ghostStart = performance.now();
  if (f.ch === "program") programsDirty = true;
  if (f.ch === "intention/trellis" && f.data) noteTrellis(f.data);
  render();
}

function onEvent(ch: string, d: Json): void {
  if (ch === "speech") {
    const words = (d.words || []).map((w: Json) => w.text).join(" ");
    feed("speech", d.accepted ? `heard "${words}" (${fmt(d.confidence)})` : `rejected speech (${fmt(d.confidence)})`, !d.accepted);
  } else if (ch === "gesture") {
    feed("gesture", `${d.symbol} (${String(d.hand).replace("HAND_", "").toLowerCase()})`);
  } else if (ch === "interpretation") {
    feed("interp", d.understood ? `understood: ${d.summary}` : `not understood: ${d.reason}`, !d.understood);
  } else if (ch === "primitive") {
    const st = String(d.state).replace("PRIMITIVE_", "").toLowerCase();
    feed("robot", `${d.robot_id} ${d.primitive} ${st}${d.message ? ": " + d.message : ""}`, st === "failed" || st === "rejected");
  } else if (ch === "intention/response") {
    feed("gui", `${d.responder} ${d.answer === "SUGGESTION_ACCEPT" ? "accepted" : "declined"} ${d.suggestion_id}`);
  } else if (ch === "gui") {
    if (d.client !== client) feed("gui", `${d.client}: ${d.op}`);
  }
}

function feed(kind: string, text: string, bad = false): void {
  const li = document.createElement("li");
  li.className = bad ? "bad" : kind;
  li.textContent = `[${kind}] ${text}`;
  const ol = $("feed");
  ol.insertBefore(li, ol.firstChild);
  while (ol.children.length > 200) ol.removeChild(ol.lastChild as Node);
}

// ------------------------------------------------------------------ map geometry

function buildMap(key: string, m: Json): void {
  const bin = atob(m.cells);
  const img = document.createElement("canvas");
  img.width = m.width; img.height = m.height;
  const ictx = img.getContext("2d") as CanvasRenderingContext2D;
  const data = ictx.createImageData(m.width, m.height);
  for (let j = 0; j < m.height; ++j) {
    for (let i = 0; i < m.width; ++i) {
      const p = bin.charCodeAt(j * m.width + i) / 255;
      const g = Math.round(255 * (1 - p));
      const o = ((m.height - 1 - j) * m.width + i) * 4; // row 0 is the bottom (y up)
      data.data[o] = g; data.data[o + 1] = g; data.data[o + 2] = g; data.data[o + 3] = 255;
    }
  }
  ictx.putImageData(data, 0, 0);
  maps.set(key, { width: m.width, height: m.height, resolution: m.resolution, origin: m.origin, image: img });
}

// World bounds shown: the selected robot's map, else 10 m around home.
function bounds(): { x0: number; y0: number; x1: number; y1: number } {
  const m = maps.get(selected) || maps.values().next().value;
  if (m) return { x0: m.origin.x, y0: m.origin.y, x1: m.origin.x + m.width * m.resolution, y1: m.origin.y + m.height * m.resolution };
  return { x0: -5, y0: -5, x1: 5, y1: 5 };
}

function view(): { s: number; ox: number; oy: number } {
  const b = bounds();
  const w = canvas.clientWidth, h = canvas.clientHeight;
  const s = Math.min(w / (b.x1 - b.x0), h / (b.y1 - b.y0));
  const ox = (w - s * (b.x1 - b.x0)) / 2 - s * b.x0;
  const oy = (h + s * (b.y1 - b.y0)) / 2 + s * b.y0;
  return { s, ox, oy };
}

function toCanvas(x: number, y: number): [number, number] {
  const v = view();
  return [v.ox + v.s * x, v.oy - v.s * y];
}

function toWorld(cx: number, cy: number): { x: number; y: number } {
  const v = view();
  return { x: (cx - v.ox) / v.s, y: (v.oy - cy) / v.s };
}

// For tests and tools: where world point (x, y) is on the page, in client pixels.
(window as Json).pbiView = {
  worldToClient(x: number, y: number): { x: number; y: number } {
    const r = canvas.getBoundingClientRect();
    const [cx, cy] = toCanvas(x, y);
    return { x: r.left + cx, y: r.top + cy };
  },
  states,
};

// ------------------------------------------------------------------ drawing

function drawRobot(p: Pose, color: string, alpha = 1): void {
  const v = view();
  const [cx, cy] = toCanvas(p.x, p.y);
  ctx.globalAlpha = alpha;
  ctx.fillStyle = color;
  ctx.beginPath(); ctx.arc(cx, cy, Math.max(4, 0.2 * v.s), 0, 2 * Math.PI); ctx.fill();
  ctx.strokeStyle = "white"; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.moveTo(cx, cy);
  ctx.lineTo(cx + Math.cos(p.theta) * Math.max(6, 0.25 * v.s), cy - Math.sin(p.theta) * Math.max(6, 0.25 * v.s));
  ctx.stroke();
  ctx.globalAlpha = 1;
}

function polyline(points: number[][], color: string, width: number, dash: number[] = []): void {
  if (points.length < 2) return;
  ctx.strokeStyle = color; ctx.lineWidth = width; ctx.setLineDash(dash);
  ctx.beginPath();
  points.forEach((p, i) => { const [cx, cy] = toCanvas(p[0], p[1]); if (i) ctx.lineTo(cx, cy); else ctx.moveTo(cx, cy); });
  ctx.stroke(); ctx.setLineDash([]);
}

function drawMap(): void {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  ctx.fillStyle = "#3a3f44"; ctx.fillRect(0, 0, w, h);
  const m = maps.get(selected) || maps.values().next().value;
  if (m) {
    const [x0, y1] = toCanvas(m.origin.x, m.origin.y + m.height * m.resolution);
    const [x1, y0] = toCanvas(m.origin.x + m.width * m.resolution, m.origin.y);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(m.image, x0, y1, x1 - x0, y0 - y1);
  }
  // home
  const [hx, hy] = toCanvas(0, 0);
  ctx.strokeStyle = "#2e7d32"; ctx.lineWidth = 2; ctx.strokeRect(hx - 6, hy - 6, 12, 12);
  for (const [id, t] of state("robot/trail")) polyline(t.points, id === selected ? "#1976d2" : "#90a4ae", 2);
  for (const [id, p] of state("robot/path")) {
    const pts: number[][] = (p.waypoints || []).map((q: Json) => [q.x, q.y]);
    if (!pts.length) continue;
    const s = state("robot/state").get(id);
    if (s) pts.unshift([s.pose.x, s.pose.y]);
    polyline(pts, "#ef6c00", 2, [6, 4]);
    const [gx, gy] = toCanvas(pts[pts.length - 1][0], pts[pts.length - 1][1]);
    ctx.strokeStyle = "#ef6c00"; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(gx - 6, gy - 6); ctx.lineTo(gx + 6, gy + 6); ctx.moveTo(gx + 6, gy - 6); ctx.lineTo(gx - 6, gy + 6); ctx.stroke();
  }
  // the editor's program
  let last: number[] | null = null;
  editor.forEach((c, i) => {
    for (const par of c.parameters || []) {
      for (const q of par.points || []) {
        const [cx, cy] = toCanvas(q.x, q.y);
        ctx.fillStyle = "#00897b"; ctx.beginPath(); ctx.arc(cx, cy, 6, 0, 2 * Math.PI); ctx.fill();
        ctx.fillStyle = "white"; ctx.font = "10px sans-serif"; ctx.fillText(String(i + 1), cx - 3, cy + 3);
        if (last) polyline([last, [q.x, q.y]], "#00897b", 1, [3, 3]);
        last = [q.x, q.y];
      }
    }
  });
  if (pendingCorner) { const [cx, cy] = toCanvas(pendingCorner.x, pendingCorner.y); ctx.strokeStyle = "#00897b"; ctx.strokeRect(cx - 5, cy - 5, 10, 10); }
  for (const [id, s] of state("robot/state")) drawRobot(s.pose, id === selected ? "#1565c0" : "#546e7a");
  // ghosts, over the robots: the suggested remainder as the simulation ran it, replayed
  for (const [, g] of state("intention/ghost") as Map<string, Ghost>) {
    polyline(g.poses, "#b39ddb", 3, [4, 4]);
    if (g.poses.length) {
      const k = Math.floor((performance.now() - ghostStart) / 1000 / g.period) % (g.poses.length + 20);
      const p = g.poses[Math.min(k, g.poses.length - 1)];
      drawRobot({ x: p[0], y: p[1], theta: p[2] }, "#9575cd", 0.6);
      const e = g.poses[g.poses.length - 1];
      const [ex, ey] = toCanvas(e[0], e[1]);
      ctx.fillStyle = "#d1c4e9"; ctx.font = "12px sans-serif"; ctx.fillText("ghost: " + g.program_name, ex + 10, ey - 10);
    }
  }
}

// The trellis as a live plot: one column per IntentionTrellis frame (newest at the right),
// one row per state, brighter for a higher log score relative to the frame's best; the
// best state of each frame is marked.
const trellisHistory: { frame: number; labels: string[]; scores: number[]; best: string }[] = [];
function noteTrellis(t: Json): void {
  if (!t || !t.scores) return;
  const last = trellisHistory[trellisHistory.length - 1];
  if (last && last.frame === t.frame) return;
  trellisHistory.push({ frame: t.frame, labels: t.state_labels, scores: t.scores, best: t.best_state });
  while (trellisHistory.length > 120) trellisHistory.shift();
}

function drawTrellis(): void {
  const c = $<HTMLCanvasElement>("trellis");
  const g = c.getContext("2d") as CanvasRenderingContext2D;
  g.fillStyle = "#fafafa"; g.fillRect(0, 0, c.width, c.height);
  const t = state("intention/trellis").get(selected) || state("intention/trellis").values().next().value;
  if (!t || !t.scores || !t.scores.length) { $("trellis-best").textContent = "no trellis yet"; return; }
  const labels: string[] = t.state_labels;
  const rows = labels.length;
  const rh = c.height / rows;
  const cw = c.width / 120;
  trellisHistory.forEach((f, k) => {
    const max = Math.max(...f.scores);
    f.labels.forEach((label, i) => {
      const row = labels.indexOf(label);
      if (row < 0) return;
      const rel = Math.max(0, 1 + (f.scores[i] - max) / 20); // 20 nats below the best is dark
      g.fillStyle = label === f.best ? "#7e57c2" : `rgba(25, 118, 210, ${rel.toFixed(3)})`;
      g.fillRect((120 - trellisHistory.length + k) * cw, row * rh, Math.ceil(cw), Math.max(1, rh - (rh > 4 ? 1 : 0)));
    });
  });
  if (rh >= 9) {
    g.fillStyle = "#333"; g.font = `${Math.min(11, rh - 1)}px sans-serif`;
    labels.forEach((l, i) => g.fillText(l, 2, i * rh + rh - 2));
  }
  $("trellis-best").textContent = `frame ${t.frame}, best: ${t.best_state}`;
  $("trellis-best").dataset.best = t.best_state;
}

// ------------------------------------------------------------------ panels

function summary(t: Json): string {
  return `${t.task}${t.program_name ? " [" + t.program_name + "]" : ""} p${t.priority} ${t.next_primitive}/${t.primitive_count}`;
}

function renderPanels(): void {
  // robots
  const ids = [...new Set([...state("robot/state").keys(), ...state("robot/capabilities").keys()])].sort();
  if (!selected && ids.length) selected = ids[0];
  const sel = $<HTMLSelectElement>("robot-select");
  if (sel.options.length !== ids.length || ids.some((id, i) => sel.options[i].value !== id)) {
    sel.innerHTML = ids.map((id) => `<option value="${id}">${id}</option>`).join("");
  }
  sel.value = selected;
  $("robots").innerHTML = "";
  for (const id of ids) {
    const s = state("robot/state").get(id);
    const div = document.createElement("div");
    div.className = "robot";
    div.dataset.robot = id;
    if (s) {
      div.dataset.x = String(s.pose.x); div.dataset.y = String(s.pose.y);
      div.textContent = `${id}  x ${fmt(s.pose.x)}  y ${fmt(s.pose.y)}  θ ${fmt(s.pose.theta)}  ${s.active_primitive || "idle"}${s.vacuum_on ? "  vacuum" : ""}`;
    } else div.textContent = `${id}  (no state yet)`;
    $("robots").appendChild(div);
  }
  // tasks
  const st = state("task/status").get(selected);
  const tasks = $("tasks");
  if (!st) { tasks.className = "empty"; tasks.textContent = "no status yet"; } else {
    tasks.className = "tasklist";
    const list = (name: string, l: Json[]) => `<div class="${name}"><b>${name}</b>: ${l.length ? l.map(summary).join("; ") : "—"}</div>`;
    tasks.innerHTML = list("running", st.running) + list("suspended", st.suspended) + list("queued", st.queued) +
      `<div class="decision"><b>last</b>: ${String(st.last_outcome).replace("ARBITRATION_", "")} ${st.last_request_id}</div>` +
      `<div class="reason">${st.last_reason}</div>` + (st.learning ? `<div><b>learning</b> ${st.learning_program}</div>` : "");
    (tasks.querySelector(".reason") as HTMLElement).textContent = st.last_reason;
  }
  // suggestion
  const sg = state("intention/suggestion").get(selected) || state("intention/suggestion").values().next().value;
  const box = $("suggestion");
  const pane = $("suggestion-pane");
  if (!sg) {
    box.className = "empty"; box.textContent = "none"; box.dataset.suggestion = "";
    pane.classList.remove("active");
  } else {
    const gh = state("intention/ghost").get(sg.robot_id);
    box.className = "";
    box.dataset.suggestion = sg.suggestion_id;
    box.dataset.ghost = gh && gh.suggestion_id === sg.suggestion_id ? String(gh.poses.length) : "";
    // Steps counted from 1, as the feed's line counts them (state is the 0-based primitive under way).
    box.textContent = `program "${sg.program_name}" from step ${sg.state + 1}, confidence ${fmt(sg.confidence)}: ` +
      sg.remaining.map(callText).join(", ") + (gh ? ` (ghost ${fmt(gh.duration, 1)} s${gh.complete ? "" : ", cut"})` : "");
    pane.classList.add("active");
  }
  $<HTMLButtonElement>("accept").disabled = !sg;
  $<HTMLButtonElement>("decline").disabled = !sg;
  renderCandidates(sg);
  // programs (rebuilt only when they change, so that their buttons stay clickable)
  if (programsDirty) { programsDirty = false; renderPrograms(); }
  // editor
  const es = $("editor-steps");
  es.innerHTML = "";
  for (const c of editor) { const li = document.createElement("li"); li.textContent = callText(c); es.appendChild(li); }
  document.querySelectorAll<HTMLButtonElement>("#palette button").forEach((b) => b.classList.toggle("on", b.dataset.tool === tool));
}

let programsDirty = true;
function renderPrograms(): void {
  const progs = [...state("program").values()].sort((a, b) => a.name.localeCompare(b.name));
  const pd = $("programs");
  pd.className = progs.length ? "" : "empty";
  pd.innerHTML = progs.length ? "" : "no programs";
  for (const p of progs) {
    const div = document.createElement("div");
    div.className = "program"; div.dataset.program = p.name;
    const h = document.createElement("div");
    h.innerHTML = `<b></b> rev ${p.revision} <button>Run</button>`;
    (h.querySelector("b") as HTMLElement).textContent = p.name;
    (h.querySelector("button") as HTMLButtonElement).onclick = () => send({ op: "run_program", robot: selected, name: p.name });
    const ol = document.createElement("ol");
    for (const c of p.primitives) { const li = document.createElement("li"); li.textContent = callText(c); ol.appendChild(li); }
    div.appendChild(h); div.appendChild(ol); pd.appendChild(div);
  }
}

let panelsDirty = true;
function render(): void { dirty = true; panelsDirty = true; }

function frame(): void {
  if (panelsDirty) { panelsDirty = false; renderPanels(); drawTrellis(); }
  if (dirty || state("intention/ghost").size) { dirty = false; drawMap(); }
  requestAnimationFrame(frame);
}

// ------------------------------------------------------------------ input

function point(name: string, x: number, y: number): Json {
  return { name, kind: "PARAMETER_POINT", values: [], points: [{ x, y, z: 0 }], word: "" };
}

let down: { x: number; y: number; cx: number; cy: number } | null = null;
canvas.addEventListener("mousedown", (e) => { down = { ...toWorld(e.offsetX, e.offsetY), cx: e.offsetX, cy: e.offsetY }; });
canvas.addEventListener("mouseup", (e) => {
  if (!down) return;
  const start = down; down = null;
  const p = toWorld(e.offsetX, e.offsetY);
  const moved = Math.hypot(e.offsetX - start.cx, e.offsetY - start.cy);
  if (tool !== "control") { editorClick(p.x, p.y); return; }
  if (!selected) { feed("gui", "no robot to command", true); return; }
  if (moved < 6) {
    send({ op: "goto", robot: selected, x: p.x, y: p.y });
    return;
  }
  // A drag: its component along the robot's heading is the Move velocity (1 m of drag
  // is 1 m/s, clamped by the robot), for two seconds.
  const s = state("robot/state").get(selected);
  const th = s ? s.pose.theta : 0;
  const along = (p.x - start.x) * Math.cos(th) + (p.y - start.y) * Math.sin(th);
  const v = Math.max(-0.5, Math.min(0.5, along));
  send({ op: "move", robot: selected, velocity: v, duration: 2 });
});

function editorClick(x: number, y: number): void {
  if (tool === "Goto") editor.push({ primitive: "Goto", parameters: [point("position", x, y)] });
  else if (tool === "AreaCoverage") {
    if (!pendingCorner) { pendingCorner = { x, y }; render(); return; }
    editor.push({ primitive: "AreaCoverage", parameters: [point("p0", pendingCorner.x, pendingCorner.y), point("p1", x, y)] });
    pendingCorner = null;
  }
  render();
}

document.querySelectorAll<HTMLButtonElement>("#palette button").forEach((b) => {
  b.onclick = () => {
    const t = b.dataset.tool as string;
    const word = (w: string): Json => ({ primitive: "Vacuum", parameters: [{ name: "state", kind: "PARAMETER_WORD", values: [], points: [], word: w }] });
    if (t === "GoHome") editor.push({ primitive: "GoHome", parameters: [] });
    else if (t === "VacuumOn") editor.push(word("on"));
    else if (t === "VacuumOff") editor.push(word("off"));
    else { tool = t; pendingCorner = null; }
    $("hint").textContent = tool === "control" ? "click the map: Goto · drag: Move" : `click the map to add ${tool}`;
    render();
  };
});
$("save-program").onclick = () => {
  const name = $<HTMLInputElement>("program-name").value.trim();
  if (!name) { feed("gui", "the program needs a name", true); return; }
  if (!editor.length) { feed("gui", "the program has no steps", true); return; }
  send({ op: "save_program", robot: selected, name, primitives: editor });
};
$("clear-program").onclick = () => { editor.length = 0; pendingCorner = null; render(); };
$("stop").onclick = () => {
  const ids = selected ? [selected] : [...state("robot/state").keys()];
  for (const id of ids) send({ op: "stop", robot: id });
};
$<HTMLSelectElement>("robot-select").onchange = (e) => { selected = (e.target as HTMLSelectElement).value; render(); };
function respond(answer: string, program?: string): void {
  const sg = state("intention/suggestion").get(selected) || state("intention/suggestion").values().next().value;
  if (sg) send({ op: "respond", robot: sg.robot_id, suggestion_id: sg.suggestion_id, answer, ...(program ? { program } : {}) });
}
// Two or more candidates: "tour or again?", one button each (rebuilt only when they change,
// so that a click is not lost to a re-render).
let candidatesShown = "";
function renderCandidates(sg: Json | undefined): void {
  const list: Json[] = sg && Array.isArray(sg.candidates) && sg.candidates.length > 1 ? sg.candidates : [];
  const key = list.length ? sg!.suggestion_id + "|" + list.map((c) => c.program_name).join("|") : "";
  if (key === candidatesShown) return;
  candidatesShown = key;
  const div = $("candidates");
  div.innerHTML = "";
  div.hidden = list.length === 0;
  if (!list.length) return;
  const q = document.createElement("span");
  q.textContent = list.map((c) => c.program_name).join(" or ") + "?";
  div.appendChild(q);
  for (const c of list) {
    const b = document.createElement("button");
    b.textContent = `${c.program_name} (${fmt(c.confidence)})`;
    b.dataset.program = c.program_name;
    b.onclick = () => respond("accept", c.program_name);
    div.appendChild(b);
  }
}
$("accept").onclick = () => respond("accept");
$("decline").onclick = () => respond("decline");
window.addEventListener("resize", render);

connect();
requestAnimationFrame(frame);
