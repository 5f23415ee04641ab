// Live plots of one device's gyro (deg/s), accelerometer (m/s²) and magnetometer (µT) over the
// last kWindowS seconds, from the ATT reports (body frame, as the stream gives them). uPlot redraws
// a whole chart per update, so the charts are redrawn at kRedrawHz, not per report.

import uPlot from "uplot";

const kWindowS = 10;
const kRedrawHz = 15;
const kColors = ["#ff5d5d", "#5ddf6a", "#5da8ff"];

const kCharts = [
  { id: "plot-gyro", title: "gyro (deg/s, bias-corrected)", keys: ["gyro_x", "gyro_y", "gyro_z"] },
  { id: "plot-acc", title: "accelerometer (m/s²)", keys: ["acc_x", "acc_y", "acc_z"] },
  { id: "plot-mag", title: "magnetometer (µT)", keys: ["mag_x", "mag_y", "mag_z"] },
];

export class LivePlots {
  constructor() {
    this.t = [];
    this.series = kCharts.map(() => [[], [], []]);
    this.lastRedrawMs = 0;
    this.t0 = null;
    this.charts = kCharts.map((c) => {
      const el = document.getElementById(c.id);
      const opts = {
        title: c.title,
        width: Math.max(el.clientWidth - 2, 200),
        height: 180,
        scales: { x: { time: false } },
        axes: [
          { stroke: "#8a96a3", grid: { stroke: "#252c35" }, ticks: { stroke: "#252c35" }, label: "s" },
          { stroke: "#8a96a3", grid: { stroke: "#252c35" }, ticks: { stroke: "#252c35" }, size: 50 },
        ],
        series: [{ label: "t" }, ...["x", "y", "z"].map((a, i) => ({ label: a, stroke: kColors[i], width: 1.5 }))],
        legend: { live: false },
      };
      return { el, plot: new uPlot(opts, [[], [], [], []], el) };
    });
    new ResizeObserver(() => {
      for (const c of this.charts) c.plot.setSize({ width: Math.max(c.el.clientWidth - 2, 200), height: 180 });
    }).observe(document.getElementById("plots"));
  }

  clear() {
    this.t = [];
    this.series = kCharts.map(() => [[], [], []]);
    this.t0 = null;
  }

  add(att) {
    const tS = att.imud_t_ns / 1e9;
    // Time going back: a restarted imud or a looping replay. Start the window over.
    if (this.t0 !== null && tS - this.t0 < (this.t[this.t.length - 1] ?? 0) - 1) this.clear();
    if (this.t0 === null) this.t0 = tS;
    this.t.push(tS - this.t0);
    kCharts.forEach((c, ci) => c.keys.forEach((k, ai) => this.series[ci][ai].push(att[k] ?? null)));
    const cutoff = this.t[this.t.length - 1] - kWindowS;
    let drop = 0;
    while (drop < this.t.length && this.t[drop] < cutoff) ++drop;
    if (drop > 0) {
      this.t.splice(0, drop);
      for (const s of this.series) for (const a of s) a.splice(0, drop);
    }
  }

  redraw(nowMs) {
    if (nowMs - this.lastRedrawMs < 1000 / kRedrawHz) return;
    this.lastRedrawMs = nowMs;
    this.charts.forEach((c, ci) => c.plot.setData([this.t, ...this.series[ci]]));
  }
}
