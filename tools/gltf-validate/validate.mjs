#!/usr/bin/env node
// Runs the Khronos glTF-Validator (npm package gltf-validator) on one .glb or
// .gltf file. Prints the report's issue counts as JSON and, with --verbose,
// every message; exits 1 when the report has errors, 2 on a usage or I/O problem.
//
//   node validate.mjs [--verbose] model.glb
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');

function usage(message) {
  if (message) console.error(`validate.mjs: ${message}`);
  console.error('usage: node validate.mjs [--verbose] file.glb|file.gltf');
  process.exit(2);
}

const args = process.argv.slice(2);
const verbose = args.includes('--verbose');
const files = args.filter((a) => a !== '--verbose');
if (files.length !== 1) usage(files.length ? 'expected one file' : 'no file given');

const file = files[0];
let bytes;
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (err) {
  usage(`cannot read ${file}: ${err.message}`);
}

// External buffers and images are resolved beside the asset, as a viewer would.
const loadExternal = (uri) =>
  fs.promises.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)))
    .then((data) => new Uint8Array(data));

try {
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    writeTimestamp: false,
    externalResourceFunction: loadExternal,
  });
  const issues = report.issues;
  console.log(JSON.stringify({
    file,
    numErrors: issues.numErrors,
    numWarnings: issues.numWarnings,
    numInfos: issues.numInfos,
    numHints: issues.numHints,
  }));
  const shown = verbose ? issues.messages : issues.messages.filter((m) => m.severity === 0);
  for (const m of shown) {
    const severity = ['error', 'warning', 'info', 'hint'][m.severity] ?? 'issue';
    console.error(`${severity}: ${m.code} at ${m.pointer ?? '?'}: ${m.message}`);
  }
  process.exit(issues.numErrors > 0 ? 1 : 0);
} catch (err) {
  // A rejected promise: the file is neither glTF JSON nor GLB.
  console.error(`validate.mjs: ${file}: ${err}`);
  process.exit(1);
}
