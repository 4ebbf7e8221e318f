// Opens a morphcut viewer page from disk in Debian's headless Chromium (playwright-core, never a
// downloaded browser), with every network request refused, and reports as JSON what a reader
// would see: console errors, load time, whether the 3D view is blank, what moving the slider to
// the barrier and playing the snap do, and how the picture at rest compares with a golden one.
//
// usage: node check_viewer.js PAGE.html SCREENSHOT.png [GOLDEN.png]
"use strict";
const { chromium } = require("playwright-core");
const fs = require("fs");
const path = require("path");

const CHROMIUM = process.env.MORPHCUT_CHROMIUM || "/usr/bin/chromium";
const FLAGS = [
  "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
  "--disable-component-update", "--disable-sync", "--font-render-hinting=none",
];
// A channel differing by more than this (of 255) makes a pixel count as changed.
const CHANNEL_TOLERANCE = 40;

async function main() {
  const [page_path, screenshot_path, golden_path] = process.argv.slice(2);
  const profile = fs.mkdtempSync(path.join(require("os").tmpdir(), "morphcut-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: FLAGS, viewport: { width: 1280, height: 1000 }, deviceScaleFactor: 1,
  });
  const report = { console_errors: [], network_requests: [] };
  try {
    await context.route("**/*", (route) => {
      const url = route.request().url();
      if (url.startsWith("file:") || url.startsWith("data:")) return route.continue();
      report.network_requests.push(url);
      return route.abort();
    });
    const page = await context.newPage();
    page.on("console", (message) => { if (message.type() === "error") report.console_errors.push(message.text()); });
    page.on("pageerror", (error) => report.console_errors.push(String(error)));
    const started = Date.now();
    await page.goto("file://" + path.resolve(page_path));
    try {
      await page.waitForSelector('body[data-ready="1"]', { timeout: 20000 });
    } catch (error) {
      report.ready = false;
      report.console_errors.push(String(error));
      return;
    }
    report.ready = true;
    report.load_ms = Date.now() - started;

    // Pixel statistics of the 3D view, computed in the page: `snapshot(name)` keeps the picture
    // under a name and returns its statistics, `changed(a, b)` the fraction of pixels that differ.
    const snapshot = (name) => page.evaluate(([name]) => {
      const canvas = document.getElementById("view");
      const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
      (window.__morphcutSnapshots ||= {})[name] = data;
      let coloured = 0;
      const colours = new Set();
      for (let i = 0; i < data.length; i += 4) {
        if (data[i] < 245 || data[i + 1] < 245 || data[i + 2] < 245) coloured++;
        colours.add((data[i] >> 3) << 10 | (data[i + 1] >> 3) << 5 | (data[i + 2] >> 3));
      }
      return { coloured_fraction: coloured / (data.length / 4), distinct_colours: colours.size };
    }, [name]);
    const changed = (a, b) => page.evaluate(([a, b, tolerance]) => {
      const [x, y] = [window.__morphcutSnapshots[a], window.__morphcutSnapshots[b]];
      let count = 0;
      for (let i = 0; i < x.length; i += 4) {
        if (Math.abs(x[i] - y[i]) > tolerance || Math.abs(x[i + 1] - y[i + 1]) > tolerance
          || Math.abs(x[i + 2] - y[i + 2]) > tolerance) count++;
      }
      return count / (x.length / 4);
    }, [a, b, CHANNEL_TOLERANCE]);
    const state = () => page.evaluate(() => {
      const energy = document.getElementById("energy");
      return {
        path: Number(document.body.dataset.path), frame: Number(document.body.dataset.frame),
        mark: document.body.dataset.mark, playing: document.body.dataset.state,
        marker: [Number(energy.dataset.markerX), Number(energy.dataset.markerY)],
        slider_max: Number(document.getElementById("slider").max),
        readout: document.getElementById("readout").textContent,
      };
    });

    report.rest = { ...(await snapshot("rest")), ...(await state()) };

    // The picture at rest against the golden one, both decoded by the browser.
    const box = await page.evaluate(() => {
      const r = document.getElementById("view").getBoundingClientRect();
      return { x: r.left + 1, y: r.top + 1, width: r.width - 2, height: r.height - 2 };
    });
    const shot = await page.screenshot({ clip: box });
    fs.writeFileSync(screenshot_path, shot);
    if (golden_path && fs.existsSync(golden_path)) {
      const golden = fs.readFileSync(golden_path);
      report.golden = await page.evaluate(async ([a, b, tolerance]) => {
        const decode = (base64) => new Promise((resolve, reject) => {
          const image = new Image();
          image.onload = () => {
            const canvas = document.createElement("canvas");
            canvas.width = image.width; canvas.height = image.height;
            const ctx = canvas.getContext("2d");
            ctx.drawImage(image, 0, 0);
            resolve({ w: image.width, h: image.height, data: ctx.getImageData(0, 0, image.width, image.height).data });
          };
          image.onerror = reject;
          image.src = "data:image/png;base64," + base64;
        });
        const [x, y] = [await decode(a), await decode(b)];
        if (x.w !== y.w || x.h !== y.h) return { same_size: false, size: [x.w, x.h], golden_size: [y.w, y.h] };
        let differing = 0, total = 0;
        for (let i = 0; i < x.data.length; i += 4) {
          const d = Math.max(Math.abs(x.data[i] - y.data[i]), Math.abs(x.data[i + 1] - y.data[i + 1]), Math.abs(x.data[i + 2] - y.data[i + 2]));
          total += d;
          if (d > tolerance) differing++;
        }
        const pixels = x.data.length / 4;
        return { same_size: true, differing_fraction: differing / pixels, mean_difference: total / pixels };
      }, [shot.toString("base64"), golden.toString("base64"), CHANNEL_TOLERANCE]);
    }

    // The slider to the barrier.
    const barrier = await page.evaluate(() => {
      const button = document.querySelector('#marks button[data-kind="barrier"]');
      return button ? Number(button.dataset.at) : null;
    });
    if (barrier !== null) {
      await page.evaluate((at) => {
        const slider = document.getElementById("slider");
        slider.value = String(at);
        slider.dispatchEvent(new Event("input", { bubbles: true }));
      }, barrier);
      await snapshot("barrier");
      report.barrier = { at: barrier, changed_fraction: await changed("rest", "barrier"), ...(await state()) };
    }

    // Play from the start: the snap to the path's end.
    await page.click('#marks button[data-kind="stable"]');
    const before = await state();
    const playStarted = Date.now();
    await page.click("#play");
    await page.waitForSelector('body[data-state="done"]', { timeout: 20000 });
    report.play = { from: before.frame, ms: Date.now() - playStarted, ...(await state()) };
    report.play.end_label = await page.evaluate(() => {
      const at = Number(document.body.dataset.frame);
      const button = [...document.querySelectorAll("#marks button")].find((b) => Number(b.dataset.at) === at);
      return button ? button.textContent : null;
    });

    // Every path (a sheet's stable states) opens.
    const paths = await page.evaluate(() => document.querySelectorAll("#paths button").length);
    report.paths = [];
    for (let k = 0; k < paths; k++) {
      await page.click(`#paths button[data-path="${k}"]`);
      report.paths.push({ ...(await state()), coloured_fraction: (await snapshot("path")).coloured_fraction });
    }

    // Turning the view changes the picture.
    await snapshot("before turning");
    const canvasBox = await page.locator("#view").boundingBox();
    await page.mouse.move(canvasBox.x + 300, canvasBox.y + 240);
    await page.mouse.down();
    await page.mouse.move(canvasBox.x + 380, canvasBox.y + 260, { steps: 5 });
    await page.mouse.up();
    await snapshot("turned");
    report.orbit_changed_fraction = await changed("before turning", "turned");
    // The wheel zooms, a right-button drag pans.
    await page.mouse.move(canvasBox.x + 320, canvasBox.y + 240);
    await page.mouse.wheel(0, -400);
    await snapshot("zoomed");
    report.zoom_changed_fraction = await changed("turned", "zoomed");
    await page.mouse.down({ button: "right" });
    await page.mouse.move(canvasBox.x + 380, canvasBox.y + 200, { steps: 5 });
    await page.mouse.up({ button: "right" });
    await snapshot("panned");
    report.pan_changed_fraction = await changed("zoomed", "panned");
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
    process.stdout.write(JSON.stringify(report, null, 1) + "\n");
  }
}

main().catch((error) => { console.error(error); process.exit(1); });
