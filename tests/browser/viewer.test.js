// The viewer page in a real browser: headless Chromium (Debian's) driven by playwright-core. The
// pages are written by the real `tenon view` from plans of the real `tenon plan`, each planning
// run stopped on a regrasp target. Run with `node --test` (ctest does, label "browser").
'use strict';

const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const {after, before, describe, test} = require('node:test');

const {colourStatistics, example, launchBrowser, makeFolder, openPage, plan, tenon, tenonOk} = require('./support');

const folder = makeFolder();
const file = (name) => path.join(folder, name);
let browser;
const plans = {};

// Parts drawn in each operation of the chair: one per pick, then the chair grows 3, 5, 8.
const chairParts = {attach_back: 3, attach_seat: 5, attach_side: 8};
const partsOf = (name) => chairParts[name] || 1;

before(async () => {
  plans.chair = plan(example('chair.yaml'), 1, file('chair.json'));
  plans.smallPair = plan(path.join(__dirname, '..', 'data', 'small_pair.yaml'), 0, file('small_pair.json'));
  tenonOk(['view', example('chair.yaml'), file('chair.json'), '--out', file('chair.html')]);
  tenonOk(['view', example('chair.yaml'), '--out', file('chair-problem.html')]);
  tenonOk(['view', example('chair.yaml'), file('chair.json'), '--domains', '--out', file('chair-domains.html')]);
  browser = await launchBrowser();
});

after(async () => {
  if (browser) await browser.close();
  fs.rmSync(folder, {recursive: true, force: true});
});

function assertQuiet(seen, address) {
  assert.deepEqual(seen.errors, [], 'console errors');
  assert.ok(seen.requests.length >= 1, 'the page itself was requested');
  for (const request of seen.requests) assert.equal(request.split('#')[0], address, 'a request other than the page');
}

async function drawn(page) { return page.evaluate(() => window.tenonViewer.drawn()); }

