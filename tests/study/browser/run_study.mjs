// The study page end to end in a real browser (Debian's Chromium, headless, driven by
// playwright-core): generate a tiny study, serve it with `kinvis study serve`, let two scripted
// participants complete it (practice, videos that must play, a timeout), check that the server
// stored exactly what the page offers for download, and that `kinvis study analyze` scores it.
// Usage: node run_study.mjs --kinvis PATH/kinvis --work DIR [--chromium PATH]
import { spawn, spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { chromium } from "playwright-core";

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) =>
  (a.startsWith("--") ? acc.concat([[a.slice(2), all[i + 1]]]) : acc), []));
const kinvis = args.kinvis;
const work = path.resolve(args.work || "study-browser-run");
const chromiumPath = args.chromium || process.env.KINVIS_CHROMIUM || "/usr/bin/chromium";
let failures = 0, passes = 0;
function check(ok, what) {
  if (ok) { passes += 1; } else { failures += 1; console.error("FAILED: " + what); }
}
function fatal(what) { console.error("FAILED: " + what); process.exit(1); }

fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const dir = path.join(work, "study");
// 5 s per trial leaves the scripted clicks a wide margin on a loaded machine.
const SIZE = 160, SECONDS = 5;

// 1. A tiny study: 2 data sets, 160x160, 5 s per trial at 15 frames/s, 2 participants.
const gen = spawnSync(kinvis, ["study", "generate", "-o", dir, "--datasets", "2", "--size", SIZE + "x" + SIZE,
  "--seconds", String(SECONDS), "--fps", "15", "--participants", "2", "--particles", "400", "--mesh-n", "48",
  "--warmup", "10", "--seed", "3"], { encoding: "utf8" });
if (gen.status !== 0) fatal("kinvis study generate: " + gen.stderr);
const manifest = JSON.parse(fs.readFileSync(path.join(dir, "study.json"), "utf8"));

