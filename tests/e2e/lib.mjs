// Shared helpers of the browser tests: start `legtune serve` on a free loopback port with a
// temporary database and export directory, wait until its baseline model is fitted, and launch
// Debian's chromium (headless) through playwright-core. Never downloads a browser.
//
//   const server = await startServer();            // {url, api(method, path, body), stop()}
//   const browser = await launchBrowser();
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, dirname } from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

export const SOURCE_DIR = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const require = createRequire(join(SOURCE_DIR, 'web', 'package.json'));

/// Exit code ctest treats as "skipped" (SKIP_RETURN_CODE): the test cannot run here.
export const SKIP = 77;

export const CHROMIUM = process.env.LEGTUNE_CHROMIUM || '/usr/bin/chromium';

/// The legtune binary: argv --legtune PATH, else $LEGTUNE_CLI, else build/test/legtune.
export function legtunePath() {
  const i = process.argv.indexOf('--legtune');
  if (i > 0) return process.argv[i + 1];
  return process.env.LEGTUNE_CLI || join(SOURCE_DIR, 'build', 'test', 'legtune');
}

export function requirements() {
  const missing = [];
  if (!existsSync(CHROMIUM)) missing.push(`${CHROMIUM} (apt-get install chromium)`);
  try {
    require.resolve('playwright-core');
  } catch {
    missing.push('playwright-core (cd web && npm ci)');
  }
  if (!process.env.LEGTUNE_E2E_URL && !existsSync(legtunePath())) missing.push(`the legtune binary at ${legtunePath()}`);
  return missing;
}

/// Skips (exit 77) with a message when chromium, playwright-core or legtune is missing.
export function skipUnlessRunnable() {
  const missing = requirements();
  if (missing.length) {
    console.log(`skipped: missing ${missing.join(', ')}`);
    process.exit(SKIP);
  }
}

export async function launchBrowser() {
  const { chromium } = require('playwright-core');
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    // The test machines run as root in containers, where chromium's sandbox cannot start.
    args: ['--no-sandbox', '--disable-dev-shm-usage', '--disable-gpu', '--no-first-run'],
  });
}

/// Starts `legtune serve --port 0` (the kernel picks a free port) on 127.0.0.1 with a fresh
/// database and export directory; resolves once it prints its address and reports `ready`.
export async function startServer({ extraArgs = [], readyTimeoutMs = 120000 } = {}) {
  if (process.env.LEGTUNE_E2E_URL) return attach(process.env.LEGTUNE_E2E_URL);
  const dir = mkdtempSync(join(tmpdir(), 'legtune-e2e-'));
  const db = join(dir, 'clinic.db');
  const exportDir = join(dir, 'exports');
  const child = spawn(legtunePath(), ['serve', '--host', '127.0.0.1', '--port', '0', '--db', db, '--export-dir', exportDir, ...extraArgs], {
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let output = '';
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`legtune serve printed no address within 30 s:\n${output}`)), 30000);
    const onData = (chunk) => {
      output += chunk;
      const m = /open (http:\/\/[^\s#]+)/.exec(output);
      if (m) {
        clearTimeout(timer);
        resolve(m[1].replace(/\/$/, ''));
      }
    };
    child.stdout.on('data', onData);
    child.stderr.on('data', onData);
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`legtune serve exited (${code}) before listening:\n${output}`));
    });
  });
  const api = async (method, path, body) => {
    // As the service's own page would: its Origin (required on a change of state), JSON bodies.
    const r = await fetch(url + path, {
      method,
      headers: body === undefined ? { Origin: url } : { Origin: url, 'Content-Type': 'application/json' },
      body: body === undefined ? undefined : JSON.stringify(body),
    });
    const text = await r.text();
    return { status: r.status, body: text ? JSON.parse(text) : null };
  };
  const t0 = Date.now();
  for (;;) {
    const { body } = await api('GET', '/api/status');
    if (body.state === 'ready') break;
    if (body.state === 'failed') throw new Error(`baseline fit failed: ${body.message}`);
    if (Date.now() - t0 > readyTimeoutMs) throw new Error('the baseline was not ready in time');
    await new Promise((r) => setTimeout(r, 100));
  }
  return {
    url,
    dir,
    db,
    exportDir,
    api,
    output: () => output,
    async stop() {
      if (child.exitCode === null) {
        child.kill('SIGTERM');
        await new Promise((r) => {
          const t = setTimeout(() => (child.kill('SIGKILL'), r()), 5000);
          child.on('exit', () => (clearTimeout(t), r()));
        });
      }
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

/// Opens a page that fails the test on any script error and records every request that leaves
/// the server's origin (a clinic may be offline: the page must need nothing else).
export async function openPage(browser, server, { width = 1366, height = 768 } = {}) {
  const page = await browser.newPage({ viewport: { width, height } });
  page.errors = [];
  page.foreign = [];
  page.on('pageerror', (e) => page.errors.push(e.message));
  page.on('console', (m) => m.type() === 'error' && !/status of (409|404)/.test(m.text()) && page.errors.push(m.text()));
  page.on('request', (r) => !r.url().startsWith(server.url) && !r.url().startsWith('data:') && page.foreign.push(r.url()));
  return page;
}

/// A server someone else started (LEGTUNE_E2E_URL=http://127.0.0.1:PORT), for working on the page.
function attach(url) {
  const api = async (method, path, body) => {
    const r = await fetch(url + path, { method, headers: body === undefined ? { Origin: url } : { Origin: url, 'Content-Type': 'application/json' }, body: body === undefined ? undefined : JSON.stringify(body) });
    const text = await r.text();
    return { status: r.status, body: text ? JSON.parse(text) : null };
  };
  return { url, api, output: () => '', stop: async () => {} };
}
