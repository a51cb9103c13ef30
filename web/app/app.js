// The page's entry point: take a token from the address, load every view, then route.
import { captureToken } from './api.js';
import './views.js';
import { start } from './router.js';
import { clearConnectionToasts } from './ui.js';

captureToken();
window.addEventListener('legtune:service-answered', clearConnectionToasts);
start();
document.documentElement.dataset.ready = 'true';
