// Test helpers for the web tests: free ports, the real imud binary as a child process, a gpsd-protocol
// TCP client that keeps every ATT it receives, and Debian's Chromium through playwright-core.

import { spawn } from "node:child_process";
import fs from "node:fs";
import net from "node:net";
import os from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

export function log(...args) {
  console.log(`[${new Date().toISOString().slice(11, 23)}]`, ...args);
}

/// A port nobody listens on right now (the kernel's pick, released again).
export function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.on("error", reject);
    s.listen(0, "127.0.0.1", () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

export async function waitFor(what, predicate, timeoutMs = 15000, stepMs = 100) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const value = await predicate();
    if (value) return value;
    if (Date.now() > end) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await sleep(stepMs);
  }
}

export class Imud {
  constructor(binary, args, logPath) {
    this.logPath = logPath;
    const out = fs.openSync(logPath, "w");
    this.child = spawn(binary, args, { stdio: ["ignore", out, out] });
    fs.closeSync(out);
    this.exited = new Promise((resolve) => this.child.on("exit", (code, signal) => resolve({ code, signal })));
  }
  log() { return fs.readFileSync(this.logPath, "utf8"); }
  async ready() { await waitFor("imud's 'live display on' line", () => this.log().includes("live display on"), 30000); }
  async stop() {
    this.child.kill("SIGTERM");
    const r = await Promise.race([this.exited, sleep(10000).then(() => null)]);
    if (!r) {
      this.child.kill("SIGKILL");
      throw new Error("imud did not stop within 10 s of SIGTERM");
    }
    return r;
  }
}

/// Reads imud's TCP stream (every estimate of every device) and keeps each device's ATT by imud_t_ns.
export class TcpWatcher {
  constructor(port) {
    this.byDevice = new Map();
    this.count = 0;
    this.buffer = "";
    this.socket = net.connect(port, "127.0.0.1", () =>
      this.socket.write('?WATCH={"enable":true,"json":true};\n'));
    this.socket.setEncoding("utf8");
    this.socket.on("data", (chunk) => {
      this.buffer += chunk;
      let nl;
      while ((nl = this.buffer.indexOf("\n")) >= 0) {
        const line = this.buffer.slice(0, nl).trim();
        this.buffer = this.buffer.slice(nl + 1);
        if (!line) continue;
        const obj = JSON.parse(line);
        if (obj.class !== "ATT") continue;
        ++this.count;
        let m = this.byDevice.get(obj.device);
        if (!m) this.byDevice.set(obj.device, (m = new Map()));
        m.set(String(obj.imud_t_ns), obj);
        if (m.size > 20000) m.delete(m.keys().next().value);
      }
    });
    this.socket.on("error", () => {});
  }
  get(device, tNs) { return this.byDevice.get(device)?.get(String(tNs)); }
  latest(device) {
    const m = this.byDevice.get(device);
    if (!m || m.size === 0) return undefined;
    let last;
    for (const v of m.values()) last = v;
    return last;
  }
  close() { this.socket.destroy(); }
}

// The flags the machine notes say work here; a fresh profile every time.
export const kChromiumFlags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync"];

export async function launchChromium(viewport = { width: 1400, height: 900 }) {
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "imud-web-chromium-"));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: process.env.IMUD_CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    args: kChromiumFlags,
    viewport,
  });
  const page = context.pages()[0] ?? (await context.newPage());
  return {
    context, page,
    async close() {
      await context.close();
      fs.rmSync(userDataDir, { recursive: true, force: true });
    },
  };
}
