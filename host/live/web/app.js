// The instructor page's logic: sign in to the broker over MQTT-over-WebSockets (mqtt.js),
// subscribe to every rig's pose, event and status topics, and redraw each rig's card at most
// once per animation frame however fast the messages come.
"use strict";

const rigs = new Map();  // name -> {card, pose, status, events, trace, dirty}
const traceSeconds = 10;
// The driver states of poses.csv's `state` column (docs/analytics.md "Driver state").
const driverStates = ["alert", "distracted", "drowsy", "asleep", "unresponsive", "unknown"];
// Fatigue event kinds (docs/analytics.md "Fatigue"): kept in the card's history ahead of the
// blinks, which come every few seconds and would push them out.
const fatigueKinds = ["microsleep", "sleep", "nod", "unresponsive", "perclos_high"];
const historyLength = 6;

function el(card, cls) { return card.querySelector("." + cls); }
function fmt(v, digits) { return v === null || v === undefined ? "–" : Number(v).toFixed(digits); }
function known(v) { return typeof v === "number" && Number.isFinite(v); }

function rig(name) {
  let r = rigs.get(name);
  if (r) return r;
  const card = document.getElementById("rig-card").content.firstElementChild.cloneNode(true);
  card.dataset.rig = name;
  el(card, "name").textContent = name;
  // Cards in name order, so that a rig keeps its place on the wall.
  const after = [...document.querySelectorAll("#rigs .rig")].find(c => c.dataset.rig > name);
  document.getElementById("rigs").insertBefore(card, after || null);
  r = { card, pose: null, status: null, events: [], trace: [], dirty: true };
  rigs.set(name, r);
  return r;
}

function onMessage(topic, payload, root) {
  const parts = topic.slice(root.length + 1).split("/");
  if (parts.length !== 2) return;
  let msg;
  try { msg = JSON.parse(payload.toString()); } catch (e) { return; }
  const r = rig(parts[0]);
  if (parts[1] === "pose") {
    r.pose = msg;
    if (msg.success) r.trace.push([msg.time_s, msg.yaw_deg]);
    const t0 = msg.time_s - traceSeconds;
    while (r.trace.length && (r.trace[0][0] < t0 || r.trace[0][0] > msg.time_s)) r.trace.shift();
  } else if (parts[1] === "status") {
    r.status = msg;
  } else if (parts[1] === "event") {
    addEvent(r.events, msg);
  }
  r.dirty = true;
}

// An event message is an onset while it has no end (end_s null: still open, the value so
// far), and an unresponsive onset repeats as it escalates; the same kind and start frame is
// one event, so a later message (an escalation, the completed event) replaces the entry.
function addEvent(events, msg) {
  const same = events.findIndex(e => e.kind === msg.kind && e.start_frame === msg.start_frame);
  if (same >= 0) events.splice(same, 1);
  events.unshift(msg);
  while (events.length > historyLength) {
    let drop = -1;
    for (let i = events.length - 1; i >= 0 && drop < 0; --i)
      if (!fatigueKinds.includes(events[i].kind)) drop = i;
    events.splice(drop >= 0 ? drop : events.length - 1, 1);
  }
}

function eventText(e) {
  const open = !known(e.end_s);
  let t = `${e.kind}${e.zone ? " (" + e.zone + ")" : ""} at ${fmt(e.start_s, 1)} s, `;
  t += open ? `ongoing (${fmt(e.value, 1)} s so far)` : `${fmt(e.end_s - e.start_s, 2)} s`;
  if (e.kind === "nod" && known(e.value)) t += `, head drop ${fmt(e.value, 0)}°`;
  if (e.kind === "perclos_high" && known(e.value)) t += `, PERCLOS ${fmt(100 * e.value, 0)} %`;
  return t;
}

