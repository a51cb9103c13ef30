// The app shell's hash router and nav. A view registers itself once:
//
//   import { registerView } from './router.js';
//   registerView({
//     path: '/patients/:id',            // hash path; ':name' segments become params
//     title: 'Patient',                 // document title while shown
//     nav: { label: 'Patients', href: '#/patients', order: 20 },   // optional nav entry
//     mount(container, params, query) { …; return () => { /* unmount */ }; },
//   });
//
// and is imported from views.js. mount() gets an empty <section> to fill; whatever it returns
// (a function, or an object with unmount()) is called when the route changes. Routes are matched
// in registration order. '#/' goes to the view with the highest `home` (a number; true = 1), at
// `homeHref` or its path. Views may also fill the app bar's right-hand slot (#bar-slot), which is
// emptied on every route change.

const views = [];
let current = null; // { view, unmount }

export function registerView(view) {
  if (!view || typeof view.path !== 'string' || typeof view.mount !== 'function')
    throw new Error('registerView needs {path, mount}');
  views.push({ ...view, pattern: compile(view.path) });
  renderNav();
}

/// Navigates to a hash path ('/tune/3'); the route change mounts the view.
export function go(path) {
  const hash = `#${path}`;
  if (location.hash === hash) route();
  else location.hash = hash;
}

function compile(path) {
  const names = [];
  const source = path
    .split('/')
    .map((part) => {
      if (!part.startsWith(':')) return part.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');
      names.push(part.slice(1));
      return '([^/]+)';
    })
    .join('/');
  return { regex: new RegExp(`^${source}/?$`), names };
}

function parseHash() {
  const raw = location.hash.replace(/^#/, '') || '/';
  const [path, search = ''] = raw.split('?');
  return { path, query: new URLSearchParams(search) };
}

function match(path) {
  for (const view of views) {
    const m = view.pattern.regex.exec(path);
    if (!m) continue;
    const params = {};
    view.pattern.names.forEach((name, i) => (params[name] = decodeURIComponent(m[i + 1])));
    return { view, params };
  }
  return null;
}

function unmountCurrent() {
  if (!current) return;
  const u = current.unmount;
  current = null;
  try {
    if (typeof u === 'function') u();
    else if (u && typeof u.unmount === 'function') u.unmount();
  } catch (error) {
    console.error('unmount failed', error);
  }
}

function route() {
  const { path, query } = parseHash();
  const outlet = document.getElementById('view');
  if (path === '/' || path === '') {
    const rank = (v) => (v.home === true ? 1 : Number(v.home) || 0);
    const home = views.filter(rank).sort((a, b) => rank(b) - rank(a))[0];
    if (home) {
      location.replace(`#${home.homeHref || home.path}`);
      return;
    }
  }
  const found = match(path);
  unmountCurrent();
  outlet.replaceChildren();
  document.getElementById('bar-slot')?.replaceChildren();
  const section = document.createElement('section');
  section.className = 'view';
  outlet.append(section);
  if (!found) {
    section.innerHTML = '<div class="empty"><h1>Not found</h1><p>No page at this address. <a href="#/">Go to the start</a>.</p></div>';
    document.title = 'legtune';
    markNav(path);
    return;
  }
  const { view, params } = found;
  section.dataset.view = view.path;
  document.title = view.title ? `${view.title} · legtune` : 'legtune';
  markNav(path);
  try {
    current = { view, unmount: view.mount(section, params, query) };
  } catch (error) {
    console.error(error);
    section.textContent = `This page failed to open: ${error.message}`;
  }
}

function renderNav() {
  const nav = document.getElementById('nav-links');
  if (!nav) return;
  const entries = views
    .filter((v) => v.nav)
    .map((v) => v.nav)
    .sort((a, b) => (a.order ?? 50) - (b.order ?? 50));
  nav.replaceChildren(
    ...entries.map((entry) => {
      const li = document.createElement('li');
      const a = document.createElement('a');
      a.href = entry.href;
      a.textContent = entry.label;
      if (entry.key) a.accessKey = entry.key;
      li.append(a);
      return li;
    }),
  );
  markNav(parseHash().path);
}

function markNav(path) {
  for (const a of document.querySelectorAll('#nav-links a')) {
    const target = a.getAttribute('href').replace(/^#/, '');
    const top = (p) => p.split('/')[1] || '';
    if (top(target) === top(path)) a.setAttribute('aria-current', 'page');
    else a.removeAttribute('aria-current');
  }
}

export function start() {
  window.addEventListener('hashchange', route);
  renderNav();
  route();
}
