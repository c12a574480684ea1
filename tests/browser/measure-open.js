// How long a viewer page takes to open and draw its first operation in headless Chromium: a
// measurement for docs/viewer.md, not a test. Each run opens the page in a fresh tab.
//
//   node tests/browser/measure-open.js PAGE.html [RUNS]
//
// Prints, per run and as the median: the page's own clock from the start of navigation to the end
// of its first draw (parsing the embedded scripts and scene included), and the time from asking
// the browser to open the file until the page reports it has drawn.
'use strict';

const path = require('node:path');
const url = require('node:url');

const {launchBrowser} = require('./support');

function median(values) {
  const sorted = values.slice().sort((a, b) => a - b);
  return sorted[Math.floor(sorted.length / 2)];
}

async function main() {
  const [file, runsText] = process.argv.slice(2);
  if (!file) throw new Error('usage: node measure-open.js PAGE.html [RUNS]');
  const runs = Number(runsText || 5);
  const address = url.pathToFileURL(path.resolve(file)).href;
  const browser = await launchBrowser();
  const firstDraw = [], untilReady = [];
  for (let run = 0; run < runs; ++run) {
    const page = await browser.newPage({viewport: {width: 1280, height: 800}});
    const started = process.hrtime.bigint();
    await page.goto(address);
    await page.waitForSelector('body[data-ready="true"]', {state: 'attached'});
    untilReady.push(Number(process.hrtime.bigint() - started) / 1e6);
    firstDraw.push(await page.evaluate(() => window.tenonViewer.firstDrawMs()));
    console.log('run ' + (run + 1) + ': first draw at ' + firstDraw[run].toFixed(0) + ' ms, ready after ' + untilReady[run].toFixed(0) + ' ms');
    await page.close();
  }
  await browser.close();
  console.log('median of ' + runs + ': first draw at ' + median(firstDraw).toFixed(0) + ' ms, ready after ' + median(untilReady).toFixed(0) + ' ms');
}

main().catch((error) => { console.error(error); process.exit(1); });
