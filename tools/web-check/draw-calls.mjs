#!/usr/bin/env node
// Loads one .glb in three.js (GLTFLoader, as a web viewer would) inside
// headless Chromium, renders it once and prints what the browser drew as one
// JSON line on stdout:
//
//   {"file":…,"three":"171","webgl":true,"drawCalls":…,"triangles":…,
//    "meshes":…,"instancedMeshes":…,"instances":…}
//
// drawCalls and triangles are renderer.info.render after one render with
// frustum culling off (the whole model, whatever the camera sees); meshes
// counts the plain THREE.Mesh objects, instancedMeshes the
// THREE.InstancedMesh ones and instances their instances. Without WebGL
// (webgl false, with the reason in "error") the counts of objects are still
// there and drawCalls is null.
//
//   node draw-calls.mjs [--chromium /usr/bin/chromium] model.glb
//
// The page, three.js and the model are served by a small HTTP server on
// 127.0.0.1 (an ephemeral port) that serves nothing else; it stops when the
// check ends. Exit codes: 0 done, 1 the model did not load, 2 usage or I/O.
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const threeRoot = path.join(here, 'node_modules', 'three');

function usage(message) {
  if (message) console.error(`draw-calls.mjs: ${message}`);
  console.error('usage: node draw-calls.mjs [--chromium PATH] model.glb');
  process.exit(2);
}

const args = process.argv.slice(2);
let executablePath = process.env.PROCLOD_CHROMIUM || '/usr/bin/chromium';
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--chromium') {
    if (i + 1 >= args.length) usage('--chromium needs a path');
    executablePath = args[++i];
  } else {
    files.push(args[i]);
  }
}
if (files.length !== 1) usage(files.length ? 'expected one file' : 'no file given');
const model = path.resolve(files[0]);
if (!fs.existsSync(model)) usage(`cannot read ${files[0]}`);
if (!fs.existsSync(executablePath)) usage(`no Chromium at ${executablePath} (apt-get install chromium)`);

const page = `<!doctype html>
<html><head><meta charset="utf-8">
<script type="importmap">
{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}
</script></head>
<body>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

async function check() {
  const gltf = await new GLTFLoader().loadAsync('/model.glb');
  const out = { three: THREE.REVISION, webgl: false, drawCalls: null, triangles: null,
                meshes: 0, instancedMeshes: 0, instances: 0 };
  gltf.scene.traverse((o) => {
    if (o.isInstancedMesh) {
      out.instancedMeshes += 1;
      out.instances += o.count;
    } else if (o.isMesh) {
      out.meshes += 1;
    }
    if (o.isMesh) o.frustumCulled = false;
  });
  try {
    const canvas = document.createElement('canvas');
    canvas.width = canvas.height = 64;
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
    renderer.setSize(64, 64, false);
    const scene = new THREE.Scene();
    scene.add(gltf.scene);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2));
    const box = new THREE.Box3().setFromObject(gltf.scene);
    const centre = box.getCenter(new THREE.Vector3());
    const size = Math.max(box.getSize(new THREE.Vector3()).length(), 1);
    const camera = new THREE.PerspectiveCamera(50, 1, size / 100, size * 10);
    camera.position.copy(centre).add(new THREE.Vector3(0.8, 0.45, 1).normalize().multiplyScalar(size));
    camera.lookAt(centre);
    renderer.render(scene, camera);
    out.webgl = true;
    out.drawCalls = renderer.info.render.calls;
    out.triangles = renderer.info.render.triangles;
    renderer.dispose();
  } catch (e) {
    out.error = String(e && e.message ? e.message : e);
  }
  return out;
}
window.checkDone = check().then((r) => { window.checkResult = r; },
                                (e) => { window.checkResult = { loadError: String(e && e.message ? e.message : e) }; });
</script>
</body></html>`;

const mime = { '.js': 'text/javascript', '.html': 'text/html', '.glb': 'model/gltf-binary' };

// Serves the page, three.js's own files and the model; nothing else.
const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://127.0.0.1');
  let file = null;
  if (url.pathname === '/') {
    res.writeHead(200, { 'content-type': mime['.html'] });
    res.end(page);
    return;
  }
  if (url.pathname === '/model.glb') file = model;
  else if (url.pathname.startsWith('/three/')) {
    const candidate = path.resolve(threeRoot, '.' + decodeURIComponent(url.pathname.slice('/three'.length)));
    if (candidate.startsWith(threeRoot + path.sep)) file = candidate;
  }
  if (!file || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
    res.writeHead(404);
    res.end();
    return;
  }
  res.writeHead(200, { 'content-type': mime[path.extname(file)] || 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});

await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const { port } = server.address();
let browser;
let status = 0;
try {
  browser = await chromium.launch({
    executablePath,
    headless: true,
    // WebGL without a GPU: ANGLE on SwiftShader.
    args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
    timeout: 60000,
  });
  const tab = await browser.newPage();
  const logs = [];
  tab.on('console', (m) => { if (m.type() === 'error') logs.push(m.text()); });
  tab.on('pageerror', (e) => logs.push(String(e)));
  await tab.goto(`http://127.0.0.1:${port}/`);
  await tab.waitForFunction(() => window.checkResult !== undefined, null, { timeout: 120000 });
  const result = await tab.evaluate(() => window.checkResult);
  if (result.loadError) {
    console.error(`draw-calls.mjs: ${files[0]} did not load: ${result.loadError}`);
    for (const l of logs) console.error(l);
    status = 1;
  } else {
    console.log(JSON.stringify({ file: files[0], ...result }));
  }
} catch (e) {
  console.error(`draw-calls.mjs: ${e && e.message ? e.message : e}`);
  status = 2;
} finally {
  if (browser) await browser.close();
  server.close();
}
process.exit(status);
