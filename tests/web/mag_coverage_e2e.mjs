// End-to-end test of the page's "Magnetometer coverage" panel: the real imud on three simulated
// 1 kHz devices that turn, Debian's headless Chromium on the page, and `imuctl calibrate mag` on what
// imud recorded of the same run.
//   node mag_coverage_e2e.mjs --imud PATH/TO/imud --imuctl PATH/TO/imuctl --out DIR
// The devices, and what the test works out for each without the page:
//   equator:   a level board on a turntable in a horizontal field: the field turns in the body's
//              x-y plane, so exactly the 8 cells with z = 0 are covered (±x, ±y, ±x±y; the equator
//              splits evenly, 1/8 each), 8 of 26 = 31 %, and both poles (+z, -z) are missing.
//   turntable: sim:turntable (20° tilt, 45 °/s about the vertical, field dipping 63°): the field
//              traces a cone in the body frame; the cells it crosses are worked out here from the
//              scenario's geometry (by angles, tilt ±3° for margin) and must be covered, those it
//              never comes near must be missing (+z among them).
//   tumbling:  sim:tumbling, flipping every 2-3 s: covers more than either turntable.
// The turntables are noise-free (ideal=1): the simulator's magnetometer noise at 1 kHz (about 5 µT
// per axis on a 40 µT field) would scatter a few readings into the cells next to the band, which
// then count as covered by the batch's own rule (3 readings, 0.2 %). Tumbling keeps its noise.
// Also: the share and the missing text on the page are those of its cells; the panel works for each
// device through its own picker; reset empties it; NED gives the same cells (body vectors are turned
// back to the device's axes); the page keeps at most 2000 points a device and receives the reports
// at its display rate, not the devices' 1 kHz; imuctl on the recording names the same cells.

