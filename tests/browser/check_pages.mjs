// Loads binpick's pages in Debian's headless chromium (playwright-core, never a downloaded
// browser) and checks what a reader would see:
//   report.html: no console error, no failed request, every <img> and SVG plot displayed
//     with a non-zero size;
//   replay.html: the same, then the replay plays to its last frame, its canvas is not
//     blank, and the frame at the grasp moment (the close phase) differs from the first.
// Screenshots go to --out. Exit 0 when every check passed, 1 otherwise.
// Usage: node check_pages.mjs --modules DIR --out DIR --report FILE --replay FILE
import { createRequire } from "node:module";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";

const args = {};
for (let i = 2; i + 1 < process.argv.length; i += 2) args[process.argv[i].slice(2)] = process.argv[i + 1];
const require = createRequire(path.join(path.resolve(args.modules), "package.json"));
const { chromium } = require("playwright-core");

let failures = 0;
const check = (ok, what) => {
  console.log((ok ? "ok   " : "FAIL ") + what);
  if (!ok) ++failures;
};

async function open(browser, file, name) {
  const page = await browser.newPage();
  const errors = [], failed = [], remote = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("requestfailed", (r) => failed.push(r.url() + " " + (r.failure() || {}).errorText));
  page.on("request", (r) => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) remote.push(r.url()); });
  await page.goto(pathToFileURL(path.resolve(file)).href, { waitUntil: "load" });
  await page.waitForTimeout(300);
  check(errors.length === 0, `${name}: no console error ${errors.slice(0, 3).join(" | ")}`);
  check(failed.length === 0, `${name}: no failed request ${failed.slice(0, 3).join(" | ")}`);
  check(remote.length === 0, `${name}: no network request ${remote.slice(0, 3).join(" | ")}`);
  return page;
}

async function checkReport(browser, file, out) {
  const page = await open(browser, file, "report");
  // Lazy images load once scrolled to: bring each into view first.
  const sizes = await page.evaluate(async () => {
    const shown = (e) => { const r = e.getBoundingClientRect(); return { w: r.width, h: r.height }; };
    const imgs = [...document.querySelectorAll("img")];
    for (const img of imgs) {
      img.loading = "eager";
      img.scrollIntoView();
      if (!img.complete) await new Promise((ok) => { img.onload = img.onerror = ok; });
    }
    window.scrollTo(0, 0);
    return {
      imgs: imgs.map((i) => ({ src: i.getAttribute("src").slice(0, 80), natural: i.naturalWidth, ...shown(i) })),
      svgs: [...document.querySelectorAll("svg")].map((s) => shown(s)),
    };
  });
  check(sizes.svgs.length > 0, `report: ${sizes.svgs.length} SVG plots`);
  const badSvg = sizes.svgs.filter((s) => !(s.w > 0 && s.h > 0));
  check(badSvg.length === 0, `report: every SVG plot displayed (${badSvg.length} of zero size)`);
  const badImg = sizes.imgs.filter((i) => !(i.natural > 0 && i.w > 0 && i.h > 0));
  check(badImg.length === 0, `report: every one of ${sizes.imgs.length} images displayed ${badImg.map((i) => i.src).join(" ")}`);
  await page.screenshot({ path: path.join(out, "report.png"), fullPage: false });
  await page.close();
}

async function checkReplay(browser, file, out) {
  const page = await open(browser, file, "replay");
  const state = await page.evaluate(() => {
    const r = window.binpickReplay;
    return r ? { duration: r.duration, frames: r.frames, phases: r.phases() } : null;
  });
  check(state !== null && state.frames > 1, `replay: ${state ? state.frames : 0} frames, ${state ? state.duration.toFixed(2) : 0} s`);
  if (!state) return page.close();
  const names = state.phases.map((p) => p.name);
  check(["settle", "sense", "approach", "close"].every((n) => names.includes(n)), `replay: phases ${names.join(", ")}`);
  const first = await page.evaluate(() => { window.binpickReplay.seek(0); return window.binpickReplay.pixels(); });
  await page.screenshot({ path: path.join(out, "replay_first.png") });
  check(first.lit > 0.01 * first.width * first.height, `replay: first frame not blank (${first.lit} of ${first.width * first.height} pixels drawn)`);
  const close = state.phases.find((p) => p.name === "close");
  const lift = state.phases.find((p) => p.name === "lift");
  const grasp = close ? (lift ? 0.5 * (close.t + lift.t) : close.t + 0.2) : 0;
  const at = await page.evaluate((t) => { window.binpickReplay.seek(t); return window.binpickReplay.pixels(); }, grasp);
  await page.screenshot({ path: path.join(out, "replay_grasp.png") });
  check(close !== undefined && at.hash !== first.hash, `replay: the frame at the grasp (t = ${grasp.toFixed(2)} s) differs from the first`);
  // Played (fast) from the start, it reaches the last frame.
  await page.evaluate(() => { window.binpickReplay.seek(0); window.binpickReplay.play(16); });
  const limit = 1000 * (state.duration / 16 + 20);
  await page.waitForFunction(() => !window.binpickReplay.playing, null, { timeout: limit, polling: 100 });
  const end = await page.evaluate(() => ({ frame: window.binpickReplay.frame, frames: window.binpickReplay.frames, px: window.binpickReplay.pixels() }));
  check(end.frame === end.frames - 1, `replay: played to the last frame (${end.frame + 1} of ${end.frames})`);
  check(end.px.lit > 0, "replay: last frame not blank");
  await page.screenshot({ path: path.join(out, "replay_last.png") });
  await page.close();
}

const out = path.resolve(args.out);
fs.mkdirSync(out, { recursive: true });
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "binpick-chromium-"));
// A new, empty profile (playwright passes it as --user-data-dir); WebGL through
// SwiftShader, the CPU renderer, as there is no GPU.
const browser = await chromium.launchPersistentContext(profile, {
  executablePath: "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1280, height: 860 },
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
});
try {
  if (args.report) await checkReport(browser, args.report, out);
  if (args.replay) await checkReplay(browser, args.replay, out);
} catch (e) {
  check(false, "exception: " + (e && e.stack ? e.stack : e));
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
console.log(failures === 0 ? "browser: all checks passed" : `browser: ${failures} checks failed`);
process.exit(failures === 0 ? 0 : 1);
