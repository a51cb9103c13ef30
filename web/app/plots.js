// Line plots on uPlot (bundled, served from /vendor/). One helper builds every chart of the page so
// that they share axes styling, units in the axis labels, legends and the baseline-grey /
// tuned-in-colour convention. Charts follow their container's size.
// uPlot comes from /vendor/uPlot.iife.min.js, a classic script defining window.uPlot. It is loaded
// on first use (index.html preloads it), so that the controls never wait for the charts.
import { MARKERS, markerD } from './series-styles.js';
import { loadScript } from './ui.js';

const uPlot = () => window.uPlot;
export const loadUPlot = () => loadScript('/vendor/uPlot.iife.min.js', 'uPlot', 'the chart library (uPlot)');

const css = (name) => getComputedStyle(document.documentElement).getPropertyValue(name).trim();

/// The series colours, Okabe–Ito order (blue first: it is "tuned"), read from style.css.
export function palette() {
  return ['--oi-blue', '--oi-vermillion', '--oi-green', '--oi-purple', '--oi-orange', '--oi-sky', '--oi-black'].map(css);
}
export const baselineColour = () => css('--baseline');
export const tunedColour = () => css('--tuned');

const axisStyle = () => ({
  stroke: css('--ink-soft'),
  grid: { stroke: css('--line-soft'), width: 1 },
  ticks: { stroke: css('--line'), width: 1, size: 4 },
  font: '11px system-ui, sans-serif',
  labelFont: '11px system-ui, sans-serif',
  size: 34,
  labelSize: 16,
  gap: 3,
});

/// A line chart in `container`. spec = {
///   title, xLabel, yLabel,                     // axis labels carry the unit: "Torque (N·m/kg)"
///   x: number[],                               // shared x values
///   series: [{label, values, colour, dash, width, fill, marker, hollow}],  // marker: a shape of
///                                              // series-styles.js MARKERS, drawn along the line
///   legend: true|false, yRange: [lo, hi] (optional), compact: bool (small multiples) }
/// Returns {update(spec), destroy()}; update keeps the chart when the series layout is unchanged.
export function linePlot(container, spec) {
  let chart = null;
  let layoutKey = '';
  let current = spec;

  const size = () => {
    const r = container.getBoundingClientRect();
    const legendH = current.legend === false ? 0 : legendHeight(container);
    const titleH = current.title ? 18 : 0;
    return { width: Math.max(80, Math.floor(r.width)), height: Math.max(50, Math.floor(r.height - legendH - titleH)) };
  };

  const build = () => {
    chart?.destroy();
    const { width, height } = size();
    const compact = !!current.compact;
    const xAxis = { ...axisStyle(), label: current.xLabel, size: compact ? 22 : 30, labelSize: current.xLabel ? 14 : 0 };
    const yAxis = { ...axisStyle(), label: current.yLabel, size: compact ? 32 : 40, labelSize: current.yLabel ? 14 : 0 };
    if (compact) {
      xAxis.font = yAxis.font = '10px system-ui, sans-serif';
      xAxis.ticks = { ...xAxis.ticks, size: 3 };
    }
    const options = {
      title: current.title,
      width,
      height,
      cursor: { drag: { x: false, y: false }, points: { size: 5 } },
      // The live legend's key is a line, dashed where its series is (style.css draws it as a line).
      legend: { show: current.legend !== false, live: !compact, markers: { dash: (u, i) => (current.series[i - 1]?.dash?.length ? 'dashed' : 'solid') } },
      scales: {
        // Functions, so that update() with new ranges takes effect without rebuilding the chart.
        x: { time: false, range: (u, lo, hi) => current.xRange ?? [lo, hi] },
        y: { range: (u, lo, hi) => current.yRange ?? padRange(lo, hi) },
      },
      axes: [xAxis, yAxis],
      hooks: { draw: [(u) => drawMarkers(u, current.series), (u) => showRange(container, u)] },
      series: [
        { label: current.xLabel || 'x' },
        ...current.series.map((s) => ({
          label: s.label,
          stroke: s.colour,
          width: s.width ?? 1.75,
          dash: s.dash,
          fill: s.fill,
          // Not a uPlot option: the markers are drawn by the draw hook below (uPlot draws circles only).
          marker: s.marker,
          points: { show: false },
          value: (u, v) => (v == null ? '–' : v.toFixed(2)),
        })),
      ],
    };
    chart = new (uPlot())(options, data(), container);
    layoutKey = key(current);
  };

  const data = () => [current.x, ...current.series.map((s) => s.values)];
  const key = (s) => JSON.stringify([s.title, s.xLabel, s.yLabel, s.x.length, s.series.map((x) => [x.label, x.colour, x.dash, x.marker])]);

  const observer = new ResizeObserver(() => {
    if (!chart) return;
    const next = size();
    if (next.width !== chart.width || next.height !== chart.height) chart.setSize(next);
  });
  observer.observe(container);
  let destroyed = false;
  // Callers need not wait for uPlot: the chart appears once it has loaded.
  if (window.uPlot) build();
  else loadUPlot().then(() => !destroyed && build(), (e) => (container.textContent = e.message));

  return {
    update(next) {
      current = next;
      if (!chart) return;
      if (key(next) !== layoutKey) build();
      else chart.setData(data());
    },
    destroy() {
      destroyed = true;
      observer.disconnect();
      chart?.destroy();
      chart = null;
    },
    get chart() {
      return chart;
    },
  };
}

