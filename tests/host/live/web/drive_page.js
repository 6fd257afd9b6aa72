// Drives the instructor page in headless Chromium (puppeteer-core) for LivePage's test:
// signs in, waits until every rig's card shows a pose, checks that the cards update without
// a reload, takes a screenshot; then hands the page's own message handler the messages of a
// drowsy rig (driver states, closure, fatigue onsets, escalation and events) and reads that
// card back after each step (with a second screenshot, FATIGUE.png); prints what it saw as
// one JSON line.
//   node drive_page.js URL USER PASSWORD RIGS(a,b) SCREENSHOT.png [FATIGUE.png]
"use strict";
const puppeteer = require("puppeteer-core");

// What one rig's card shows; defined in the page (before it loads), so that both a read from
// here and a condition evaluated in the page use the same fields.
function installCardReader() {
  window.readCard = c => ({
    yaw: c.querySelector(".yaw").textContent,
    pitch: c.querySelector(".pitch").textContent,
    zone: c.querySelector(".zone").textContent,
    frame: Number(c.querySelector(".frame").textContent),
    state: c.querySelector(".state").textContent,
    fps: c.querySelector(".fps").textContent,
    driver: c.querySelector(".driver-state").textContent,
    driver_class: c.querySelector(".driver").className,
    card_class: c.className,
    closure: c.querySelector(".closure-value").textContent,
    closure_width: c.querySelector(".closure-fill").style.width,
    events: Array.from(c.querySelectorAll(".events li")).map(li => ({ text: li.textContent, class: li.className })),
  });
}

async function cards(page) {
  return page.$$eval("#rigs .rig", els => Object.fromEntries(els.map(c => [c.dataset.rig, window.readCard(c)])));
}

// A rig "zz" that no broker feeds: its messages go straight to the page's onMessage, as the
// broker's would, and after each step the card is read once the page has drawn it.
async function drowsyRig(page) {
  const steps = [];
  const pose = (frame, closure, state) => ({ rig: "zz", frame, time_s: frame / 30, success: 1,
    yaw_deg: 1.5, pitch_deg: 20, roll_deg: 0, zone: "road_center", closure, state });
  const event = (kind, start_frame, end_frame, value) => ({ rig: "zz", kind, zone: "", value,
    start_frame, start_s: start_frame / 30, end_frame, end_s: end_frame === null ? null : (end_frame + 1) / 30 });
  const send = async (label, messages) => {
    await page.evaluate(ms => {
      for (const [kind, m] of ms) window.onMessage("gazeflow/zz/" + kind, JSON.stringify(m), "gazeflow");
    }, messages);
    await page.waitForFunction(f => {
      const c = document.querySelector('#rigs .rig[data-rig="zz"]');
      return c && Number(c.querySelector(".frame").textContent) === f;
    }, { timeout: 5000 }, messages.filter(([k]) => k === "pose").pop()[1].frame);
    steps.push({ label, card: await page.$eval('#rigs .rig[data-rig="zz"]', c => window.readCard(c)) });
  };
  await send("alert", [["pose", pose(10, 0.05, "alert")]]);
  // A microsleep, completed, then six blinks: the microsleep stays in the history.
  const blinks = [1, 2, 3, 4, 5, 6].map(i => ["event", event("blink", 100 + 10 * i, 102 + 10 * i, 0.1)]);
  await send("asleep", [["event", event("microsleep", 40, 74, 1.166667)], ...blinks,
                        ["pose", pose(200, 0.92, "asleep")]]);
  // Unresponsive: the onset, its escalation (same start, value so far), one entry.
  await send("unresponsive onset", [["event", event("unresponsive", 300, null, 3)],
                                    ["event", event("unresponsive", 300, null, 6)],
                                    ["pose", pose(480, null, "unresponsive")]]);
  await send("unresponsive completed", [["event", event("unresponsive", 300, 599, 10)],
                                        ["event", event("nod", 280, 330, 32.7)],
                                        ["pose", pose(600, 0.3, "drowsy")]]);
  await send("distracted", [["pose", pose(610, 0.1, "distracted")]]);
  await send("no state", [["pose", pose(620, 0.1, null)]]);
  await send("unknown", [["pose", pose(630, null, "unknown")]]);
  return steps;
}

async function main() {
  const [url, user, password, rigList, screenshot, fatigueShot] = process.argv.slice(2);
  const rigs = rigList.split(",");
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
  });
  const out = { console_errors: [], first: {}, later: {}, connection: "" };
  let poll = null;
  try {
    const page = await browser.newPage();
    page.on("console", m => { if (m.type() === "error") out.console_errors.push(m.text()); });
    page.on("pageerror", e => out.console_errors.push(String(e)));
    await page.setViewport({ width: 1280, height: 760 });
    await page.evaluateOnNewDocument(installCardReader);
    await page.goto(url, { waitUntil: "load" });
    await page.$eval("#user", (e, v) => { e.value = v; }, user);
    await page.type("#password", password);
    await page.click("#login button");
    // Every rig shows a numeric yaw.
    await page.waitForFunction(names => names.every(n => {
      const c = document.querySelector(`#rigs .rig[data-rig="${n}"]`);
      return c && /^-?\d/.test(c.querySelector(".yaw").textContent);
    }), { timeout: 30000 }, rigs);
    out.first = await cards(page);
    // ...and keeps updating without a reload: the yaw values each card shows meanwhile.
    const seen = Object.fromEntries(rigs.map(n => [n, new Set()]));
    poll = setInterval(async () => {
      try {
        for (const [n, c] of Object.entries(await cards(page)))
          if (seen[n] && /^-?\d/.test(c.yaw)) seen[n].add(c.yaw);
      } catch (e) { /* the page is closing */ }
    }, 100);
    // The cards as they were when the condition held: read in the same call, since a zone
    // shown now may be "–" again a moment later (the driver looks between zones).
    const later = await page.waitForFunction((names, first) => {
      const snap = {};
      for (const n of names) {
        const c = document.querySelector(`#rigs .rig[data-rig="${n}"]`);
        const card = window.readCard(c);
        if (card.frame < first[n].frame + 30 || card.zone === "–") return false;
        snap[n] = card;
      }
      return snap;
    }, { timeout: 45000 }, rigs, out.first);
    out.later = await later.jsonValue();
    // The first frames are the frontal start, where a yaw to one decimal may not move yet:
    // give each card up to 45 s more to show a second value (the test asserts two).
    for (let i = 0; i < 450 && rigs.some(n => seen[n].size < 2); ++i)
      await new Promise(resolve => setTimeout(resolve, 100));
    out.yaw_seen = Object.fromEntries(rigs.map(n => [n, [...seen[n]]]));
    out.connection = await page.$eval("#connection", e => e.textContent);
    await page.screenshot({ path: screenshot });
    out.fatigue = await drowsyRig(page);
    if (fatigueShot) await page.screenshot({ path: fatigueShot });
  } catch (e) {
    out.error = String(e);
  } finally {
    if (poll) clearInterval(poll);
    await browser.close();
  }
  console.log(JSON.stringify(out));
}

main();
