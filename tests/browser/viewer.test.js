// The viewer page in a real browser: headless Chromium (Debian's) driven by playwright-core. The
// pages are written by the real `tenon view` from plans of the real `tenon plan`, each planning
// run stopped on a regrasp target. Run with `node --test` (ctest does, label "browser").
'use strict';

const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const {after, before, describe, test} = require('node:test');

const {colourStatistics, example, launchBrowser, makeFolder, openPage, plan, tenon, tenonOk} = require('./support');
const {decodePng} = require('./png');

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
  tenonOk(['execute', example('chair.yaml'), file('chair.json'), '--out', file('chair-execution.json')]);
  plans.chairExecution = JSON.parse(fs.readFileSync(file('chair-execution.json'), 'utf8'));
  tenonOk(['view', example('chair.yaml'), file('chair.json'), '--execution', file('chair-execution.json'), '--out', file('chair-played.html')]);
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

// Playing the chair's execution (tenon execute): the slider, play, the robots and parts drawn where
// the C++ side put them, and the panel.
describe('the chair execution page', () => {
  // Moves the time slider as a user would (its value, then the input event it fires).
  async function slide(page, t) {
    await page.$eval('#time-slider', (slider, value) => {
      slider.value = String(value);
      slider.dispatchEvent(new Event('input', {bubbles: true}));
    }, t);
  }

  // A motion of the file with an arm that turns: a time between two of its samples' waypoints.
  function carryTime() {
    const motion = plans.chairExecution.motions.find((m) => m.purpose === 'carry' && m.end - m.start > 2);
    return {motion, t: (motion.start + motion.end) / 2};
  }

  test('loads quietly, starts on the execution, and its slider spans the makespan', async () => {
    const size = fs.statSync(file('chair-played.html')).size;
    assert.ok(size < 3e6, 'page size ' + size);
    const {page, seen, address} = await openPage(browser, file('chair-played.html'));
    assert.equal(await page.evaluate(() => window.tenonViewer.current()), -2);
    const slider = await page.$eval('#time-slider', (s) => [Number(s.min), Number(s.max)]);
    assert.deepEqual(slider, [0, plans.chairExecution.makespan]);
    assert.deepEqual(await drawn(page), {robots: 4, parts: 8, ghosts: 0});
    await slide(page, plans.chairExecution.makespan / 2);
    assertQuiet(seen, address);
    await page.close();
  });

  test('draws every robot body at the forward kinematics the C++ side sampled', async () => {
    const {page} = await openPage(browser, file('chair-played.html'));
    const {motion} = carryTime();
    // A sample inside the motion (neither end), for the robot that moves.
    const k = await page.evaluate((m) => {
      const times = window.tenonViewer.document.execution.robots[m.robot].samples.t;
      return times.findIndex((t) => t > m.start + 0.3 * (m.end - m.start));
    }, motion);
    const t = await page.evaluate(([r, k]) => window.tenonViewer.document.execution.robots[r].samples.t[k], [motion.robot, k]);
    await slide(page, t);
    const gap = await page.evaluate(([r, k]) => {
      const viewer = window.tenonViewer, execution = viewer.document.execution;
      const samples = execution.robots[r].samples;
      // The document's pose of every body at sample k, composed here from its parts.
      const root = new THREE.Matrix4().compose(
        new THREE.Vector3(samples.base[3 * k], samples.base[3 * k + 1], viewer.document.floor.height),
        new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 0, 1), samples.base[3 * k + 2]), new THREE.Vector3(1, 1, 1));
      const matrix = (p) => new THREE.Matrix4().compose(new THREE.Vector3(p[0], p[1], p[2]),
        new THREE.Quaternion(p[4], p[5], p[6], p[3]), new THREE.Vector3(1, 1, 1));
      const relative = {};
      execution.frames.fixed.forEach((f) => { relative[f.body] = matrix(f.X_RB); });
      execution.frames.sampled.forEach((b, slot) => { relative[b] = matrix(samples.poses[k].slice(7 * slot, 7 * slot + 7)); });
      const drawnPoses = viewer.playback.drawnBodyPoses(r);
      let worst = drawnPoses.length === viewer.document.robot_model.bodies.length ? 0 : Infinity;
      drawnPoses.forEach((pose, b) => {
        const expected = new THREE.Vector3().setFromMatrixPosition(root.clone().multiply(relative[b]));
        worst = Math.max(worst, expected.distanceTo(new THREE.Vector3(pose[0], pose[1], pose[2])));
      });
      return worst;
    }, [motion.robot, k]);
    assert.ok(gap < 1e-9, 'drawn body off the sample by ' + gap + ' m');
    await page.close();
  });

  test('carries the parts with the gripper and leaves them where they are released', async () => {
    const {page} = await openPage(browser, file('chair-played.html'));
    const execution = plans.chairExecution;
    // side_a: grasped (for its hand-off), then carried to attach_back, released there.
    const part = await page.evaluate(() => window.tenonViewer.document.parts.findIndex((p) => p.name === 'side_a'));
    const lying = await page.evaluate((p) => window.tenonViewer.document.execution.parts[p][0].X_WP, part);
    const firstGrasp = execution.events.find((e) => e.kind === 'grasp' && e.assembly === 'side_a');
    await slide(page, firstGrasp.t / 2);
    const before = await page.evaluate((p) => window.tenonViewer.playback.drawnPartPose(p), part);
    for (let c = 0; c < 3; ++c) assert.ok(Math.abs(before[c] - lying[c]) < 1e-9, 'side_a lies where it lies');
    // While carried: fixed in the holder's gripper frame, which moves.
    const carry = execution.motions.find((m) => m.purpose === 'carry' && m.input === 'side_a');
    const inGripper = [];
    for (const s of [0.2, 0.8]) {
      await slide(page, carry.start + s * (carry.end - carry.start));
      inGripper.push(await page.evaluate(([p, r]) => {
        const viewer = window.tenonViewer;
        const gripper = viewer.document.execution.frames.gripper;
        const body = viewer.playback.drawnBodyPoses(r)[gripper.body];
        const X = (q) => new THREE.Matrix4().compose(new THREE.Vector3(q[0], q[1], q[2]), new THREE.Quaternion(q[4], q[5], q[6], q[3]), new THREE.Vector3(1, 1, 1));
        const X_WG = X(body).multiply(X(gripper.X_BG));
        const X_GP = new THREE.Matrix4().getInverse(X_WG).multiply(X(viewer.playback.drawnPartPose(p)));
        return {X_GP: new THREE.Vector3().setFromMatrixPosition(X_GP).toArray(), X_WP: viewer.playback.drawnPartPose(p)};
      }, [part, carry.robot]));
    }
    const moved = Math.hypot(inGripper[1].X_WP[0] - inGripper[0].X_WP[0], inGripper[1].X_WP[1] - inGripper[0].X_WP[1]);
    assert.ok(moved > 0.05, 'side_a moves with the robot (' + moved + ' m)');
    for (let c = 0; c < 3; ++c) assert.ok(Math.abs(inGripper[1].X_GP[c] - inGripper[0].X_GP[c]) < 1e-5, 'side_a fixed in the gripper');
    // After the chair's last release, side_a stands where the C++ side put it at that release.
    const last = execution.events[execution.events.length - 1];
    const phase = await page.evaluate((p) => { const phases = window.tenonViewer.document.execution.parts[p]; return phases[phases.length - 1]; }, part);
    assert.equal(phase.holder, null);
    await slide(page, (last.t + execution.makespan) / 2);
    const after = await page.evaluate((p) => window.tenonViewer.playback.drawnPartPose(p), part);
    for (let c = 0; c < 3; ++c) assert.ok(Math.abs(after[c] - phase.X_WP[c]) < 1e-9, 'side_a stands where it was let go');
    await page.close();
  });

  test('the panel names the robot that moves and the operation it serves', async () => {
    const {page} = await openPage(browser, file('chair-played.html'));
    const {motion, t} = carryTime();
    await slide(page, t);
    const text = await page.evaluate(() => window.tenonViewer.playback.panelText());
    assert.match(text, new RegExp('Moving: robot ' + motion.robot + ', for ' + motion.operation + ': carries ' + motion.input));
    assert.match(text, new RegExp(t.toFixed(2) + ' s of ' + plans.chairExecution.makespan.toFixed(2) + ' s'));
    assert.equal(await page.$eval('#time-text', (node) => node.textContent), t.toFixed(2) + ' s / ' + plans.chairExecution.makespan.toFixed(2) + ' s');
    assert.equal(await page.$eval('#timeline li.serving', (node) => node.textContent.replace(/^\d+ /, '')), motion.operation);
    await page.close();
  });

  test('play advances the time and moves the robots; pause stops it', async () => {
    const {page} = await openPage(browser, file('chair-played.html'));
    await slide(page, 1);
    const before = await page.evaluate(() => window.tenonViewer.playback.drawnBodyPoses(1));
    await page.selectOption('#speed', '8');
    await page.click('#play');
    assert.equal(await page.evaluate(() => window.tenonViewer.playback.playing()), true);
    await page.waitForFunction(() => window.tenonViewer.playback.time() > 1.5);
    await page.keyboard.press(' ');
    assert.equal(await page.evaluate(() => window.tenonViewer.playback.playing()), false);
    const paused = await page.evaluate(() => window.tenonViewer.playback.time());
    assert.ok(paused > 1.5, 'time ' + paused);
    const after = await page.evaluate(() => window.tenonViewer.playback.drawnBodyPoses(1));
    assert.ok(Math.hypot(after[0][0] - before[0][0], after[0][1] - before[0][1]) > 0.01, 'robot 1 drove (it moves first)');
    assert.equal(await page.evaluate(() => window.tenonViewer.playback.time()), paused, 'paused stays');
    await page.close();
  });

  test('a screenshot at one time differs from one at another', async () => {
    const {page} = await openPage(browser, file('chair-played.html'));
    await slide(page, 0);
    const first = decodePng(await page.locator('#canvas').screenshot());
    await slide(page, carryTime().t);
    const second = decodePng(await page.locator('#canvas').screenshot());
    assert.deepEqual([first.width, first.height], [second.width, second.height]);
    let differing = 0;
    for (let k = 0; k < first.width * first.height; ++k) {
      const o = k * first.channels;
      if (Math.abs(first.pixels[o] - second.pixels[o]) + Math.abs(first.pixels[o + 1] - second.pixels[o + 1]) + Math.abs(first.pixels[o + 2] - second.pixels[o + 2]) > 30) differing++;
    }
    assert.ok(differing > 0.002 * first.width * first.height, differing + ' pixels differ');
    await page.close();
  });

  test('the operations can still be stepped through, and E comes back to the execution', async () => {
    const {page, seen, address} = await openPage(browser, file('chair-played.html'));
    await page.click('#timeline li:nth-child(11)');  // Execution, All, then the operations
    assert.equal(await page.evaluate(() => window.tenonViewer.current()), 8);
    assert.deepEqual(await drawn(page), {robots: 3, parts: 3, ghosts: 0});
    await page.keyboard.press('e');
    assert.equal(await page.evaluate(() => window.tenonViewer.current()), -2);
    assert.equal((await drawn(page)).robots, 4);
    assertQuiet(seen, address);
    await page.close();
  });

  test('tenon render draws the execution at a time', () => {
    const {t} = carryTime();
    tenonOk(['render', example('chair.yaml'), file('chair.json'), '--execution', file('chair-execution.json'), '--time', String(t), '--size', '640x400', '--out', file('played.png')]);
    const stats = colourStatistics(fs.readFileSync(file('played.png')), [0xe8731a]);
    assert.deepEqual([stats.width, stats.height], [640, 400]);
    assert.ok(stats.share[0] > 0.001, 'robot colour on ' + stats.share[0]);
  });
});