describe('the chair plan page', () => {
  test('is under 3 MB and loads with no console errors and no network requests', async () => {
    assert.ok(fs.statSync(file('chair.html')).size < 3e6, 'chair page size');
    const {page, seen, address} = await openPage(browser, file('chair.html'));
    assert.equal(await page.title(), 'tenon: chair');
    for (let o = 0; o < plans.chair.operations.length; ++o) await page.evaluate((k) => window.tenonViewer.show(k), o);
    await page.evaluate(() => window.tenonViewer.show(-1));
    assertQuiet(seen, address);
    await page.close();
  });

  test('draws the right number of robots and parts in every operation', async () => {
    const {page} = await openPage(browser, file('chair.html'));
    for (let o = 0; o < plans.chair.operations.length; ++o) {
      const operation = plans.chair.operations[o];
      await page.evaluate((k) => window.tenonViewer.show(k), o);
      assert.deepEqual(await drawn(page), {robots: operation.inputs.length, parts: partsOf(operation.name), ghosts: 0}, operation.name);
    }
    await page.evaluate(() => window.tenonViewer.show(-1));
    const all = await drawn(page);
    assert.equal(all.robots, plans.chair.operations.reduce((sum, o) => sum + o.inputs.length, 0));
    await page.close();
  });

  test('draws each robot where the scene document poses it', async () => {
    const {page} = await openPage(browser, file('chair.html'), 'op=attach_side');
    const gaps = await page.evaluate(() => {
      const viewer = window.tenonViewer;
      const operation = viewer.document.operations[viewer.current()];
      return operation.inputs.map((input, i) => {
        const drawnPoses = viewer.drawnRobotPoses(i);
        let gap = drawnPoses.length === input.robot.primitives.length ? 0 : Infinity;
        drawnPoses.forEach((pose, k) => {
          const given = input.robot.primitives[k];
          const sign = Math.sign(pose[3] * given[3] + pose[4] * given[4] + pose[5] * given[5] + pose[6] * given[6]) || 1;
          for (let c = 0; c < 7; ++c) gap = Math.max(gap, Math.abs(pose[c] - (c >= 3 ? sign : 1) * given[c]));
        });
        return gap;
      });
    });
    assert.equal(gaps.length, 4);
    for (const gap of gaps) assert.ok(gap < 1e-9, 'drawn pose off by ' + gap);
    await page.close();
  });

  test('steps forward and back through the timeline', async () => {
    const {page} = await openPage(browser, file('chair.html'));
    const where = () => page.evaluate(() => [window.tenonViewer.current(), document.querySelector('#timeline li.current').textContent]);
    assert.deepEqual(await where(), [0, '1 pick_back']);
    await page.keyboard.press('ArrowRight');
    assert.deepEqual(await where(), [1, '2 pick_side_a']);
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowLeft');
    assert.deepEqual(await where(), [1, '2 pick_side_a']);
    await page.keyboard.press('End');
    assert.deepEqual(await where(), [10, '11 attach_side']);
    assert.match(await page.textContent('#operation h2'), /11 of 11: attach_side/);
    await page.click('#prev');
    assert.deepEqual(await where(), [9, '10 attach_seat']);
    await page.click('#next');
    assert.equal((await where())[0], 10);
    await page.click('#timeline li:nth-child(10)');
    assert.deepEqual(await where(), [8, '9 attach_back']);
    await page.close();
  });

  test('marks transfers and regrasps, with the totals', async () => {
    const {page} = await openPage(browser, file('chair.html'), 'op=attach_back');
    const marks = await page.evaluate(() => ({
      transfers: document.querySelectorAll('#timeline .mark.transfer').length,
      regrasps: document.querySelectorAll('#timeline .mark.regrasp').length,
      summary: document.getElementById('summary').textContent,
      operation: document.getElementById('operation').textContent,
    }));
    assert.equal(marks.transfers, plans.chair.transfers);
    assert.equal(marks.regrasps, plans.chair.regrasps);
    assert.match(marks.summary, new RegExp('regrasps' + plans.chair.regrasps));
    assert.match(marks.summary, new RegExp('transfers' + plans.chair.transfers + ' of ' + plans.chair.potential_transfers));
    const regrasped = plans.chair.sequential_pairs.find((pair) => pair.kind === 'regrasp');
    if (regrasped.consumer === 'attach_back') assert.match(marks.operation, new RegExp('regrasp ' + regrasped.assembly));
    await page.close();
  });

  test('shows a robot\'s details when it is clicked', async () => {
    const {page} = await openPage(browser, file('chair.html'), 'op=attach_back');
    const planned = plans.chair.operations[8].inputs[1];
    const point = await page.evaluate(() => window.tenonViewer.robotPoint(1));
    assert.ok(point, 'the robot holding side_a is visible');
    await page.mouse.click(point.x, point.y);
    await page.mouse.move(5, 5);  // away from the canvas' robots: the selection stays
    const details = await page.evaluate(() => window.tenonViewer.detailsText());
    assert.match(details, /Robot holding side_a/);
    assert.match(details, /operation9\. attach_back/);
    assert.match(details, /input2\. side_a/);
    assert.match(details, new RegExp('grasp index' + planned.grasp.index + ' '));
    assert.match(details, new RegExp('x ' + planned.configuration.base.x.toFixed(4) + ' m'));
    assert.match(details, new RegExp(planned.configuration.joints.map((q) => q.toFixed(4)).join(', ')));
    await page.close();
  });

  test('plots the anytime trace with the plan\'s points', async () => {
    const {page} = await openPage(browser, file('chair.html'));
    const titles = await page.$$eval('#trace circle.trace-point', (dots) => dots.map((dot) => dot.textContent));
    assert.equal(titles.length, plans.chair.trace.length);
    titles.forEach((title, k) => assert.match(title, new RegExp(': ' + plans.chair.trace[k].regrasps + ' regrasp')));
    await page.close();
  });

  test('takes a screenshot with many colours and the robots\' colours', async () => {
    const {page} = await openPage(browser, file('chair.html'), 'op=attach_side');
    const robotColours = await page.evaluate(() => window.tenonViewer.robotColours);
    const withRobots = colourStatistics(await page.locator('#canvas').screenshot(), robotColours);
    assert.ok(withRobots.distinct > 200, withRobots.distinct + ' colours');
    for (const share of withRobots.share) assert.ok(share > 0.01, 'robot colour on ' + share + ' of the picture');
    await page.close();
    // The same measure finds no robot colour where no robot is drawn.
    const problem = await openPage(browser, file('chair-problem.html'), 'op=attach_side');
    const withoutRobots = colourStatistics(await problem.page.locator('#canvas').screenshot(), robotColours);
    for (const share of withoutRobots.share) assert.ok(share < 0.001, 'robot colour without robots: ' + share);
    await problem.page.close();
  });
});

