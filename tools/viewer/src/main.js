// Entry point: reads the embedded JSON (#gtamp-data), lays out the page, starts the right view.
// The page reports through the DOM: body[data-ready="1"] once drawn, errors in #errors.
import { showManipulation } from './manip.js';
import { showNavigation } from './nav.js';
import css from './style.css';

function reportError(message) {
  const box = document.getElementById('errors');
  if (box) {
    const line = document.createElement('div');
    line.textContent = message;
    box.appendChild(line);
    box.hidden = false;
  }
  document.body.dataset.errors = String(Number(document.body.dataset.errors || 0) + 1);
}
window.addEventListener('error', (e) => reportError(`error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => reportError(`error: ${e.reason}`));
const consoleError = console.error.bind(console);
console.error = (...args) => { reportError(`console.error: ${args.join(' ')}`); consoleError(...args); };

function layout(title) {
  const style = document.createElement('style');
  style.textContent = css;
  document.head.appendChild(style);
  document.body.innerHTML = `
    <div id="app">
      <div id="viewport"></div>
      <aside id="side"><h1></h1><div id="toggles"></div><div id="panels"></div><h2>Steps</h2><ol id="steps"></ol></aside>
      <div id="timeline"></div>
      <div id="errors" hidden></div>
    </div>`;
  document.querySelector('#side h1').textContent = title;
  const ui = {
    viewport: document.getElementById('viewport'),
    timeline: document.getElementById('timeline'),
    // A titled side panel; returns its body element.
    panel(name, html) {
      const sec = document.createElement('section');
      sec.innerHTML = `<h2>${name}</h2>${html}`;
      document.getElementById('panels').appendChild(sec);
      return sec;
    },
    steps(markers, seek, heading) {
      const list = document.getElementById('steps');
      if (heading) list.previousElementSibling.textContent = heading;
      for (const m of markers) {
        const li = document.createElement('li');
        li.textContent = `${m.label.replace(/^step \d+: /, '')}  (${m.t.toFixed(1)} s)`;
        li.onclick = () => seek(m.t);
        list.appendChild(li);
      }
      if (!markers.length) list.previousElementSibling.hidden = true;
      // Returns the function that highlights step k (1-based).
      return (k) => [...list.children].forEach((li, i) => li.classList.toggle('current', i === k - 1));
    },
    toggle(name, show, onChange) {
      if (!show) return;
      const l = document.createElement('label');
      l.innerHTML = `<input type="checkbox" checked> ${name}`;
      l.querySelector('input').onchange = (e) => onChange(e.target.checked);
      document.getElementById('toggles').appendChild(l);
    },
    onReset(fn) {
      document.getElementById('reset').onclick = fn;
      window.addEventListener('keydown', (e) => { if (e.key === 'r' && e.target.tagName !== 'INPUT') fn(); });
    },
  };
  return ui;
}

function start() {
  const data = JSON.parse(document.getElementById('gtamp-data').textContent);
  const ui = layout(data.title || 'gtamp');
  document.title = `gtamp view: ${data.title || ''}`;
  const view = data.kind === 'navigation' ? showNavigation(data, ui) : showManipulation(data, ui);
  const loop = (now) => { view.tick(now); requestAnimationFrame(loop); };
  requestAnimationFrame(loop);
  document.body.dataset.duration = String(view.duration);
  document.body.dataset.loadMs = String(Math.round(performance.now())); // navigation start to drawn
  document.body.dataset.ready = '1';
}

try {
  start();
} catch (e) {
  reportError(`error: ${e && e.stack ? e.stack : e}`);
}
