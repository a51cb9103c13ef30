// What each line stands for, on every plot: a colour, a dash pattern and a point marker together,
// so that no line is told apart by colour alone (with the common red-green deficiencies two warm
// colours look alike), and so that one colour means one thing on a screen.
//
// Colours: the Okabe–Ito palette (M. Okabe & K. Ito, "Color Universal Design (CUD): how to make
// figures and presentations that are friendly to colorblind people", 2008,
// https://jfly.uni-koeln.de/color/), read from style.css; blue is the tuned model and nothing
// else. Okabe–Ito has eight colours and the tuning screen needs eight besides grey; its yellow is
// too pale for a line on white, so stand-to-sit takes the darker yellow of Paul Tol's "bright"
// scheme (P. Tol, "Colour Schemes", SRON/EPS/TN/09-002, 2021), also chosen to survive red-green
// deficiencies.
const css = (name) => getComputedStyle(document.documentElement).getPropertyValue(name).trim();

/// The marker shapes plots.js draws; a shape's place in this list also staggers its points along
/// the x axis, so that the markers of different lines do not sit on top of each other.
export const MARKERS = ['triangle-down', 'diamond', 'circle', 'square', 'triangle-up', 'cross'];

// Declines cool, inclines warm, level black; each with its own dash pattern and marker.
const INCLINES = {
  '-10': ['--oi-green', [2, 2], 'triangle-down'],
  '-5': ['--oi-sky', [7, 2, 2, 2], 'diamond'],
  0: ['--oi-black', [], 'circle'],
  5: ['--oi-orange', [8, 3], 'square'],
  10: ['--oi-vermillion', [12, 2, 2, 2, 2, 2], 'triangle-up'],
};
// An incline outside the five trained ones (another data set): still its own dash and marker.
const SPARE = [
  ['--oi-purple', [1, 3], 'cross'],
  ['--oi-purple', [5, 2, 1, 2], 'circle'],
];

const MOTIONS = {
  sit_to_stand: ['--oi-purple', [], 'triangle-up', 'sit-to-stand'],
  stand_to_sit: ['--tol-yellow', [6, 3], 'triangle-down', 'stand-to-sit'],
};

/// The baseline (the untuned, normative controller): grey and dashed everywhere.
export const baselineStyle = (marker) => ({ colour: css('--baseline'), dash: [4, 3], marker, hollow: true, width: 1.25 });
/// The tuned model: blue and solid everywhere.
export const tunedStyle = () => ({ colour: css('--tuned'), dash: [], width: 2 });

/// The style of the tuned line of one incline (degrees); `i` is its place among the inclines shown.
export function inclineStyle(incline, i = 0) {
  const [colour, dash, marker] = INCLINES[String(incline)] ?? SPARE[i % SPARE.length];
  return { colour: css(colour), dash, marker, width: 1.75 };
}

/// The style of the tuned line of a sit-stand motion ('sit_to_stand' | 'stand_to_sit') and its name.
export function motionStyle(activity) {
  const [colour, dash, marker, label] = MOTIONS[activity];
  return { colour: css(colour), dash, marker, width: 1.75, label };
}

const SVG = 'http://www.w3.org/2000/svg';
const svg = (tag, attributes) => {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attributes)) if (v !== undefined && v !== null) node.setAttribute(k, v);
  return node;
};

/// A legend key: the line as drawn (colour, dash, marker) and its name. The style is also on the
/// element's data attributes, for a reader of the page that cannot see the drawing.
export function styleKey(style, label) {
  const icon = svg('svg', { width: 30, height: 10, viewBox: '0 0 30 10', 'aria-hidden': 'true', class: 'style-key-icon' });
  icon.append(svg('line', {
    x1: 0, y1: 5, x2: 30, y2: 5, stroke: style.colour, 'stroke-width': Math.min(style.width ?? 1.75, 2),
    'stroke-dasharray': style.dash?.length ? style.dash.join(' ') : undefined,
  }));
  if (style.marker) icon.append(markerPath(style, 15, 5, 7));
  const key = document.createElement('span');
  key.className = 'legend-key';
  Object.assign(key.dataset, { colour: style.colour, dash: JSON.stringify(style.dash ?? []), marker: style.marker ?? '' });
  key.append(icon, label);
  return key;
}

function markerPath(style, x, y, size) {
  const fill = style.hollow ? '#fff' : style.colour;
  return svg('path', { d: markerD(style.marker, x, y, size), fill, stroke: style.colour, 'stroke-width': 1.2 });
}

/// An SVG path of a marker centred on (x, y), `size` across; plots.js draws the same outline on
/// the canvas with Path2D.
export function markerD(shape, x, y, size) {
  const r = size / 2;
  switch (shape) {
    case 'square': return `M${x - r * 0.85} ${y - r * 0.85}h${1.7 * r}v${1.7 * r}h${-1.7 * r}Z`;
    case 'diamond': return `M${x} ${y - r}L${x + r} ${y}L${x} ${y + r}L${x - r} ${y}Z`;
    case 'triangle-up': return `M${x} ${y - r}L${x + r} ${y + r * 0.8}L${x - r} ${y + r * 0.8}Z`;
    case 'triangle-down': return `M${x} ${y + r}L${x + r} ${y - r * 0.8}L${x - r} ${y - r * 0.8}Z`;
    case 'cross': return `M${x - r} ${y - r}L${x + r} ${y + r}M${x + r} ${y - r}L${x - r} ${y + r}`;
    default: return `M${x + r} ${y}A${r} ${r} 0 1 1 ${x - r} ${y}A${r} ${r} 0 1 1 ${x + r} ${y}Z`;
  }
}
