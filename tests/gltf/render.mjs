// Renders an annotated glTF to PNG in headless Chromium (Debian's package) with three.js:
//   node tests/gltf/render.mjs FILE.glb OUT.png [width height]
// FILE is served from its folder on a loopback port, with this folder's node_modules.
import { chromium } from 'playwright-core';
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { basename, dirname, extname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const [file, out, w = '1200', h = '900'] = process.argv.slice(2);
if (!file || !out) {
  console.error('usage: node render.mjs FILE.glb OUT.png [width height]');
  process.exit(2);
}
const here = dirname(fileURLToPath(import.meta.url));
const model = resolve(file);
const types = { '.html': 'text/html', '.js': 'text/javascript', '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream', '.png': 'image/png' };
const server = createServer(async (req, res) => {
  const url = decodeURIComponent(new URL(req.url, 'http://x').pathname);
  const path = url.startsWith('/model/') ? join(dirname(model), url.slice(7)) : join(here, url);
  let body;
  try {
    body = await readFile(path);
  } catch {
    res.writeHead(404).end();
    return;
  }
  res.writeHead(200, { 'content-type': types[extname(path)] ?? 'application/octet-stream' });
  res.end(body);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const port = server.address().port;
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--no-first-run', '--disable-quic'],
});
try {
  const page = await browser.newPage({ viewport: { width: Number(w), height: Number(h) } });
  await page.goto(`http://127.0.0.1:${port}/render.html?file=/model/${encodeURIComponent(basename(model))}&w=${w}&h=${h}`);
  await page.waitForFunction(() => window.rendered || window.renderError, null, { timeout: 60000 });
  const error = await page.evaluate(() => window.renderError);
  if (error) throw new Error(`three.js could not load ${file}: ${error}`);
  await page.locator('canvas').screenshot({ path: out });
  console.log(`rendered ${file} to ${out}`);
} finally {
  await browser.close();
  server.close();
}
