// What the browser tests share: the real `tenon` executable, a temporary folder, the system
// Chromium driven by playwright-core, and colour statistics of screenshots.
'use strict';

const assert = require('node:assert/strict');
const childProcess = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const url = require('node:url');

const {decodePng} = require('./png');

const sourceDir = path.resolve(__dirname, '..', '..');
const tenonExecutable = process.env.TENON_EXECUTABLE || path.join(sourceDir, 'build', 'tenon');
const chromiumPath = process.env.TENON_CHROMIUM || '/usr/bin/chromium';

function loadPlaywright() {
  try {
    return require('playwright-core');
  } catch (error) {
    throw new Error('playwright-core is missing: run `npm ci` in tests/browser (scripts/install-deps.sh does)');
  }
}

function example(name) { return path.join(sourceDir, 'examples', name); }

function makeFolder() { return fs.mkdtempSync(path.join(os.tmpdir(), 'tenon-browser-')); }

// Runs `tenon args...` to its end: {status, stdout, stderr}.
function tenon(args, environment) {
  const run = childProcess.spawnSync(tenonExecutable, args, {
    encoding: 'utf8', env: environment || process.env, maxBuffer: 64 * 1024 * 1024,
  });
  if (run.error) throw run.error;
  return {status: run.status, stdout: run.stdout, stderr: run.stderr};
}

function tenonOk(args) {
  const run = tenon(args);
  assert.equal(run.status, 0, 'tenon ' + args.join(' ') + ' failed:\n' + run.stderr);
  return run;
}

// A plan made by `tenon plan`, stopped once it has at most `target` regrasps (the time limit is a
// net that never decides).
function plan(problem, target, out) {
  tenonOk(['plan', problem, '--seed', '1', '--target-regrasps', String(target), '--time-limit', '1000', '--quiet', '--out', out]);
  return JSON.parse(fs.readFileSync(out, 'utf8'));
}

async function launchBrowser() {
  const {chromium} = loadPlaywright();
  return chromium.launch({
    executablePath: chromiumPath,
    // The sandbox cannot start as root; software WebGL, as `tenon render` uses.
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
}

// Opens a page file and records what the page says and asks for. Resolves once the viewer has
// drawn (body[data-ready]).
async function openPage(browser, file, fragment, viewport) {
  const page = await browser.newPage({viewport: viewport || {width: 1280, height: 800}});
  const seen = {errors: [], requests: []};
  page.on('console', (message) => { if (message.type() === 'error') seen.errors.push(message.text()); });
  page.on('pageerror', (error) => seen.errors.push(String(error)));
  page.on('request', (request) => seen.requests.push(request.url()));
  const address = url.pathToFileURL(file).href + (fragment ? '#' + fragment : '');
  await page.goto(address);
  await page.waitForSelector('body[data-ready="true"]', {state: 'attached'});
  return {page, seen, address: url.pathToFileURL(file).href};
}

function hsv(r, g, b) {
  const max = Math.max(r, g, b), min = Math.min(r, g, b), delta = max - min;
  let hue = 0;
  if (delta > 0) {
    if (max === r) hue = 60 * (((g - b) / delta) % 6);
    else if (max === g) hue = 60 * ((b - r) / delta + 2);
    else hue = 60 * ((r - g) / delta + 4);
  }
  return {hue: (hue + 360) % 360, saturation: max === 0 ? 0 : delta / max, value: max / 255};
}

// Distinct colours (5 bits a channel) and the share of pixels near each of the given hues.
function colourStatistics(pngBuffer, colours) {
  const image = decodePng(pngBuffer);
  const distinct = new Set();
  const near = colours.map(() => 0);
  const targets = colours.map((c) => hsv((c >> 16) & 255, (c >> 8) & 255, c & 255));
  const count = image.width * image.height;
  for (let k = 0; k < count; ++k) {
    const r = image.pixels[k * image.channels], g = image.pixels[k * image.channels + 1], b = image.pixels[k * image.channels + 2];
    distinct.add((r >> 3) << 10 | (g >> 3) << 5 | (b >> 3));
    const pixel = hsv(r, g, b);
    targets.forEach((target, t) => {
      const hueGap = Math.min(Math.abs(pixel.hue - target.hue), 360 - Math.abs(pixel.hue - target.hue));
      if (hueGap < 8 && pixel.saturation > 0.6 && pixel.value > 0.3) near[t]++;
    });
  }
  return {width: image.width, height: image.height, distinct: distinct.size, share: near.map((n) => n / count)};
}

module.exports = {
  colourStatistics, example, launchBrowser, makeFolder, openPage, plan, sourceDir, tenon, tenonOk,
};