describe('a problem without a plan', () => {
  test('shows the parts and each variable\'s domain size on hover', async () => {
    const {page, seen, address} = await openPage(browser, file('chair-problem.html'));
    assert.equal(await page.evaluate(() => window.tenonViewer.current()), -1, 'starts on all operations');
    assert.deepEqual(await drawn(page), {robots: 0, parts: 8 + 3 + 5 + 8, ghosts: 0});
    assert.match(await page.textContent('#trace'), /No plan/);
    const sizes = JSON.parse(tenonOk(['domains', example('chair.yaml'), '--json']).stdout);
    const attachBack = sizes.operations.find((o) => o.operation === 'attach_back');
    await page.evaluate(() => window.tenonViewer.show(8));
    for (let i = 0; i < 3; ++i) {
      const point = await page.evaluate((k) => window.tenonViewer.partPoint(k), i);
      assert.ok(point, 'a part of input ' + i + ' is visible');
      await page.mouse.move(point.x, point.y);
      const details = await page.evaluate(() => window.tenonViewer.detailsText());
      assert.match(details, new RegExp('domain size' + attachBack.variables[i].values + ': '), details);
    }
    assertQuiet(seen, address);
    await page.close();
  });

  test('shows a sample of a variable\'s configurations as ghosts', async () => {
    const {page, seen, address} = await openPage(browser, file('chair-domains.html'));
    const label = await page.evaluate(() => {
      const select = document.getElementById('ghosts');
      const option = Array.from(select.options).find((o) => o.textContent.startsWith('attach_back/side_a'));
      return option.textContent;
    });
    await page.selectOption('#ghosts', {label});
    const counts = await drawn(page);
    const [, shown, size] = /\((\d+) of (\d+)\)/.exec(label).map(Number);
    assert.equal(counts.ghosts, Math.min(8, size));
    assert.equal(counts.ghosts, shown);
    assert.equal(await page.evaluate(() => window.tenonViewer.current()), 8);
    assertQuiet(seen, address);
    await page.close();
  });
});

describe('tenon view and tenon render', () => {
  test('tenon view refuses a plan of another problem with a message', () => {
    const run = tenon(['view', example('chair.yaml'), file('small_pair.json'), '--out', file('refused.html')]);
    assert.equal(run.status, 2);
    assert.match(run.stderr, /made for problem 'small_pair', not 'chair'/);
    assert.equal(fs.existsSync(file('refused.html')), false, 'nothing written');
  });

  test('tenon render writes a picture of an operation', () => {
    tenonOk(['render', example('chair.yaml'), file('chair.json'), '--op', 'attach_seat', '--size', '640x400', '--out', file('attach_seat.png')]);
    const stats = colourStatistics(fs.readFileSync(file('attach_seat.png')), [0xe8731a]);
    assert.deepEqual([stats.width, stats.height], [640, 400]);
    assert.ok(stats.distinct > 200, stats.distinct + ' colours');
    assert.ok(stats.share[0] > 0.01, 'robot colour on ' + stats.share[0]);
  });

  test('tenon render without a browser fails with exit 1 and says what to install', () => {
    const environment = Object.assign({}, process.env, {PATH: '/nonexistent'});
    delete environment.TENON_CHROMIUM;
    const run = tenon(['render', example('chair.yaml'), file('chair.json'), '--op', 'attach_seat', '--out', file('none.png')], environment);
    assert.equal(run.status, 1);
    assert.match(run.stderr, /needs a headless Chromium.*'chromium'/);
    assert.equal(fs.existsSync(file('none.png')), false);
  });
});

describe('a large instance', () => {
  test('Grid-3x3 loads and draws its operations', async () => {
    const grid = plan(example('grid-3x3.yaml'), 100, file('grid-3x3.json'));
    tenonOk(['view', example('grid-3x3.yaml'), file('grid-3x3.json'), '--out', file('grid-3x3.html')]);
    const {page, seen, address} = await openPage(browser, file('grid-3x3.html'));
    const last = grid.operations.length - 1;
    for (const o of [0, last]) {
      await page.evaluate((k) => window.tenonViewer.show(k), o);
      assert.equal((await drawn(page)).robots, grid.operations[o].inputs.length, grid.operations[o].name);
    }
    const robotColours = await page.evaluate(() => window.tenonViewer.robotColours);
    const stats = colourStatistics(await page.locator('#canvas').screenshot(), robotColours);
    assert.ok(stats.distinct > 200 && stats.share[0] > 0.005, JSON.stringify(stats));
    const titles = await page.$$eval('#trace circle.trace-point', (dots) => dots.length);
    assert.equal(titles, grid.trace.length);
    assertQuiet(seen, address);
    await page.close();
  });
});
