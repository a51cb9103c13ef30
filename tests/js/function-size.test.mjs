// The page's function-size rule (docs/ARCHITECTURE.md): no function in web/app longer than 120
// lines, from its first line to its closing brace, nested functions counted in their holder too.
// The modules are parsed with acorn (npm), so strings, templates and regular expressions cannot
// fool the count as a brace matcher could be.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parse } from '../../web/node_modules/acorn/dist/acorn.mjs';
import { full } from '../../web/node_modules/acorn-walk/dist/walk.mjs';

const LIMIT = 120;
const app = fileURLToPath(new URL('../../web/app/', import.meta.url));
const FUNCTIONS = new Set(['FunctionDeclaration', 'FunctionExpression', 'ArrowFunctionExpression']);

function modules(dir) {
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) =>
    e.isDirectory() ? modules(join(dir, e.name)) : e.name.endsWith('.js') ? [join(dir, e.name)] : []);
}

/// Every function of `source` as {line, lines}.
function functionsOf(source) {
  const found = [];
  const ast = parse(source, { ecmaVersion: 'latest', sourceType: 'module', locations: true });
  full(ast, (node) => {
    if (FUNCTIONS.has(node.type)) found.push({ line: node.loc.start.line, lines: node.loc.end.line - node.loc.start.line + 1 });
  });
  return found;
}

test('the measure counts a function from its first line to its closing brace', () => {
  const source = 'const s = "}}}";\nexport function f(a) {\n  const t = `${a} }`;\n  return () => /}/.test(t);\n}\n';
  assert.deepEqual(functionsOf(source).map((f) => f.lines).sort(), [1, 4]);
});

test(`no function of the page is longer than ${LIMIT} lines`, () => {
  const all = modules(app).flatMap((file) =>
    functionsOf(readFileSync(file, 'utf8')).map((f) => ({ ...f, file: relative(app, file) })));
  assert.ok(all.length > 100, `${all.length} functions found`);
  const largest = all.reduce((a, b) => (b.lines > a.lines ? b : a));
  console.log(`${all.length} functions; the largest is ${largest.lines} lines (${largest.file}:${largest.line})`);
  const over = all.filter((f) => f.lines > LIMIT).map((f) => `${f.file}:${f.line} (${f.lines} lines)`);
  assert.deepEqual(over, []);
});
