// A live plot of the total contact force F_c (N, eq. 3: F = f / cos theta) of each contact
// link over the last `windowS` seconds of glove time (the samples' source stamps), drawn on a
// 2D canvas. A link that is listed in a ContactForces sample has its force; a link seen in the
// window but missing from a sample has no contact then, F = 0.

// Redraws per second at most: the plot spans 10 s, a finer cadence shows nothing more.
const MAX_REDRAWS_PER_S = 10;

const PALETTE = ['#d62728', '#1f77b4', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2',
  '#17becf', '#7f7f7f', '#bcbd22'];

// A "nice" axis step for a span (1, 2 or 5 times a power of ten).
function niceStep(span, ticks) {
  const raw = span / Math.max(1, ticks);
  const power = 10 ** Math.floor(Math.log10(raw));
  for (const m of [1, 2, 5, 10]) if (m * power >= raw) return m * power;
  return 10 * power;
}

export class ForcePlot {
  constructor(canvas, { windowS = 10 } = {}) {
    this.canvas_ = canvas;
    this.windowS_ = windowS;
    this.samples_ = [];          // { tS, forces: Map link -> F_n }, in time order
    this.colors_ = new Map();    // link -> colour, fixed once seen
    this.dirty_ = true;
    this.lastDrawMs_ = -Infinity;
  }

  clear() {
    this.samples_ = [];
    this.dirty_ = true;
  }

  colorOf(link) {
    let color = this.colors_.get(link);
    if (!color) {
      color = PALETTE[this.colors_.size % PALETTE.length];
      this.colors_.set(link, color);
    }
    return color;
  }

  // tS: source time of the sample (s); forces: foxglove payload of /vdr/contact_forces.
  add(tS, forces) {
    const last = this.samples_[this.samples_.length - 1];
    // Time going back means a new run of the glove: start a new plot.
    if (last && tS < last.tS) this.samples_ = [];
    const byLink = new Map();
    for (const f of forces ?? []) {
      if (typeof f?.link !== 'string' || !Number.isFinite(f.total_force_n)) continue;
      byLink.set(f.link, (byLink.get(f.link) ?? 0) + f.total_force_n);
    }
    this.samples_.push({ tS, forces: byLink });
    const oldest = tS - this.windowS_;
    let drop = 0;
    while (drop < this.samples_.length - 1 && this.samples_[drop + 1].tS <= oldest) ++drop;
    if (drop > 0) this.samples_.splice(0, drop);
    this.dirty_ = true;
  }

  // Links with a force in the window, and their newest value (N).
  current() {
    const links = new Map();
    for (const s of this.samples_) for (const link of s.forces.keys()) links.set(link, 0);
    const last = this.samples_[this.samples_.length - 1];
    if (last) for (const [link, f] of last.forces) links.set(link, f);
    return links;
  }

  draw() {
    if (!this.dirty_) return;
    const now = performance.now();
    if (now - this.lastDrawMs_ < 1000 / MAX_REDRAWS_PER_S - 1) return;
    this.lastDrawMs_ = now;
    this.dirty_ = false;
    const canvas = this.canvas_;
    const ratio = window.devicePixelRatio || 1;
    const width = Math.max(1, canvas.clientWidth);
    const height = Math.max(1, canvas.clientHeight);
    if (canvas.width !== Math.round(width * ratio) || canvas.height !== Math.round(height * ratio)) {
      canvas.width = Math.round(width * ratio);
      canvas.height = Math.round(height * ratio);
    }
    const g = canvas.getContext('2d');
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.clearRect(0, 0, width, height);
    g.font = '11px system-ui, sans-serif';

    const left = 38, right = 8, top = 8, bottom = 20;
    const plotW = Math.max(1, width - left - right);
    const plotH = Math.max(1, height - top - bottom);
    const links = this.current();
    const last = this.samples_[this.samples_.length - 1];
    const tEnd = last ? last.tS : 0;
    let maxF = 1;
    for (const s of this.samples_) for (const f of s.forces.values()) maxF = Math.max(maxF, f);
    const yStep = niceStep(maxF, 4);
    const yMax = Math.ceil(maxF / yStep) * yStep;
    const x = (t) => left + plotW * (1 - (tEnd - t) / this.windowS_);
    const y = (f) => top + plotH * (1 - f / yMax);

    g.strokeStyle = '#d8dde3';
    g.fillStyle = '#5a6470';
    g.lineWidth = 1;
    g.textAlign = 'right';
    g.textBaseline = 'middle';
    for (let f = 0; f <= yMax + 1e-9; f += yStep) {
      g.beginPath();
      g.moveTo(left, y(f));
      g.lineTo(left + plotW, y(f));
      g.stroke();
      g.fillText(`${+f.toFixed(3)}`, left - 4, y(f));
    }
    g.textAlign = 'center';
    g.textBaseline = 'top';
    for (let s = 0; s <= this.windowS_; s += 2) {
      const px = left + plotW * (1 - s / this.windowS_);
      g.beginPath();
      g.moveTo(px, top);
      g.lineTo(px, top + plotH);
      g.stroke();
      g.textAlign = s === 0 ? 'right' : s === this.windowS_ ? 'left' : 'center';
      g.fillText(s === 0 ? 'now' : `-${s} s`, s === this.windowS_ ? px - 4 : px, top + plotH + 4);
    }
    g.save();
    g.translate(10, top + plotH / 2);
    g.rotate(-Math.PI / 2);
    g.textBaseline = 'middle';
    g.fillText('F (N)', 0, 0);
    g.restore();

    g.save();
    g.beginPath();
    g.rect(left, top, plotW, plotH);
    g.clip();
    g.lineWidth = 1.6;
    for (const link of links.keys()) {
      g.strokeStyle = this.colorOf(link);
      g.beginPath();
      let started = false;
      for (const s of this.samples_) {
        const px = x(s.tS);
        const py = y(s.forces.get(link) ?? 0);
        if (started) g.lineTo(px, py);
        else g.moveTo(px, py);
        started = true;
      }
      g.stroke();
    }
    g.restore();

    g.textAlign = 'left';
    g.textBaseline = 'top';
    let row = 0;
    for (const [link, f] of links) {
      const ly = top + 4 + 14 * row++;
      g.fillStyle = this.colorOf(link);
      g.fillRect(left + 8, ly + 3, 10, 3);
      g.fillStyle = '#26313d';
      g.fillText(`${link}  ${f.toFixed(2)} N`, left + 22, ly);
    }
    if (links.size === 0) {
      g.fillStyle = '#8a949e';
      g.textAlign = 'center';
      g.fillText('no contact in the last 10 s', left + plotW / 2, top + plotH / 2 - 6);
    }
  }
}
