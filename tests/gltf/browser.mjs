// Headless Chromium (Debian's package) with three.js's GLTFLoader, as a viewer would load a
// file: render.html served on a loopback port with this folder's node_modules, the model
// from its own folder. One browser renders many files.
import { chromium } from 'playwright-core';
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { basename, dirname, extname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const types = { '.html': 'text/html', '.js': 'text/javascript', '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream', '.png': 'image/png' };

export async function openViewer() {
  let modelDir = here;
  const server = createServer(async (req, res) => {
    const url = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    const path = url.startsWith('/model/') ? join(modelDir, url.slice(7)) : join(here, url);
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
  return {
    // renders `file` to the PNG `out` (if given); with `check`, returns what the picture
    // shows of dhx's frames (render.html's inspect)
    async render(file, { out, width = 1200, height = 900, check = false } = {}) {
      const model = resolve(file);
      modelDir = dirname(model);
      const page = await browser.newPage({ viewport: { width, height } });
      try {
        const q = `file=/model/${encodeURIComponent(basename(model))}&w=${width}&h=${height}${check ? '&check=1' : ''}`;
        await page.goto(`http://127.0.0.1:${port}/render.html?${q}`);
        await page.waitForFunction(() => window.rendered || window.renderError, null, { timeout: 60000 });
        const error = await page.evaluate(() => window.renderError);
        if (error) throw new Error(`three.js could not load ${file}: ${error}`);
        if (out) await page.locator('canvas').screenshot({ path: out });
        return check ? await page.evaluate(() => window.check) : null;
      } finally {
        await page.close();
      }
    },
    async close() {
      await browser.close();
      server.close();
    },
  };
}
