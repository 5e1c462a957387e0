// Renders an annotated glTF to PNG in headless Chromium (Debian's package) with three.js:
//   node tests/gltf/render.mjs FILE.glb OUT.png [width height]
import { openViewer } from './browser.mjs';

const [file, out, w = '1200', h = '900'] = process.argv.slice(2);
if (!file || !out) {
  console.error('usage: node render.mjs FILE.glb OUT.png [width height]');
  process.exit(2);
}
const viewer = await openViewer();
try {
  await viewer.render(file, { out, width: Number(w), height: Number(h) });
  console.log(`rendered ${file} to ${out}`);
} finally {
  await viewer.close();
}
