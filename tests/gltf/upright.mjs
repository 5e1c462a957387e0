// The annotated glTF files in a viewer's default Y-up camera (three.js's GLTFLoader in
// headless Chromium): each must show the robot upright — its base frame below its tool frame
// in the picture — and every DH frame's triad in sight, at least some pixels of its red,
// green or blue arrows within the triad's reach of the frame's origin.
//   node tests/gltf/upright.mjs OUT_DIR FILE.glb...
// Writes OUT_DIR/NAME.png of each, for a person to look at; exits 1 on any failure.
import { basename, join } from 'node:path';
import { openViewer } from './browser.mjs';

const [outDir, ...files] = process.argv.slice(2);
if (!outDir || files.length === 0) {
  console.error('usage: node upright.mjs OUT_DIR FILE.glb...');
  process.exit(2);
}
// a triad in sight: this many pixels of its colours (a 1000-pixel-high picture draws a
// triad arrow some 40 pixels long and 3 wide)
const SEEN = 12;
const viewer = await openViewer();
let failed = 0;
try {
  for (const file of files) {
    const out = join(outDir, basename(file).replace(/\.(glb|gltf)$/, '.png'));
    const check = await viewer.render(file, { out, width: 1000, height: 1000, check: true });
    const problems = [];
    if (check.error) problems.push(check.error);
    else {
      const f = check.frames;
      const base = f[0], tip = f[f.length - 1];
      if (!(base.y > tip.y)) {
        problems.push(`the base frame (${base.name}, ${base.y.toFixed(0)} px from the top) is not below the tool frame (${tip.name}, ${tip.y.toFixed(0)} px)`);
      }
      if (check.filled < 0.01) problems.push(`only ${(100 * check.filled).toFixed(2)}% of the picture is drawn`);
      for (const fr of f) {
        const seen = fr.counts.x + fr.counts.y + fr.counts.z;
        if (seen < SEEN) problems.push(`${fr.name}: its triad is out of sight (${seen} triad pixels within ${fr.reach.toFixed(0)} px)`);
      }
    }
    const verdict = problems.length ? 'FAIL' : 'ok  ';
    const detail = check.frames
      ? `base ${check.frames[0].y.toFixed(0)} px, tool ${check.frames.at(-1).y.toFixed(0)} px from the top; fewest triad pixels ${Math.min(...check.frames.map((fr) => fr.counts.x + fr.counts.y + fr.counts.z))}`
      : '';
    console.log(`${verdict} ${file} -> ${out}: ${detail}`);
    for (const p of problems) console.log(`       ${p}`);
    failed += problems.length > 0;
  }
} finally {
  await viewer.close();
}
console.log(`upright: ${files.length - failed} of ${files.length} files upright with every frame in sight`);
process.exit(failed ? 1 : 0);