// 2. The collection server on a free port.
const server = spawn(kinvis, ["study", "serve", dir, "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
const url = await new Promise((resolve, reject) => {
  let text = "";
  server.stdout.on("data", (chunk) => {
    text += chunk;
    const m = text.match(/at (http:\/\/127\.0\.0\.1:\d+\/)/);
    if (m) resolve(m[1]);
  });
  server.on("exit", (code) => reject(new Error("server exited with " + code)));
  setTimeout(() => reject(new Error("server did not start")), 15000);
}).catch((e) => fatal(e.message));

function toPixel(g) {
  const m = manifest.mapping;
  return { px: ((g.x - m.x_min) / (m.x_max - m.x_min)) * SIZE, py: ((m.y_max - g.y) / (m.y_max - m.y_min)) * SIZE };
}

const browser = await chromium.launch({ executablePath: chromiumPath, headless: true,
  args: ["--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu", "--autoplay-policy=no-user-gesture-required"] });
const downloads = [];
try {
  for (const participant of [1, 2]) {
    const context = await browser.newContext({ acceptDownloads: true, viewport: { width: 900, height: 700 } });
    const page = await context.newPage();
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.goto(url + "index.html?participant=" + participant);
    check(await page.locator("#start").isDisabled(), "start is disabled before consent");
    await page.locator("#consent").check();
    await page.locator("#start").click();
    let lastStaticTrial = manifest.participants[participant - 1].trials.filter((t) => t.condition === "static").length;
    let staticSeen = 0, videosChecked = 0;
    for (let guard = 0; guard < 50; ++guard) {
      await page.waitForFunction(() => ["ready", "done"].includes(document.body.dataset.phase));
      if (await page.evaluate(() => document.body.dataset.phase) === "done") break;
      await page.locator("#go").click();
      await page.waitForFunction(() => document.getElementById("stage").dataset.onset !== "");
      const info = await page.evaluate(() => ({ ...document.getElementById("stage").dataset }));
      const d = info.practice === "1" ? manifest.practice : manifest.datasets.find((x) => x.id === info.dataset);
      const isVideo = info.condition !== "static";
      if (isVideo) {
        // The video really plays: decoded frames, the right size, time advancing.
        const before = await page.evaluate(() => {
          const v = document.getElementById("movie");
          return { t: v.currentTime, ready: v.readyState, w: v.videoWidth, h: v.videoHeight, error: v.error && v.error.code, paused: v.paused };
        });
        await page.waitForTimeout(300);
        const after = await page.evaluate(() => document.getElementById("movie").currentTime);
        check(before.error === null && before.ready >= 2 && !before.paused, "video " + info.dataset + " plays: " + JSON.stringify(before));
        check(before.w === SIZE && before.h === SIZE, "video size " + before.w + "x" + before.h);
        check(after > before.t, "video time advances (" + before.t + " -> " + after + ")");
        videosChecked += 1;
      } else {
        const natural = await page.evaluate(() => document.getElementById("still").naturalWidth);
        check(natural === SIZE, "static image width " + natural);
      }
      const rect = await page.evaluate((video) => {
        const r = document.getElementById(video ? "movie" : "still").getBoundingClientRect();
        return { left: r.left, top: r.top, width: r.width, height: r.height };
      }, isVideo);
      const click = async (g) => {
        const p = toPixel(g);
        await page.mouse.click(rect.left + (p.px / SIZE) * rect.width, rect.top + (p.py / SIZE) * rect.height);
      };
      check(info.task === "max", "the first task is the maximum");
      await click(d.max);
      if (info.practice === "1" || isVideo) {
        await click(d.min);  // kinetic: both right
      } else if (participant === 1 && ++staticSeen === lastStaticTrial) {
        // Participant 1 lets the last static trial run out: the countdown ends it.
        await page.waitForFunction(() => document.body.dataset.phase !== "trial", null, { timeout: (SECONDS + 5) * 1000 });
      } else {
        await click(d.max);  // the lowest point answered at the peak: wrong
      }
    }
    check(videosChecked >= 1, "participant " + participant + " saw at least one video");
    await page.waitForFunction(() => ["server", "failed"].includes(document.body.dataset.saved));
    check(await page.evaluate(() => document.body.dataset.saved) === "server", "answers stored on the server");
    const saved = await page.evaluate(() => window.kinvisStudy.saved.saved);
    const [download] = await Promise.all([page.waitForEvent("download"), page.locator("#download-csv").click()]);
    const target = path.join(work, "download-p" + participant + ".csv");
    await download.saveAs(target);
    downloads.push(target);
    const served = fs.readFileSync(path.join(dir, saved), "utf8");
    check(served === fs.readFileSync(target, "utf8"), "the stored file equals the download");
    const rows = served.trim().split("\n");
    check(rows[0] === "participant,session,trial,practice,dataset,condition,task,px,py,x,y,time_ms,timed_out", "CSV header");
    const practiceRows = rows.filter((r) => r.split(",")[3] === "1").length;
    check(practiceRows === 2 * manifest.conditions.length, "practice rows " + practiceRows);
    check(rows.length === 1 + 2 * (manifest.datasets.length + manifest.conditions.length), "rows " + rows.length);
    if (participant === 1) {
      check(rows.some((r) => r.endsWith(",1") && r.includes(",static,min,,,,," + SECONDS * 1000 + ",1")), "a timed-out row");
      await page.screenshot({ path: path.join(work, "done.png") });
    }
    check(errors.length === 0, "no page errors: " + errors.join("; "));
    await context.close();
  }
} finally {
  await browser.close();
  server.kill("SIGTERM");
}

// 3. The analysis of both participants: kinetic all right, static max right and min wrong.
const results = fs.readdirSync(path.join(dir, "results")).filter((f) => f.endsWith(".csv")).map((f) => path.join(dir, "results", f));
check(results.length === 2, "two results files on the server");
const analysis = spawnSync(kinvis, ["study", "analyze", ...results, "--json", path.join(work, "analysis.json")], { encoding: "utf8" });
check(analysis.status === 0, "analyze exits 0: " + analysis.stderr);
const out = analysis.stdout;
check(/Find Max\s+2 \(100%\)\s+2 \(100%\)/.test(out), "Table I max row:\n" + out);
check(/Find Min\s+2 \(100%\)\s+0 \(0%\)/.test(out), "Table I min row");
check(/Combined\s+4 \(100%\)\s+2 \(50%\)/.test(out), "Table I combined row");
// Pairs (data set x task) kinetic - static: max 0, min 1 for each data set: t = 0.5 / (sqrt(1/3) / 2).
check(/t = 1\.73, df = 3/.test(out), "t-test line");
check(fs.existsSync(path.join(dir, "accuracy.png")), "plot written");

console.log(passes + " passed, " + failures + " failed");
process.exit(failures === 0 ? 0 : 1);
