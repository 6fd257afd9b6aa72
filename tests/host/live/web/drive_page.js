// Drives the instructor page in headless Chromium (puppeteer-core) for LivePage's test:
// signs in, waits until every rig's card shows a pose, checks that the cards update without
// a reload, takes a screenshot and prints what it saw as one JSON line.
//   node drive_page.js URL USER PASSWORD RIGS(a,b) SCREENSHOT.png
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
  });
}

async function cards(page) {
  return page.$$eval("#rigs .rig", els => Object.fromEntries(els.map(c => [c.dataset.rig, window.readCard(c)])));
}

async function main() {
  const [url, user, password, rigList, screenshot] = process.argv.slice(2);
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
  } catch (e) {
    out.error = String(e);
  } finally {
    if (poll) clearInterval(poll);
    await browser.close();
  }
  console.log(JSON.stringify(out));
}

main();
