// The paper's naive tracking (Section VII-B) taught in the studio from nothing, by
// touch alone: demonstrate by tapping (and dragging a waypoint) the tracking step, turn
// toward the target and a short way forward; stop; capture what was meant with the
// page's controls; loop it, add the break that was never observed (adjacent(front));
// run it and see it end against the target. The final .task text is compared with
// teach_naive_tracking.task (SPBD_UPDATE_GOLDENS=1 rewrites it).
//
// The demonstration: a tap east of the start (the robot turns and drives there: the
// approach), a rough tap up and to the left, dragged while the robot drives to the first
// to where it was meant: from the first place the robot turns left on the spot until it
// faces the target, then drives a short way. Compiled, that is two `achieve at` steps;
// the turn is left out (a goto's turn on its way). The capture: discard the approach,
// restore the turn (`turn_left until objectSpotted(target, center)`), drive instead of
// achieving the last place (`motor ... forward`), choose `movedBy` of that run, loop the
// task, break when adjacent(front). Then a tap sends the robot a little way north, and
// Run plays naive_tracking from there.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { startStudio, startBrowser, keep, onMap, until, dragByTouch, sourceDir, artefacts,
         stopDemonstrating } from './harness.mjs';

const FIRST = [0.6, 0];        // the approach
const ROUGH = [0.05, 0.55];    // tapped roughly...
const MEANT = [0.25, 0.24];    // ...and dragged to where the tracking step goes
const RESTART = [0.25, 0.6];   // where the robot is sent before the playback
const GOLDEN = join(sourceDir, 'tests/studio/teach_naive_tracking.task');

// The text is compared byte for byte, numbers and all, although the simulation runs in
// real time and the taps reach it at wall-clock moments: they do not change what it
// records. The first tap comes while the robot stands still (the trajectory from then on
// is the same whenever it comes: the poses are the simulator's, and the ticks do not
// depend on the clock), and the second tap and the drag only queue and move a waypoint
// while the robot is still on its way to the first. Three runs, one with the first tap
// 1.7 s later, gave the same bytes. Should a change make them differ, the test says so
// (the text as taught is kept beside the screenshots).
async function tapOn(page, x, y) {
  const at = await onMap(page, x, y);
  await page.touchscreen.tap(at.x, at.y);
}

// The turn a goto made on its way, listed as left out of the task, restored by a touch.
async function restoreTheTurn(page) {
  const turn = page.locator('#left-out-list li', { hasText: 'turn_left until objectSpotted(target, center)' });
  await turn.waitFor({ timeout: 10000 });
  await turn.locator('button').tap();
}

const stepButton = (page, path) => page.locator(`#steps li[data-path="${path}"] button`);

