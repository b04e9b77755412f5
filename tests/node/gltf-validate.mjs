// Validate a .glb/.gltf file with the Khronos glTF validator (npm `gltf-validator`).
// Usage: node tests/node/gltf-validate.mjs FILE.glb
// Prints a JSON summary of the report (issue counts, errors and warnings in full, infos by
// code) and exits 1 when the validator reports errors, 2 on a usage or I/O problem.
import { readFile } from 'node:fs/promises';
import { basename } from 'node:path';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const file = process.argv[2];
if (!file) {
  console.error('usage: node gltf-validate.mjs FILE.glb');
  process.exit(2);
}

let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error(`gltf-validator is not installed next to this script: ${e.message}`);
  process.exit(2);
}

let data;
try {
  data = await readFile(file);
} catch (e) {
  console.error(`cannot read ${file}: ${e.message}`);
  process.exit(2);
}

const report = await validator.validateBytes(new Uint8Array(data), {
  uri: basename(file),
  maxIssues: 0, // no limit
  format: file.endsWith('.gltf') ? 'gltf' : 'glb',
});
const issues = report.issues;
const bySeverity = (s) => issues.messages.filter((m) => m.severity === s);
const countCodes = (list) => list.reduce((acc, m) => ((acc[m.code] = (acc[m.code] || 0) + 1), acc), {});
const summary = {
  file,
  validatorVersion: report.validatorVersion,
  numErrors: issues.numErrors,
  numWarnings: issues.numWarnings,
  numInfos: issues.numInfos,
  numHints: issues.numHints,
  errors: bySeverity(0).slice(0, 50),
  warnings: bySeverity(1).slice(0, 50),
  infoCodes: countCodes(bySeverity(2)),
  hintCodes: countCodes(bySeverity(3)),
  info: report.info,
};
console.log(JSON.stringify(summary, null, 2));
process.exit(issues.numErrors > 0 ? 1 : 0);
