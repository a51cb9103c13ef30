// In-app help: the clinician's guide (docs/clinician-guide.md, served by the binary at
// /help/clinician-guide.md), rendered with marked. Links inside the guide to screenshots resolve
// against /help/.
import { registerView } from '../router.js';
import { h, fill, loadScript } from '../ui.js';

const GUIDE_URL = '/help/clinician-guide.md';

/// marked (/vendor/marked.umd.js, a classic script defining window.marked) is loaded on first
/// use, so that the tuning screen does not wait for it.
const loadMarked = () => loadScript('/vendor/marked.umd.js', 'marked', 'marked');

/// The guide as nodes: marked's HTML made inert (no scripts, frames or inline handlers: the
/// guide is our own file, but all the same), its images under /help/, every heading with an id.
async function readGuide() {
  const [marked, response] = await Promise.all([loadMarked(), fetch(GUIDE_URL)]);
  if (!response.ok) throw new Error(`the guide is not available (HTTP ${response.status})`);
  const html = marked.parse(await response.text(), { async: false, gfm: true });
  const doc = new DOMParser().parseFromString(html, 'text/html');
  doc.querySelectorAll('script, iframe, object, embed').forEach((n) => n.remove());
  doc.querySelectorAll('*').forEach((n) => {
    for (const a of [...n.attributes]) if (a.name.startsWith('on')) n.removeAttribute(a.name);
  });
  doc.querySelectorAll('img[src]').forEach((img) => {
    const src = img.getAttribute('src');
    if (!/^([a-z]+:|\/)/i.test(src)) img.setAttribute('src', new URL(src, new URL(GUIDE_URL, location.href)).pathname);
    img.loading = 'lazy';
  });
  doc.querySelectorAll('h1, h2, h3').forEach((n) => {
    if (!n.id) n.id = n.textContent.toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-|-$/g, '');
  });
  return [...doc.body.childNodes];
}

/// The help screen from its state: loading, the guide (scrolled to `anchor`, a heading id), or
/// why it could not be shown.
function render(state) {
  if (state.error) fill(state.root, h('p', { class: 'notice bad' }, `Help could not be shown: ${state.error.message}`));
  else if (!state.guide) fill(state.root, h('p', { class: 'muted' }, 'Loading the guide…'));
  else {
    fill(state.root, state.guide);
    if (state.anchor) state.root.querySelector(`#${CSS.escape(state.anchor)}`)?.scrollIntoView();
  }
}

async function load(state) {
  render(state);
  try {
    state.guide = await readGuide();
  } catch (error) {
    state.error = error;
  }
  render(state);
}

registerView({
  path: '/help',
  title: 'Clinician’s guide',
  nav: { label: 'Help', href: '#/help', order: 90 },
  mount(section, params, query) {
    const article = h('article', { class: 'prose', 'aria-label': 'Clinician’s guide' });
    section.append(article);
    load({ root: article, anchor: query.get('section'), guide: null, error: null });
  },
});
