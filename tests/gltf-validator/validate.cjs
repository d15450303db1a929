// Runs the Khronos glTF-Validator on each file given and prints its issues. Exits 0 when
// every file has no error and no warning, 1 when one has any (or cannot be read), and 77
// (the test is skipped) when the validator is not installed: `./run test` installs it
// with `npm ci` in this folder.
'use strict';
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('gltf-validator is not installed (run `npm ci` in ' + __dirname + ', as ./run test does)');
  process.exit(77);
}

async function check(file) {
  let bytes;
  try {
    bytes = fs.readFileSync(file);
  } catch (e) {
    console.error(file + ': cannot read: ' + e.message);
    return false;
  }
  const report = await validator.validateBytes(new Uint8Array(bytes), {
    uri: path.basename(file),
    maxIssues: 200,
    externalResourceFunction: (uri) => Promise.reject(new Error('external resources are not expected: ' + uri)),
  });
  const i = report.issues;
  console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints` +
              ` (glTF-Validator ${report.validatorVersion})`);
  for (const m of i.messages) {
    const level = ['error', 'warning', 'info', 'hint'][m.severity] || String(m.severity);
    console.log(`  ${level} ${m.code} at ${m.pointer || m.offset || '/'}: ${m.message}`);
  }
  return i.numErrors === 0 && i.numWarnings === 0;
}

(async () => {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error('usage: node validate.cjs FILE.glb|FILE.gltf...');
    process.exit(2);
  }
  let ok = true;
  for (const f of files) ok = (await check(f)) && ok;
  process.exit(ok ? 0 : 1);
})().catch((e) => {
  console.error('glTF-Validator failed: ' + (e && e.message ? e.message : e));
  process.exit(1);
});
