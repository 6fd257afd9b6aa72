// Opens a gazeflow report.html in headless Chromium (puppeteer-core) for the report tests:
// waits until report.js has drawn every chart, and prints as one JSON line what it saw
// (console errors, charts drawn and failed, canvases, section ids, milliseconds from loading
// the file to the last chart drawn), after an optional
// full-page screenshot.
//   node check_report.js FILE.html [SCREENSHOT.png] [WIDTH]
"use strict";
const path = require("path");
const puppeteer = require("puppeteer-core");

async function main() {
  const [file, screenshot, width] = process.argv.slice(2);
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
  });
  const out = { console_errors: [], requests: [] };
  try {
    const page = await browser.newPage();
    page.on("console", m => { if (m.type() === "error") out.console_errors.push(m.text()); });
    page.on("pageerror", e => out.console_errors.push(String(e)));
    // Self-contained means the page asks for nothing beyond its own file.
    page.on("request", r => { if (!r.url().startsWith("file:")) out.requests.push(r.url()); });
    await page.setViewport({ width: Number(width || 1240), height: 900 });
    const t0 = Date.now();
    await page.goto("file://" + path.resolve(file), { waitUntil: "load" });
    await page.waitForFunction(() => document.body.dataset.charts, { timeout: 60000, polling: 50 });
    out.load_to_drawn_ms = Date.now() - t0;
    Object.assign(out, await page.evaluate(() => ({
      state: document.body.dataset.charts,
      charts: document.querySelectorAll("div.chart").length,
      drawn: document.querySelectorAll('div.chart[data-drawn="yes"]').length,
      ids: Array.from(document.querySelectorAll('div.chart[data-drawn="yes"]')).map(e => e.dataset.chart),
      failed: Array.from(document.querySelectorAll('div.chart[data-drawn="failed"]')).map(e => e.dataset.chart),
      canvases: document.querySelectorAll("div.chart canvas").length,
      sections: Array.from(document.querySelectorAll("section")).map(s => s.id),
      title: document.title,
    })));
    if (screenshot) await page.screenshot({ path: screenshot, fullPage: true });
  } catch (e) {
    out.error = String(e);
  } finally {
    await browser.close();
  }
  process.stdout.write(JSON.stringify(out) + "\n");
}

main();
