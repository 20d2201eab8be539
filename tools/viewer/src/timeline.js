// Plan clock and its controls: play/pause, time slider, speed, step markers, #t= / #step= fragments.
export function parseFragment(hash) {
  const out = {};
  for (const part of hash.replace(/^#/, '').split('&')) {
    const [k, v] = part.split('=');
    if (k && v !== undefined && isFinite(Number(v))) out[k] = Number(v);
  }
  return out;
}

// markers: [{t, label}] (step starts); onTime(t) draws the scene at plan time t.
export class Timeline {
  constructor(root, duration, markers, onTime) {
    this.duration = Math.max(duration, 0);
    this.markers = markers;
    this.onTime = onTime;
    this.t = 0;
    this.playing = false;
    this.speed = 1;
    this.last = null;
    this.markerName = 'step'; // what the clock calls a marker
    this.onStep = null; // called with the current marker's number (1-based; 0 before the first)
    root.innerHTML = `
      <div class="controls">
        <button id="play" title="play / pause (space)">play</button>
        <input id="slider" type="range" min="0" max="${this.duration}" step="any" value="0">
        <span id="clock"></span>
        <select id="speed" title="playback speed">
          ${[0.25, 0.5, 1, 2, 4, 8, 16].map((s) => `<option value="${s}"${s === 1 ? ' selected' : ''}>${s}x</option>`).join('')}
        </select>
        <button id="reset" title="frame the scene (r)">reset view</button>
      </div>
      <div id="marks" class="marks"></div>`;
    this.button = root.querySelector('#play');
    this.slider = root.querySelector('#slider');
    this.clock = root.querySelector('#clock');
    const marks = root.querySelector('#marks');
    const els = markers.map((m) => {
      const el = document.createElement('div');
      el.className = 'mark';
      el.style.left = `${this.duration > 0 ? (100 * m.t) / this.duration : 0}%`;
      el.title = m.label;
      el.textContent = markers.length > 8 ? `${markers.indexOf(m) + 1}` : m.label; // many: numbers, full text on hover
      el.onclick = () => this.seek(m.t, true);
      marks.appendChild(el);
      return el;
    });
    // Stack labels in rows so neighbours do not overlap (first row where the label fits).
    const rows = [];
    for (const el of els) {
      const left = el.offsetLeft, right = left + el.offsetWidth + 6;
      let r = rows.findIndex((end) => end <= left);
      if (r < 0) r = rows.length < 4 ? rows.length : rows.indexOf(Math.min(...rows));
      rows[r] = right;
      el.style.top = `${r * 15}px`;
    }
    marks.style.height = `${Math.max(rows.length, 1) * 15 + 4}px`;
    this.button.onclick = () => this.toggle();
    this.slider.oninput = () => this.seek(Number(this.slider.value), true);
    root.querySelector('#speed').onchange = (e) => (this.speed = Number(e.target.value));
    window.addEventListener('keydown', (e) => {
      if (e.code === 'Space' && e.target.tagName !== 'SELECT') { e.preventDefault(); this.toggle(); }
    });
    window.addEventListener('hashchange', () => this.applyFragment());
  }

  // #t=SECONDS (clamped to the plan) or #step=K (1-based): paused there; &speed=X sets the
  // speed, &play=1 starts playing. Returns true if a time was given.
  applyFragment() {
    const f = parseFragment(location.hash);
    if (f.speed > 0) {
      this.speed = f.speed;
      const menu = document.getElementById('speed');
      if (![...menu.options].some((o) => Number(o.value) === f.speed)) menu.add(new Option(`${f.speed}x`, f.speed));
      menu.value = String(f.speed);
    }
    let t = null;
    if (f.t !== undefined) t = f.t;
    else if (f.step !== undefined && this.markers.length) {
      t = this.markers[Math.min(Math.max(Math.round(f.step), 1), this.markers.length) - 1].t;
    }
    if (t !== null) this.seek(t, true);
    if (f.play) { if (t === null) this.seek(0, true); this.toggle(); }
    return t !== null || Boolean(f.play);
  }

  toggle() {
    if (!this.playing && this.t >= this.duration) this.t = 0;
    this.playing = !this.playing;
    this.last = null;
    this.button.textContent = this.playing ? 'pause' : 'play';
  }

  seek(t, pause) {
    if (pause && this.playing) this.toggle();
    this.t = Math.min(Math.max(t, 0), this.duration);
    this.slider.value = this.t;
    this.onTime(this.t);
    this.showClock();
  }

  // The clock text; the shown time also goes to body[data-time] for scripts and tests.
  showClock() {
    document.body.dataset.time = String(this.t);
    const k = this.markers.filter((m) => m.t <= this.t + 1e-9).length;
    if (this.onStep && k !== this.step) this.onStep(k);
    this.step = k;
    this.clock.textContent = `${this.t.toFixed(2)} / ${this.duration.toFixed(2)} s` + (k ? `  ${this.markerName} ${k}` : '');
  }

  // Called every animation frame with a wall-clock time in ms.
  tick(now) {
    if (!this.playing) return;
    if (this.last !== null) {
      this.t += ((now - this.last) / 1000) * this.speed;
      if (this.t >= this.duration) { this.t = this.duration; this.toggle(); }
      this.slider.value = this.t;
      this.onTime(this.t);
      this.showClock();
    }
    this.last = now;
  }
}
