// Runs the Khronos glTF-Validator on every .glb/.gltf given (files or folders) and fails
// unless each reports zero errors and zero warnings. Usage: node validate.mjs PATH...
import { validateBytes } from 'gltf-validator';
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { dirname, extname, join, resolve } from 'node:path';

const files = [];
const walk = (p) => {
  if (statSync(p).isDirectory()) {
    for (const e of readdirSync(p).sort()) walk(join(p, e));
  } else if (['.glb', '.gltf'].includes(extname(p).toLowerCase())) {
    files.push(p);
  }
};
process.argv.slice(2).forEach(walk);
if (files.length === 0) {
  console.error('gltf-validator: no .glb or .gltf files found in', process.argv.slice(2).join(' '));
  process.exit(1);
}

let bad = 0;
for (const file of files) {
  const report = await validateBytes(new Uint8Array(readFileSync(file)), {
    uri: file,
    maxIssues: 0,
    externalResourceFunction: (uri) =>
      Promise.resolve(new Uint8Array(readFileSync(resolve(dirname(file), decodeURIComponent(uri))))),
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  const ok = numErrors === 0 && numWarnings === 0;
  if (!ok) bad += 1;
  console.log(
    `${ok ? 'ok  ' : 'FAIL'} ${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`,
  );
  for (const m of messages.filter((m) => m.severity <= (ok ? 2 : 1))) {
    const level = ['error', 'warning', 'info', 'hint'][m.severity];
    console.log(`     ${level} ${m.code} at ${m.pointer ?? m.offset ?? '-'}: ${m.message}`);
  }
}
console.log(`gltf-validator: ${files.length - bad} of ${files.length} files valid (no errors, no warnings)`);
process.exit(bad === 0 ? 0 : 1);
