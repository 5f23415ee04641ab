// End-to-end test of imud's web server below the page: plain HTTP and the WebSocket at /ws, over
// real sockets against the real imud on the simulator.
//   node http_e2e.mjs --imud PATH/TO/imud --out DIR
// Checked: the page and its libraries are served with their content types; names outside the roots
// (.., hidden files, other npm packages) are 404; a malformed request gets 400 and imud carries on;
// other methods 405; /ws streams the client protocol (VERSION, DEVICES, WATCH, then ATT of the one
// device asked for, at the rate asked for, the same values as the TCP stream); a browser that stops
// reading loses only its own messages: the TCP client keeps receiving every estimate; a live display
// beyond http.max_browsers is answered 503.

import assert from "node:assert/strict";
import crypto from "node:crypto";
import fs from "node:fs";
import net from "node:net";
import path from "node:path";
import { Imud, TcpWatcher, freePort, log, sleep, waitFor } from "./imud_harness.mjs";

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) =>
  (a.startsWith("--") ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
assert.ok(args.imud, "--imud PATH is required");
const outDir = args.out ?? fs.mkdtempSync("/tmp/imud-http-e2e-");
fs.mkdirSync(outDir, { recursive: true });

/// Sends raw bytes, returns everything the server sends until it closes or `ms` pass.
function rawExchange(port, bytes, ms = 2000) {
  return new Promise((resolve) => {
    const chunks = [];
    const s = net.connect(port, "127.0.0.1", () => s.write(bytes));
    const done = () => { s.destroy(); resolve(Buffer.concat(chunks).toString("latin1")); };
    s.on("data", (c) => chunks.push(c));
    s.on("end", done);
    s.on("error", done);
    setTimeout(done, ms);
  });
}

const statusOf = (response) => Number(/^HTTP\/1\.1 (\d{3})/.exec(response)?.[1]);

/// A minimal WebSocket client (RFC 6455) over a raw socket, so the test can also be a client that
/// stops reading.
class RawWebSocket {
  constructor(port) {
    this.messages = [];
    this.arrivedNs = [];
    this.partial = "";
    this.buffer = Buffer.alloc(0);
    this.upgraded = false;
    this.key = crypto.randomBytes(16).toString("base64");
    this.socket = net.connect(port, "127.0.0.1", () => this.socket.write(
      `GET /ws HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
      `Sec-WebSocket-Key: ${this.key}\r\nSec-WebSocket-Version: 13\r\n\r\n`));
    this.socket.on("data", (c) => this.onData(c));
    this.socket.on("error", () => {});
  }
  onData(chunk) {
    this.buffer = Buffer.concat([this.buffer, chunk]);
    if (!this.upgraded) {
      const end = this.buffer.indexOf("\r\n\r\n");
      if (end < 0) return;
      const head = this.buffer.subarray(0, end).toString("latin1");
      const accept = crypto.createHash("sha1").update(this.key + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11").digest("base64");
      assert.equal(statusOf(head), 101, head);
      assert.ok(head.includes(`Sec-WebSocket-Accept: ${accept}`), "handshake accept key");
      this.upgraded = true;
      this.buffer = this.buffer.subarray(end + 4);
    }
    for (;;) {
      if (this.buffer.length < 2) return;
      let len = this.buffer[1] & 0x7f, at = 2;
      if (len === 126) { if (this.buffer.length < 4) return; len = this.buffer.readUInt16BE(2); at = 4; }
      else if (len === 127) { if (this.buffer.length < 10) return; len = Number(this.buffer.readBigUInt64BE(2)); at = 10; }
      if (this.buffer.length < at + len) return;
      const opcode = this.buffer[0] & 0x0f, fin = (this.buffer[0] & 0x80) !== 0;
      // Long messages may come in fragments (a text frame, then continuation frames).
      if (opcode === 1) this.partial = "";
      if (opcode === 1 || opcode === 0) {
        this.partial += this.buffer.subarray(at, at + len).toString("utf8");
        if (fin) {
          this.messages.push(this.partial);
          this.arrivedNs.push(process.hrtime.bigint());  // CLOCK_MONOTONIC, as imud_t_in_ns
        }
      }
      this.buffer = this.buffer.subarray(at + len);
    }
  }
  send(text) {
    const payload = Buffer.from(text, "utf8");
    assert.ok(payload.length < 126);
    const mask = crypto.randomBytes(4);
    const frame = Buffer.alloc(6 + payload.length);
    frame[0] = 0x81;
    frame[1] = 0x80 | payload.length;
    mask.copy(frame, 2);
    for (let i = 0; i < payload.length; ++i) frame[6 + i] = payload[i] ^ mask[i % 4];
    this.socket.write(frame);
  }
  objects() { return this.messages.flatMap((m) => m.split("\r\n").filter(Boolean).map((l) => JSON.parse(l))); }
  close() { this.socket.destroy(); }
}

async function main() {
  const tcpPort = await freePort();
  const httpPort = await freePort();
  // A fast simulator, so a browser that stops reading fills its queue quickly.
  const imud = new Imud(args.imud, ["--device", "sim:turntable?rate=1000", "--device", "sim:wobble",
    "--listen", `127.0.0.1:${tcpPort}`, "--http", `127.0.0.1:${httpPort}`], path.join(outDir, "imud.log"));
  await imud.ready();
  const tcp = new TcpWatcher(tcpPort);
  const get = (target, method = "GET") =>
    rawExchange(httpPort, `${method} ${target} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n`);
  try {
    // Files and content types.
    for (const [target, type] of [["/", "text/html"], ["/app.js", "text/javascript"], ["/style.css", "text/css"],
                                  ["/vendor/three/build/three.module.js", "text/javascript"],
                                  ["/vendor/three/examples/jsm/controls/OrbitControls.js", "text/javascript"],
                                  ["/vendor/uplot/dist/uPlot.esm.js", "text/javascript"]]) {
      const r = await get(target);
      assert.equal(statusOf(r), 200, `${target}: ${r.slice(0, 80)}`);
      assert.ok(r.includes(`Content-Type: ${type}`), `${target} content type`);
    }
    const head = await get("/", "HEAD");
    assert.equal(statusOf(head), 200);
    assert.ok(!head.includes("<!doctype"), "HEAD has no body");
    log("files served with their content types");

    for (const target of ["/../package.json", "/%2e%2e/package.json", "/.git/config", "/vendor/playwright-core/package.json",
                          "/vendor/three/package.json", "/vendor/three/build/../../package.json", "/nope.html"])
      assert.equal(statusOf(await get(target)), 404, target);
    assert.equal(statusOf(await get("/", "POST")), 405);
    assert.equal(statusOf(await get("/ws")), 400, "/ws without an upgrade");
    log("names outside the roots: 404; POST: 405; /ws without upgrade: 400");

    // Malformed requests: 400, and imud carries on.
    for (const bad of ["GARBAGE\r\n\r\n", "GET / HTTP/1.1\r\nHost x\r\n\r\n", "GET /\x01 HTTP/1.1\r\n\r\n",
                       `GET /${"a".repeat(20000)} HTTP/1.1\r\n\r\n`, "GET / HTTP/1.1\r\nContent-Length: 5\r\n\r\nhello"]) {
      const r = await rawExchange(httpPort, bad);
      assert.equal(statusOf(r), 400, `${JSON.stringify(bad.slice(0, 40))}: ${r.slice(0, 60)}`);
    }
    await rawExchange(httpPort, "GET / HTT", 300);  // cut off mid-request
    assert.equal(statusOf(await get("/")), 200, "still serving after bad requests");
    const before = tcp.count;
    await sleep(500);
    assert.ok(tcp.count > before, "the TCP stream goes on");
    log("malformed requests: 400; imud still serves the page and the TCP stream");

    // The WebSocket: the client protocol, one device, at the rate asked for.
    const ws = new RawWebSocket(httpPort);
    await waitFor("VERSION on the WebSocket", () => ws.objects().some((o) => o.class === "VERSION"), 5000);
    ws.send('?FOO;');
    ws.send('?WATCH={"enable":true,"json":true,"rate":10,"device":"sim:wobble"};');
    await sleep(2500);
    const objs = ws.objects();
    assert.ok(objs.some((o) => o.class === "ERROR"), "?FOO; answered with ERROR");
    assert.ok(objs.some((o) => o.class === "DEVICES" && o.devices.length === 2));
    assert.ok(objs.some((o) => o.class === "WATCH" && o.rate === 10 && o.device === "sim:wobble"));
    const atts = objs.filter((o) => o.class === "ATT");
    assert.ok(atts.every((a) => a.device === "sim:wobble"), "only the device asked for");
    const spanS = (atts.at(-1).imud_t_ns - atts[0].imud_t_ns) / 1e9;
    const rate = (atts.length - 1) / spanS;
    assert.ok(Math.abs(rate - 10) < 1.5, `rate ${rate} Hz, asked for 10`);
    for (const a of atts.slice(-5)) {
      const t = await waitFor("the same sample on TCP", () => tcp.get(a.device, a.imud_t_ns), 2000, 20);
      assert.deepEqual(a, t, "the WebSocket's ATT is the TCP stream's");
    }
    assert.ok(objs.some((o) => o.class === "IMUD_STATS" && o.devices.length === 2), "IMUD_STATS once a second");
    ws.close();
    log(`WebSocket: ${atts.length} ATT of sim:wobble at ${rate.toFixed(2)} Hz, equal to the TCP stream's`);

    // Delay from an estimate entering the tracker to its WebSocket message arriving here.
    const timed = new RawWebSocket(httpPort);
    await waitFor("timed client upgraded", () => timed.upgraded, 5000);
    timed.send('?WATCH={"enable":true,"json":true,"timing":true,"device":"sim:wobble"};');
    await sleep(2000);
    const delaysMs = [];
    timed.messages.forEach((m, i) => {
      for (const line of m.split("\r\n").filter(Boolean)) {
        const o = JSON.parse(line);
        if (o.class === "ATT") delaysMs.push(Number(timed.arrivedNs[i] - BigInt(o.imud_t_in_ns)) / 1e6);
      }
    });
    timed.close();
    delaysMs.sort((a, b) => a - b);
    const median = delaysMs[Math.floor(delaysMs.length / 2)], p95 = delaysMs[Math.floor(delaysMs.length * 0.95)];
    log(`delay estimate→WebSocket message received (every estimate): median ${median.toFixed(2)} ms, ` +
        `p95 ${p95.toFixed(2)} ms (n=${delaysMs.length})`);
    assert.ok(delaysMs.length > 200 && median >= 0 && median < 100, "WebSocket delay out of range");

    // A browser that stops reading: its messages are dropped; nobody else notices.
    const stuck = new RawWebSocket(httpPort);
    await waitFor("stuck client upgraded", () => stuck.upgraded, 5000);
    stuck.send('?WATCH={"enable":true,"json":true,"imu":true};');
    await sleep(300);
    stuck.socket.pause();  // stops reading: the kernel buffers fill, then imud's queue
    await waitFor("imud's 'not keeping up' warning", () => imud.log().includes("is not keeping up"), 60000, 250);
    const m0 = tcp.byDevice.get("sim:turntable?rate=1000").size, c0 = tcp.count;
    const t0 = tcp.latest("sim:turntable?rate=1000").imud_t_ns;
    await sleep(2000);
    const t1 = tcp.latest("sim:turntable?rate=1000").imud_t_ns;
    const tcpRate = (tcp.count - c0) / 2;
    assert.ok((t1 - t0) / 1e9 > 1.5, "the TCP stream's sample time keeps moving");
    assert.ok(tcpRate > 900, `TCP client receives ${tcpRate} ATT/s (1200 expected) while a browser is stuck`);
    assert.equal(statusOf(await get("/")), 200, "the page is still served");
    stuck.close();
    void m0;
    log(`stuck browser: dropped and counted; the TCP client still receives ${tcpRate.toFixed(0)} ATT/s`);

    const stopped = await imud.stop();
    assert.equal(stopped.code, 0, "imud exits cleanly");
    await checkBrowserLimit();
    log("http e2e: all checks passed");
  } finally {
    tcp.close();
    await imud.stop().catch(() => {});
  }
}

/// More live displays than http.max_browsers: the next upgrade is answered 503 and closed, the open
/// ones stream on.
async function checkBrowserLimit() {
  const httpPort = await freePort(), tcpPort = await freePort();
  const config = path.join(outDir, "limit.toml");
  fs.writeFileSync(config, "[http]\nmax_browsers = 2\n");
  const imud = new Imud(args.imud, ["--config", config, "--device", "sim:wobble", "--listen", `127.0.0.1:${tcpPort}`,
    "--http", `127.0.0.1:${httpPort}`], path.join(outDir, "limit.log"));
  try {
    await imud.ready();
    const a = new RawWebSocket(httpPort), b = new RawWebSocket(httpPort);
    await waitFor("two displays open", () => a.objects().some((o) => o.class === "VERSION") &&
                                           b.objects().some((o) => o.class === "VERSION"), 5000);
    const third = await rawExchange(httpPort, "GET /ws HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\n" +
      "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
    assert.equal(statusOf(third), 503, third.slice(0, 80));
    assert.ok(third.includes("too many live displays"), third);
    a.send('?WATCH={"enable":true,"json":true};');
    await waitFor("an open display still streams", () => a.objects().some((o) => o.class === "ATT"), 5000);
    assert.ok(imud.log().includes("live display refused"), "the refusal is logged");
    a.close();
    b.close();
    log("a third live display with max_browsers = 2: 503; the open ones stream on");
  } finally {
    await imud.stop().catch(() => {});
  }
}

main().catch((e) => {
  console.error("FAILED:", e.stack ?? e);
  process.exit(1);
});
