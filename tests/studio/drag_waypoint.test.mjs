// Dragging a demonstration's waypoint: Demonstrate, tap two far points, and while the
// robot is on its way the mouse drags the first, the one it is driving to: it turns for
// the new place. Then a finger drags the second; the waypoint follows the finger, the
// robot goes where it was let go, and the compiled task's second `achieve at` is there,
// not where it was tapped.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, until, dragByTouch, nearestOnTrail, stopDemonstrating,
         achievedPlaces } from './harness.mjs';

const TAPPED = [[0, 2], [1.8, 1.2]];
const DROPPED = [1.2, 0.3];
const FIRST_DROPPED = [-0.6, 1.6];

test('DragAWaypoint', { timeout: 60000 }, async () => {
  const studio = await startStudio('dragged', '# taught by pointing, then dragging\n');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    const cdp = await browser.context.newCDPSession(page);
    const idle = await page.locator('#map').boundingBox();
    await page.locator('#demo').tap();
    await until(page, () => window.studio.mode === 'demonstrating');
    // The status now says a long thing; the map must not move under the finger for it.
    assert.deepEqual(await page.locator('#map').boundingBox(), idle, await page.locator('#status').textContent());
    // Cut short, and whole while touched once, with where the robot is kept in view.
    const cut = () => page.evaluate(() => { const e = document.getElementById('said'); return e.scrollWidth > e.clientWidth; });
    assert.ok(await cut(), 'the long status is cut short');
    await page.locator('#status').tap();
    assert.ok(!await cut(), 'touched, the status shows all of it');
    assert.match(await page.locator('#where').textContent(), /^t=/);
    await page.locator('#status').tap();
    assert.deepEqual(await page.locator('#map').boundingBox(), idle);
    for (const [x, y] of TAPPED) {
      const at = await onMap(page, x, y);
      await page.touchscreen.tap(at.x, at.y);
    }
    // On its way to the first, with the second still ahead.
    await until(page, () => (window.studio.robot.waypoints || []).length === 2 && window.studio.robot.pose.y > 0.2);
    const second = await page.evaluate(() => window.studio.robot.waypoints[1]);
    assert.equal(second.index, 1, JSON.stringify(second));
    assert.deepEqual([second.x, second.y], TAPPED[1]);

    const there = ([index, x, y]) => (window.studio.robot.waypoints || []).some(
      (w) => w.index === index && Math.hypot(w.x - x, w.y - y) < 0.05);
    // The mouse drags the first, under way, first: the robot is soon there, and a browser
    // slowed by a loaded machine must not find it reached.
    const first = await onMap(page, ...TAPPED[0]), firstTo = await onMap(page, ...FIRST_DROPPED);
    await page.mouse.move(first.x, first.y);
    await page.mouse.down();
    await page.mouse.move(firstTo.x, firstTo.y, { steps: 8 });
    await page.mouse.up();
    await until(page, there, [0, ...FIRST_DROPPED]);

    // Then a finger drags the second, still queued behind it.
    const from = await onMap(page, ...TAPPED[1]), to = await onMap(page, ...DROPPED);
    await dragByTouch(page, cdp, from, to, 10, async () => {
      // Under the finger before it is lifted, and the server not yet told.
      const held = await page.evaluate(() => window.studio.map.waypointsAhead().find((w) => w.index === 1));
      assert.ok(held && Math.hypot(held.x - DROPPED[0], held.y - DROPPED[1]) < 0.05, JSON.stringify(held));
      const told = await page.evaluate(() => window.studio.robot.waypoints.find((w) => w.index === 1));
      assert.deepEqual([told.x, told.y], TAPPED[1]);
      await keep(page, 'dragging_a_waypoint');
    });
    await until(page, there, [1, ...DROPPED]);
    assert.ok(await page.evaluate(() => window.studio.robot.waypoints.every((w) => w.index < 2)),
              'the drags added no waypoint');

    await until(page, () => window.studio.robot.waypoints.length === 0, undefined, 30000);
    const pose = await page.evaluate(() => window.studio.robot.pose);
    assert.ok(Math.hypot(pose.x - DROPPED[0], pose.y - DROPPED[1]) < 0.2, JSON.stringify(pose));
    const nearest = await nearestOnTrail(page, ...FIRST_DROPPED);
    assert.ok(nearest < 0.2, `the robot passed ${nearest} m from where the first was let go`);
    await keep(page, 'dragged_a_waypoint');

    await stopDemonstrating(page);
    const text = studio.text();
    const places = achievedPlaces(text);
    assert.equal(places.length, 2, text);
    assert.ok(Math.hypot(places[0][0] - FIRST_DROPPED[0], places[0][1] - FIRST_DROPPED[1]) < 0.05, text);
    assert.ok(Math.hypot(places[1][0] - DROPPED[0], places[1][1] - DROPPED[1]) < 0.05, text);
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