import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { Imud, canvasStats, freePort, launchChromium, log, sleep, waitFor } from "./imud_harness.mjs";
import { joinDirections, sphereCoverage } from "../../web/sphere_coverage.js";

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) =>
  (a.startsWith("--") ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
assert.ok(args.imud, "--imud PATH is required");
const outDir = args.out ?? fs.mkdtempSync("/tmp/imud-mag-e2e-");
fs.rmSync(outDir, { recursive: true, force: true });
fs.mkdirSync(outDir, { recursive: true });

const kEquatorToml = `# A level board on a turntable, 45 °/s about the vertical, in a horizontal field.
[body]
mass = 0.05
inertia = [1e-5, 1e-5, 1e-5]
orientation = [1.0, 0.0, 0.0, 0.0]
angular_velocity = [0.0, 0.0, 0.7853981633974483]
pivot = true
[imu]
magnetic_field = [0.0, 40.0, 0.0]
[run]
duration = "forever"
`;
const equatorFile = path.join(outDir, "equator.toml");
fs.writeFileSync(equatorFile, kEquatorToml);
const kDevices = {
  equator: `sim:${equatorFile}?rate=1000&ideal=1`,
  turntable: "sim:turntable?rate=1000&ideal=1",
  tumbling: "sim:tumbling?rate=1000",
};
const kAll = Object.values(kDevices);
const kDisplayHz = 60;

// ---- the cells, worked out by angles (the slow, obvious way) -------------------------------------

const cells = [];  // faces, edges, corners, as sphere_coverage.hpp lists them
for (let nz = 1; nz <= 3; ++nz)
  for (const x of [-1, 0, 1]) for (const y of [-1, 0, 1]) for (const z of [-1, 0, 1]) {
    if (Math.abs(x) + Math.abs(y) + Math.abs(z) !== nz) continue;
    const n = Math.hypot(x, y, z);
    cells.push({ d: [x / n, y / n, z / n], name: [x, y, z].map((v, k) => (v ? (v > 0 ? "+" : "-") + "xyz"[k] : "")).join("") });
  }
const nearestCell = (v) => {
  const n = Math.hypot(...v);
  let best = 0, bestAngle = Infinity;
  cells.forEach((c, k) => {
    const a = Math.acos(Math.max(-1, Math.min(1, (v[0] * c.d[0] + v[1] * c.d[1] + v[2] * c.d[2]) / n)));
    if (a < bestAngle - 1e-12) { best = k; bestAngle = a; }
  });
  return best;
};
/// Shares of the cells along one turn of the turntable: m_body = Rx(tilt)ᵀ Rz(ψ)ᵀ B, ψ uniform.
function turntableShares(tiltDeg, field) {
  const t = (tiltDeg * Math.PI) / 180;
  const shares = new Array(cells.length).fill(0);
  const n = 7200;
  for (let k = 0; k < n; ++k) {
    const p = (2 * Math.PI * k) / n;
    const w = [Math.cos(p) * field[0] + Math.sin(p) * field[1], -Math.sin(p) * field[0] + Math.cos(p) * field[1], field[2]];
    const b = [w[0], Math.cos(t) * w[1] + Math.sin(t) * w[2], -Math.sin(t) * w[1] + Math.cos(t) * w[2]];
    shares[nearestCell(b)] += 1 / n;
  }
  return shares;
}

// ---- the page -----------------------------------------------------------------------------------

const summary = (page, device) => page.evaluate((d) => imudPage.magCoverage.summary(d), device);
/// The device picked in the panel's menu, and the one the panel last drew.
const panelDevices = (page) => page.evaluate(() => ({
  picked: document.getElementById("mag-device").value,
  drawn: document.getElementById("mag-panel").dataset.device,
}));

const panelWithItsSummary = (page, device) => page.evaluate((d) => new Promise((resolve, reject) => {
  const started = performance.now();
  const tick = () => {
    const s = imudPage.magCoverage.summary(d);
    const root = document.getElementById("mag-panel");
    if (root.dataset.readings === String(s.readings)) {
      resolve({ s, t: { device: document.getElementById("mag-device").value,
                        covered: document.getElementById("mag-covered").textContent,
                        missing: document.getElementById("mag-missing").textContent,
                        dataCovered: root.dataset.covered } });
    } else if (performance.now() - started > 5000) {
      reject(new Error(`the panel never caught up: ${root.dataset.readings} readings drawn, ${s.readings} arrived`));
    } else {
      requestAnimationFrame(tick);
    }
  };
  requestAnimationFrame(tick);
}), device);

/// imuctl calibrate mag on a recorded imu.csv: the cells it reports, from its coverage line (a fit)
/// or its error (no ellipsoid fits a single turn, or too little coverage).
function imuctlCoverage(csv) {
  const run = spawnSync(args.imuctl, ["calibrate", "mag", csv], { encoding: "utf8" });
  const text = `${run.stdout}${run.stderr}`;
  const m = text.match(/coverage (\d+) of 26 directions \((\d+) %\)(?:; missing: ([^\n]*))?/) ??
            text.match(/cover (\d+) of 26 directions \((\d+) %[^)]*\); turn the device so that the sensor's axes also point towards: ([^\n]*)/);
  return m ? { covered: Number(m[1]), percent: Number(m[2]), missing: (m[3] ?? "").trim(), text } : { text };
}

async function main() {
  const tcpPort = await freePort();
  const httpPort = await freePort();
  const recDir = path.join(outDir, "rec");
  const imud = new Imud(args.imud, [...kAll.flatMap((d) => ["--device", d]), "--listen", `127.0.0.1:${tcpPort}`,
                                    "--http", `127.0.0.1:${httpPort}`, "--record", recDir], path.join(outDir, "imud.log"));
  await imud.ready();
  const browser = await launchChromium({ width: 1400, height: 1100 });
  const { page } = browser;
  const pageErrors = [];
  page.on("pageerror", (e) => pageErrors.push(e.message));
  try {
    await page.goto(`http://127.0.0.1:${httpPort}/`);
    await page.waitForSelector('#connection[data-state="live"]', { timeout: 15000 });
    await page.selectOption("#rate", String(kDisplayHz));
    assert.equal(await page.isVisible("#mag-panel"), false, "the panel starts closed");
    const fpsOver = async (ms) => {
      const a = await page.evaluate(() => ({ f: imudPage.frames, t: performance.now() }));
      await sleep(ms);
      const b = await page.evaluate(() => ({ f: imudPage.frames, t: performance.now() }));
      return ((b.f - a.f) * 1000) / (b.t - a.t);
    };
    await sleep(2000);
    const fpsClosed = await fpsOver(4000);
    await page.check("#mag-toggle");
    await page.waitForSelector("#mag-panel", { state: "visible" });
    const openedMs = Date.now();
    const options = await page.evaluate(() => [...document.querySelectorAll("#mag-device option")].map((o) => o.value));
    assert.deepEqual(options, kAll, "the panel's device picker lists every device");

    // Two turns of the turntables (8 s each).
    await waitFor("16 s of readings from every device", async () => {
      const s = await Promise.all(kAll.map((d) => summary(page, d)));
      return s.every((x) => x && x.spanS >= 16.5);
    }, 60000, 500);
    const elapsedS = (Date.now() - openedMs) / 1000;
    const fpsOpen = await fpsOver(4000);
    log(`frame rate: ${fpsClosed.toFixed(1)} fps with the panel closed, ${fpsOpen.toFixed(1)} fps open ` +
        `(headless Chromium, software WebGL, 1400x1100, three 1 kHz devices)`);
    log(`imud dropped ${await page.evaluate(() => imudPage.dropped)} messages for the page (behind); page ${await page.evaluate(() => imudPage.fps.toFixed(1))} fps`);
    const got = Object.fromEntries(await Promise.all(Object.entries(kDevices).map(async ([k, d]) => [k, await summary(page, d)])));
    for (const [k, s] of Object.entries(got))
      log(`${k}: ${s.cellsCovered} of 26 (${s.percent} %), ${s.readings} readings over ${s.spanS.toFixed(1)} s ` +
          `of device time (${elapsedS.toFixed(1)} s on the wall), ` +
          `${s.points} points; ${s.text}`);

    // Light: the display rate, not 1 kHz; the points bounded.
    for (const [k, s] of Object.entries(got)) {
      const hz = (s.readings - 1) / s.spanS;  // per second of the device's time (WATCH "rate" counts that)
      log(`${k}: ${hz.toFixed(1)} readings per second of device time on the page (the device: 1000)`);
      // Never more than the display rate; less when imud drops messages for a page that is behind.
      assert.ok(hz <= kDisplayHz * 1.02 && hz > kDisplayHz / 2, `${k}: ${hz.toFixed(1)} readings/s on the page, not the display rate`);
      assert.ok(s.points <= 2000, `${k}: ${s.points} points kept`);
    }

    // The equator: exactly the 8 cells with z = 0; both poles missing.
    const zZero = cells.filter((c) => Math.abs(c.d[2]) < 1e-9).map((c) => c.name);
    assert.equal(zZero.length, 8);
    const eq = got.equator;
    assert.equal(eq.cellsCovered, 8, `equator: ${eq.cellsCovered} cells`);
    assert.equal(eq.percent, Math.round((100 * 8) / 26));
    assert.deepEqual(eq.missing, cells.map((c) => c.name).filter((n) => !zZero.includes(n)));
    assert.ok(eq.missing.includes("+z") && eq.missing.includes("-z"), "both poles missing");

    // The tilted turntable: the cone's cells from the geometry.
    const field = [0, 20, -40];  // the simulator's default, µT ENU
    const sharesAll = [17, 20, 23].map((tilt) => turntableShares(tilt, field));
    const sure = cells.filter((_, k) => sharesAll.every((s) => s[k] >= 0.01)).map((c) => c.name);
    const never = cells.filter((_, k) => sharesAll.every((s) => s[k] === 0)).map((c) => c.name);
    log(`turntable, from the geometry: covered for sure ${sure.join(" ")}; never near: ${never.length} cells`);
    const tt = got.turntable;
    for (const n of sure) assert.ok(!tt.missing.includes(n), `turntable: ${n} should be covered`);
    for (const n of never) assert.ok(tt.missing.includes(n), `turntable: ${n} should be missing`);
    assert.ok(tt.missing.includes("+z"), "turntable: +z missing");
    assert.ok(sure.length >= 4 && never.length >= 15, "the geometry decides most cells");

    // Tumbling covers more.
    assert.ok(got.tumbling.cellsCovered > Math.max(eq.cellsCovered, tt.cellsCovered) + 6,
              `tumbling ${got.tumbling.cellsCovered} cells`);

    // What the panel shows is its cells, for each device picked.
    for (const [k, d] of Object.entries(kDevices)) {
      await page.selectOption("#mag-device", d);
      await waitFor(`the panel on ${k}`, async () => {
        const p = await panelDevices(page);
        return p.picked === d && p.drawn === d;
      }, 3000, 50);
      // The panel redraws at most every few hundred ms while readings keep arriving, so its text is
      // compared with the summary of the same readings: read both in an animation frame after one
      // where the panel has drawn everything that has arrived (no message can land within a frame).
      const { s, t } = await panelWithItsSummary(page, d);
      assert.equal(t.covered, `${s.cellsCovered} of 26 directions (${s.percent} %)`, `${k}: covered text`);
      const missingText = s.missing.length <= 12 ? s.missing.join(", ")
                        : `${s.missing.slice(0, 12).join(", ")} and ${s.missing.length - 12} more`;
      assert.equal(t.missing, s.missing.length ? `missing: ${missingText}` : "every direction covered", `${k}: missing text`);
      assert.equal(t.dataCovered, String(s.cellsCovered));
      const ink = await canvasStats(page, "mag-view");
      log(`${k} panel: "${t.covered}" "${t.missing}"; sphere ${(100 * ink.green).toFixed(1)} % green, ${(100 * ink.red).toFixed(1)} % red`);
      await page.locator("#mag-panel").screenshot({ path: path.join(outDir, `mag_${k}.png`) });
      // Red where cells are missing: a few missing cells may all face away from the camera (tumbling
      // with only +y missing drew 0.4 % red), so red is required where a quarter or more are missing.
      assert.ok(ink.green > 0.002 && (s.missing.length < 7 || ink.red > 0.01), `${k}: the sphere is not painted`);
    }

    // Reset: the picked device (tumbling) starts over.
    // Clicked and read in one task of the page: nothing else can arrive in between.
    const afterReset = await page.evaluate((d) => {
      document.getElementById("mag-reset").click();
      return imudPage.magCoverage.summary(d);
    }, kDevices.tumbling);
    assert.ok(afterReset.readings === 0 && afterReset.cellsCovered === 0 && afterReset.points === 0,
              `after reset: ${JSON.stringify(afterReset)}`);
    assert.ok((await summary(page, kDevices.equator)).readings > 500, "reset leaves the other devices alone");
    await waitFor("tumbling coverage again", async () => (await summary(page, kDevices.tumbling)).cellsCovered >= 10, 20000, 200);
    log("reset: tumbling started over and covers again");

    // NED: the same cells (the page turns FRD body vectors back to the device's axes).
    await page.selectOption("#frame", "NED");
    await page.selectOption("#mag-device", kDevices.equator);
    await page.click("#mag-reset");
    await waitFor("a turn in NED", async () => (await summary(page, kDevices.equator)).spanS >= 8.5, 30000, 500);
    const ned = await summary(page, kDevices.equator);
    assert.deepEqual(ned.missing, eq.missing, "NED: the equator's missing cells");
    log(`NED: equator ${ned.cellsCovered} of 26, the same cells`);
    await page.selectOption("#frame", "ENU");

    // imuctl calibrate mag on imud's recording of the same run. No ellipsoid fits a single turn, so
    // for the turntables imuctl counts the readings less their mean (its fallback): the page's cells
    // on the same recorded readings, centred the same way, must give its answer (exactly on the
    // equator, within a pair of neighbouring cells on the tilted cone: see below). For the
    // equator the mean is the origin, so that is also what the page showed live; for the tilted cone
    // the mean moves the cone to a band, which imuctl reports (the page, centred on the tracker's
    // calibration, shows the cone). Tumbling fits: imuctl counts its calibrated readings, within two
    // cells of the page.
    if (args.imuctl) {
      const dirs = fs.readdirSync(recDir).filter((n) => fs.existsSync(path.join(recDir, n, "imu.csv")));
      for (const k of Object.keys(kDevices)) {
        const dir = dirs.find((n) => n.includes(k));
        assert.ok(dir, `a recording of ${k} in ${recDir}: ${dirs}`);
        const csv = path.join(recDir, dir, "imu.csv");
        const r = imuctlCoverage(csv);
        assert.ok(r.covered !== undefined, `${k}: imuctl names its coverage: ${r.text}`);
        const fitted = /\[device\.calibration\]/.test(r.text);
        log(`imuctl calibrate mag ${dir}/imu.csv: ${fitted ? "fits" : "no fit"}, ${r.covered} of 26 (${r.percent} %)` +
            (r.missing ? `, missing: ${r.missing}` : "") + `; page live: ${got[k].cellsCovered} of 26`);
        if (k === "tumbling") {
          assert.ok(fitted && Math.abs(r.covered - got[k].cellsCovered) <= 2, `imuctl ${r.covered} vs page ${got[k].cellsCovered}`);
          continue;
        }
        assert.ok(!fitted, `${k}: a single turn fits no ellipsoid`);
        const mags = fs.readFileSync(csv, "utf8").split("\n").filter((l) => l && !l.startsWith("#"))
          .map((l) => l.split(",").slice(7, 10).map(Number)).filter((m) => m.length === 3 && m.every(Number.isFinite));
        const mean = [0, 1, 2].map((i) => mags.reduce((a, m) => a + m[i], 0) / mags.length);
        const centred = sphereCoverage(mags.map((m) => m.map((v, i) => v - mean[i])));
        // The tilted turntable's band, centred on its mean, runs exactly along cell boundaries (an
        // ideal sensor on a cone): the two sums of the mean (C++ and JS, in their own order) move
        // readings across them, and a neighbouring pair of cells can change which of them reaches
        // its threshold (seen: -y and +y swapped for -y+z and +y-z) or both cross it (seen in a clean
        // run: 10 against 12). There the counts agree within one such pair; on the equator, where
        // nothing lies on a boundary, the count and the names are exact.
        if (k === "equator") {
          assert.equal(r.covered, centred.cellsCovered, `${k}: imuctl and the page's cells on the recording`);
          assert.equal(r.missing, joinDirections(centred.missing), `${k}: imuctl's missing directions`);
          assert.equal(r.missing, joinDirections(got[k].missing), "equator: imuctl and the page live");
        } else {
          // On the band the count is ill-conditioned: a mean a rounding away moves whole rows of
          // readings across a boundary (seen: imuctl 8 against the page's 12 on a recording cut at
          // another point of the turn). So imuctl's count must be one the page gives for a mean
          // within 1e-6 µT of its own on each axis, or within one pair of the unmoved one.
          const counts = [];
          for (const dx of [-1e-6, 0, 1e-6]) for (const dy of [-1e-6, 0, 1e-6]) for (const dz of [-1e-6, 0, 1e-6]) {
            const m = [mean[0] + dx, mean[1] + dy, mean[2] + dz];
            counts.push(sphereCoverage(mags.map((v) => v.map((x, i) => x - m[i]))).cellsCovered);
          }
          const lo = Math.min(...counts), hi = Math.max(...counts);
          log(`${k}: the page's cells on the recording ${centred.cellsCovered} (${lo} to ${hi} for the mean moved by 1e-6 µT)`);
          assert.ok((r.covered >= lo && r.covered <= hi) || Math.abs(r.covered - centred.cellsCovered) <= 2,
                    `${k}: imuctl ${r.covered} and the page's ${centred.cellsCovered} (${lo} to ${hi}) cells on the recording`);
        }
      }
    }
    assert.deepEqual(pageErrors, [], "JavaScript errors on the page");
    await page.screenshot({ path: path.join(outDir, "page_with_mag_panel.png"), fullPage: true });
    log("mag coverage e2e: all checks passed; screenshots in", outDir);
  } finally {
    await browser.close();
    await imud.stop().catch(() => {});
  }
}

main().catch((e) => {
  console.error("FAILED:", e.stack ?? e);
  process.exit(1);
});