test('TeachNaiveTracking', { timeout: 60000 }, async () => {
  const studio = await startStudio('tracking', '# naive tracking, taught by touch (the paper, Section VII-B)\n');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    await until(page, () => document.body.dataset.compose === 'ready');
    const cdp = await browser.context.newCDPSession(page);

    // --- demonstrate ----------------------------------------------------------------
    await page.locator('#demo').tap();
    await until(page, () => window.studio.mode === 'demonstrating');
    await tapOn(page, ...FIRST);
    await tapOn(page, ...ROUGH);
    await until(page, () => (window.studio.robot.waypoints || []).length === 2);
    await dragByTouch(page, cdp, await onMap(page, ...ROUGH), await onMap(page, ...MEANT), 8);
    await until(page, ([x, y]) => (window.studio.robot.waypoints || []).some(
      (w) => w.index === 1 && Math.hypot(w.x - x, w.y - y) < 0.05), MEANT);
    await keep(page, 'tracking_demonstrated');
    await until(page, () => window.studio.robot.waypoints.length === 0 && window.studio.robot.pose.y > 0.1,
                undefined, 30000);
    await stopDemonstrating(page);
    let task = await page.evaluate(() => window.studio.good.tasks[0]);
    assert.deepEqual(task.steps.map((s) => s.kind), ['achieve', 'achieve'], JSON.stringify(task));

    // --- capture the intention --------------------------------------------------------
    // The approach was not part of it.
    await stepButton(page, '1').tap();
    await page.locator('#discard').tap();
    await until(page, () => window.studio.good.tasks[0].steps.length === 1);
    // The turn toward the target, left out as a goto's turn, put back.
    await restoreTheTurn(page);
    await until(page, () => window.studio.good.tasks[0].steps.length === 2);
    // The last place was where the run ended, not a place to go to: drive instead.
    await stepButton(page, '2').tap();
    await page.locator('#compose-motor button').tap();
    await until(page, () => window.studio.good.tasks[0].steps[1].kind === 'motor');
    await page.locator('#compose-motor').waitFor({ state: 'hidden' });  // a motor step has no goal to drive instead of
    await page.locator('#seen button', { hasText: 'movedBy(' }).tap();
    await until(page, () => /^forward until movedBy\(/.test(window.studio.good.tasks[0].steps[1].text));
    task = await page.evaluate(() => window.studio.good.tasks[0]);
    assert.match(task.steps[0].text, /^turn_left until objectSpotted\(target, center\) /);
    await keep(page, 'tracking_step_captured');

    // --- compose: loop it, and stop when touching ----------------------------------------
    await page.locator(`#tasks li[data-task="${task.name}"] button.pick`).tap();
    await page.locator('#compose-name').tap();
    await page.keyboard.insertText('naive_tracking');
    await page.locator('#combine-loop').tap();
    await until(page, () => window.studio.selectedTask === 'naive_tracking');
    await page.locator('#watch-predicates button', { hasText: /^adjacent$/ }).tap();
    await page.locator('#watch-words button', { hasText: /^front$/ }).tap();
    assert.equal(await page.locator('#watch-guard').inputValue(), 'adjacent(front)');
    await page.locator('#break-when').tap();
    await until(page, () => {
      const t = window.studio.good.tasks.find((x) => x.name === 'naive_tracking');
      return t && t.breaks.includes('adjacent(front)');
    });
    await keep(page, 'naive_tracking_composed');

    // --- play it back --------------------------------------------------------------------
    // From a little way north first: where the demonstration left it the target is to its
    // right, and naive tracking turns only left (most of a circle, 12 s).
    await tapOn(page, ...RESTART);
    await until(page, () => window.studio.mode === 'idle' && /^completed/.test(window.studio.state.outcome || ''),
                undefined, 20000);
    await page.locator('#run').tap();
    await until(page, () => window.studio.mode === 'running');
    await until(page, () => window.studio.mode === 'idle', undefined, 40000);
    const outcome = await page.evaluate(() => window.studio.state.outcome);
    assert.match(outcome, /^broken: break when adjacent\(front\)/);
    await keep(page, 'naive_tracking_played');

    // Where it ended, read from the server: its front within 0.3 m of the target's side.
    const state = await (await fetch(studio.address + 'api/state')).json();
    const world = await (await fetch(studio.address + 'api/world')).json();
    const target = world.objects.find((o) => o.name === 'target');
    const p = state.robot.pose, a = p.a * Math.PI / 180;
    const front = [p.x + 0.23 * Math.cos(a), p.y + 0.23 * Math.sin(a)];
    const gap = Math.hypot(front[0] - target.pose.x, front[1] - target.pose.y) - 0.15;
    assert.ok(gap < 0.3, `the robot's front is ${gap.toFixed(2)} m from the target's side: ${JSON.stringify(p)}`);

    const text = studio.text();
    mkdirSync(artefacts, { recursive: true });
    writeFileSync(join(artefacts, 'teach_naive_tracking.task'), text);  // as taught, numbers and all
    assert.equal(await page.locator('#text').inputValue(), text);
    if (process.env.SPBD_UPDATE_GOLDENS) writeFileSync(GOLDEN, text);
    assert.equal(text, readFileSync(GOLDEN, 'utf8'));
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