/// The y range as drawn, on the container (data-y-range="lo,hi"): what a reader of the page, or a
/// test, can compare across small multiples.
function showRange(container, u) {
  container.dataset.yRange = `${u.scales.y.min},${u.scales.y.max}`;
}

/// Each series' marker, two to five times along the visible x range (about one per 45 px, so a
/// small plot of ten lines is not covered in them); each shape starts at its own offset so that
/// markers of different lines do not cover each other.
function drawMarkers(u, series) {
  const { ctx } = u;
  const ratio = window.devicePixelRatio || 1;
  const { min, max } = u.scales.x;
  const step = (max - min) / Math.max(2, Math.min(5, Math.round(u.bbox.width / ratio / 45)));
  ctx.save();
  ctx.beginPath();
  ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
  ctx.clip();
  series.forEach((s, k) => {
    if (!s.marker || !s.values?.length) return;
    const offset = ((MARKERS.indexOf(s.marker) + 0.5) / MARKERS.length) * step;
    ctx.fillStyle = s.hollow ? '#fff' : s.colour;
    ctx.strokeStyle = s.colour;
    ctx.lineWidth = 1.2 * ratio;
    for (let x = min + offset; x <= max; x += step) {
      const y = valueAt(u.data[0], u.data[k + 1], x);
      if (y == null) continue;
      const path = new Path2D(markerD(s.marker, u.valToPos(x, 'x', true), u.valToPos(y, 'y', true), 6 * ratio));
      if (s.marker !== 'cross') ctx.fill(path);
      ctx.stroke(path);
    }
  });
  ctx.restore();
}

/// The series' value at x, linearly between samples (xs ascending); null outside or in a gap.
function valueAt(xs, ys, x) {
  let i = 1;
  while (i < xs.length && xs[i] < x) i++;
  if (i >= xs.length || ys[i] == null || ys[i - 1] == null) return null;
  const t = (x - xs[i - 1]) / (xs[i] - xs[i - 1] || 1);
  return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}

function legendHeight(container) {
  const legend = container.querySelector('.u-legend');
  return legend ? legend.getBoundingClientRect().height : 18;
}

function padRange(lo, hi) {
  if (!Number.isFinite(lo) || !Number.isFinite(hi)) return [0, 1];
  if (lo === hi) return [lo - 1, hi + 1];
  const pad = 0.06 * (hi - lo);
  return [lo - pad, hi + pad];
}

/// One y range for several charts (small multiples), from all their values, padded 8 %: panels
/// that share it compare at a glance.
export function sharedRange(arrays) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const a of arrays) for (const v of a || []) if (v != null) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (!Number.isFinite(lo)) return undefined;
  const pad = 0.08 * (hi - lo || 1);
  return [lo - pad, hi + pad];
}
