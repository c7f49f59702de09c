// The page side of `npm run dev` (script/dev.js injects it into index.html):
// listens to the dev server's build events; reloads the page when a newer
// build succeeded (the URL fragment brings the view back), shows a compile
// error as an overlay while the last good build keeps running.
(() => {
  'use strict';
  const loaded = window.__DEV_BUILD__; // the build this page was served with
  let box = null;
  function overlay(text) {
    if (!box) {
      box = document.createElement('div');
      box.id = 'dev-overlay';
      box.setAttribute('role', 'alert');
      Object.assign(box.style, {
        position: 'fixed', left: '0', right: '0', top: '0', maxHeight: '60vh', overflow: 'auto',
        zIndex: '2147483647', margin: '0', padding: '12px 16px', background: 'rgba(90, 10, 16, 0.94)',
        color: '#fff', font: '13px/1.45 ui-monospace, Menlo, Consolas, monospace', whiteSpace: 'pre-wrap',
        boxShadow: '0 2px 12px rgba(0, 0, 0, 0.5)',
      });
      document.body.append(box);
    }
    box.textContent = 'Compile error (npm run dev). The page keeps running the last good build.\n\n' + text;
    box.hidden = false;
  }
  function hide() { if (box) box.hidden = true; }
  const events = new EventSource('/__dev/events');
  events.addEventListener('status', (e) => {
    const s = JSON.parse(e.data);
    if (s.ok === false) overlay(s.error);
    else if (s.ok && s.id !== loaded) location.reload();
    else hide();
  });
})();