function drawDriver(c, p, s) {
  const state = p && driverStates.includes(p.state) ? p.state : "none";
  const box = el(c, "driver");
  box.className = "driver " + state + (s && s.state !== "running" && s.state !== "starting" ? " stale" : "");
  el(c, "driver-state").textContent = state === "none" ? "–" : state;
  c.classList.remove(...driverStates.map(d => "driver-" + d));
  if (state !== "none") c.classList.add("driver-" + state);
  const closure = p && known(p.closure) ? Math.max(0, Math.min(1, p.closure)) : null;
  const fill = el(c, "closure-fill");
  fill.style.width = (closure === null ? 0 : Math.round(1000 * closure) / 10) + "%";
  fill.className = "closure-fill" + (closure >= 0.8 ? " shut" : closure >= 0.7 ? " closed" : "");
  el(c, "closure-value").textContent = closure === null ? "–" : fmt(100 * closure, 0) + " %";
}

function drawTrace(canvas, trace) {
  const g = canvas.getContext("2d"), w = canvas.width, h = canvas.height;
  g.clearRect(0, 0, w, h);
  g.strokeStyle = "#2a3441";
  g.beginPath(); g.moveTo(0, h / 2); g.lineTo(w, h / 2); g.stroke();  // yaw 0
  if (trace.length < 2) return;
  const tEnd = trace[trace.length - 1][0];
  g.strokeStyle = "#58a6ff";
  g.lineWidth = 2;
  g.beginPath();
  trace.forEach(([t, yaw], i) => {
    const x = w - (tEnd - t) / traceSeconds * w, y = h / 2 - Math.max(-90, Math.min(90, yaw)) / 90 * (h / 2);
    if (i === 0) g.moveTo(x, y); else g.lineTo(x, y);
  });
  g.stroke();
}

function render() {
  for (const r of rigs.values()) {
    if (!r.dirty) continue;
    r.dirty = false;
    const c = r.card, p = r.pose, s = r.status;
    if (p) {
      el(c, "yaw").textContent = p.success ? fmt(p.yaw_deg, 1) : "–";
      el(c, "pitch").textContent = p.success ? fmt(p.pitch_deg, 1) : "–";
      el(c, "roll").textContent = p.success ? fmt(p.roll_deg, 1) : "–";
      el(c, "zone").textContent = p.zone || "–";
      el(c, "frame").textContent = p.frame;
    }
    if (s) {
      const state = el(c, "state");
      state.textContent = s.state;
      state.className = "state " + s.state;
      el(c, "tracker").textContent = s.tracker || "–";
      el(c, "fps").textContent = fmt(s.fps, 1);
      el(c, "latency").textContent = s.latency ? fmt(s.latency.p50_ms, 0) + " / " + fmt(s.latency.p99_ms, 0) + " ms" : "–";
      el(c, "dropped").textContent = s.dropped ?? "–";
      c.title = s.error || "";
    }
    drawDriver(c, p, s);
    const list = el(c, "events");
    list.replaceChildren(...r.events.map(e => {
      const li = document.createElement("li");
      li.textContent = eventText(e);
      if (fatigueKinds.includes(e.kind)) li.className = "fatigue " + e.kind + (known(e.end_s) ? "" : " open");
      return li;
    }));
    drawTrace(el(c, "trace"), r.trace);
  }
  requestAnimationFrame(render);
}

async function main() {
  const config = await (await fetch("config.json")).json();
  document.getElementById("broker").textContent = config.broker_ws;
  const form = document.getElementById("login");
  form.addEventListener("submit", ev => {
    ev.preventDefault();
    const status = document.getElementById("connection");
    const client = mqtt.connect(config.broker_ws, {
      username: form.user.value, password: form.password.value,
      clientId: "gazeflow-page-" + Math.random().toString(16).slice(2, 10),
      reconnectPeriod: 2000,
    });
    client.on("connect", () => {
      form.classList.add("hidden");
      status.textContent = "connected to " + config.broker_ws;
      status.className = "online";
      for (const kind of ["pose", "event", "status"])
        client.subscribe(`${config.topic_root}/+/${kind}`, { qos: kind === "pose" ? 0 : 1 });
    });
    client.on("close", () => { status.textContent = "not connected"; status.className = "offline"; });
    client.on("error", err => {
      document.getElementById("login-error").textContent = err.message;
      if (/authori[sz]ed|bad user/i.test(err.message)) client.end();
    });
    client.on("message", (topic, payload) => onMessage(topic, payload, config.topic_root));
  });
  requestAnimationFrame(render);
}

main();
