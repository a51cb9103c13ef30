// Colour-vision deficiency simulation and colour difference, for the browser tests that check the
// plots can be read without telling colours apart. Written from the published methods, not from
// the page's code:
//   - simulation: Machado, Oliveira & Fernandes (2009), "A Physiologically-based Model for
//     Simulation of Color Vision Deficiency", IEEE TVCG 15(6):1291-1298; the severity-1.0 matrices
//     of its table (protanopia, deuteranopia, tritanopia), applied to linear sRGB;
//   - difference: CIEDE2000 (CIE 142-2001), as written out by Sharma, Wu & Dalal (2005), "The
//     CIEDE2000 color-difference formula: implementation notes, supplementary test data, and
//     mathematical observations", Color Res. Appl. 30(1):21-30.
export const MACHADO_2009 = {
  protanopia: [
    [0.152286, 1.052583, -0.204868],
    [0.114503, 0.786281, 0.099216],
    [-0.003882, -0.048116, 1.051998],
  ],
  deuteranopia: [
    [0.367322, 0.860646, -0.227968],
    [0.280085, 0.672501, 0.047413],
    [-0.01182, 0.04294, 0.968881],
  ],
  tritanopia: [
    [1.255528, -0.076749, -0.178779],
    [-0.078411, 0.930809, 0.147602],
    [0.004733, 0.691367, 0.3039],
  ],
};

const toLinear = (c) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
const toGamma = (c) => (c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055);
const clamp01 = (v) => Math.min(1, Math.max(0, v));

/// '#rrggbb', '#rgb' or 'rgb(r, g, b)' → [r, g, b] in 0..1 (gamma-encoded sRGB).
export function parseColour(text) {
  const s = String(text).trim().toLowerCase();
  let m = /^#([0-9a-f]{6})$/.exec(s);
  if (m) return [0, 2, 4].map((i) => parseInt(m[1].slice(i, i + 2), 16) / 255);
  m = /^#([0-9a-f]{3})$/.exec(s);
  if (m) return [...m[1]].map((d) => parseInt(d + d, 16) / 255);
  m = /^rgba?\(\s*([\d.]+)[\s,]+([\d.]+)[\s,]+([\d.]+)/.exec(s);
  if (m) return m.slice(1, 4).map((v) => Number(v) / 255);
  throw new Error(`not a colour: ${text}`);
}

/// The colour as seen with `deficiency` (a key of MACHADO_2009), gamma-encoded sRGB 0..1.
export function simulate(rgb, deficiency) {
  const lin = rgb.map(toLinear);
  return MACHADO_2009[deficiency].map((row) => toGamma(clamp01(row[0] * lin[0] + row[1] * lin[1] + row[2] * lin[2])));
}

/// sRGB (0..1) → CIELAB, D65 white.
export function lab(rgb) {
  const [r, g, b] = rgb.map(toLinear);
  const xyz = [
    (0.4124564 * r + 0.3575761 * g + 0.1804375 * b) / 0.95047,
    0.2126729 * r + 0.7151522 * g + 0.072175 * b,
    (0.0193339 * r + 0.119192 * g + 0.9503041 * b) / 1.08883,
  ];
  const f = (t) => (t > 216 / 24389 ? Math.cbrt(t) : (24389 / 27 * t + 16) / 116);
  const [fx, fy, fz] = xyz.map(f);
  return [116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)];
}

const rad = (d) => (d * Math.PI) / 180;
const deg = (r) => (r * 180) / Math.PI;

/// CIEDE2000 ΔE between two CIELAB colours (kL = kC = kH = 1).
export function deltaE2000([L1, a1, b1], [L2, a2, b2]) {
  const Cbar = (Math.hypot(a1, b1) + Math.hypot(a2, b2)) / 2;
  const G = 0.5 * (1 - Math.sqrt(Cbar ** 7 / (Cbar ** 7 + 25 ** 7)));
  const [ap1, ap2] = [(1 + G) * a1, (1 + G) * a2];
  const [C1, C2] = [Math.hypot(ap1, b1), Math.hypot(ap2, b2)];
  const hue = (b, ap) => (b === 0 && ap === 0 ? 0 : (deg(Math.atan2(b, ap)) + 360) % 360);
  const [h1, h2] = [hue(b1, ap1), hue(b2, ap2)];
  const dL = L2 - L1;
  const dC = C2 - C1;
  let dh = C1 * C2 === 0 ? 0 : h2 - h1;
  if (dh > 180) dh -= 360;
  else if (dh < -180) dh += 360;
  const dH = 2 * Math.sqrt(C1 * C2) * Math.sin(rad(dh / 2));
  const Lbar = (L1 + L2) / 2;
  const Cpbar = (C1 + C2) / 2;
  const hbar = meanHue(h1, h2, C1 * C2);
  const T = 1 - 0.17 * Math.cos(rad(hbar - 30)) + 0.24 * Math.cos(rad(2 * hbar))
    + 0.32 * Math.cos(rad(3 * hbar + 6)) - 0.2 * Math.cos(rad(4 * hbar - 63));
  const SL = 1 + (0.015 * (Lbar - 50) ** 2) / Math.sqrt(20 + (Lbar - 50) ** 2);
  const SC = 1 + 0.045 * Cpbar;
  const SH = 1 + 0.015 * Cpbar * T;
  const RT = -2 * Math.sqrt(Cpbar ** 7 / (Cpbar ** 7 + 25 ** 7)) * Math.sin(rad(60 * Math.exp(-(((hbar - 275) / 25) ** 2))));
  return Math.sqrt((dL / SL) ** 2 + (dC / SC) ** 2 + (dH / SH) ** 2 + RT * (dC / SC) * (dH / SH));
}

function meanHue(h1, h2, product) {
  if (product === 0) return h1 + h2;
  if (Math.abs(h1 - h2) <= 180) return (h1 + h2) / 2;
  return h1 + h2 < 360 ? (h1 + h2 + 360) / 2 : (h1 + h2 - 360) / 2;
}

/// ΔE2000 between two CSS colours as seen with `deficiency` (or with normal vision: null).
export function seenDifference(c1, c2, deficiency) {
  const see = (c) => (deficiency ? simulate(parseColour(c), deficiency) : parseColour(c));
  return deltaE2000(lab(see(c1)), lab(see(c2)));
}
