// Bending a demonstration's path: Demonstrate, tap one far point, and while the robot is
// on its way put a finger on the dashed path between it and the point and pull it aside;
// a new waypoint follows the finger, and when let go the robot goes by it first, and the
// compiled task has its `achieve at` before the tapped one's.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, until, dragByTouch, nearestOnTrail, stopDemonstrating,
         achievedPlaces } from './harness.mjs';

const TAPPED = [1.8, 0.3];
const PULLED_TO = [0.6, 1.2];

test('BendThePath', { timeout: 60000 }, async () => {
  const studio = await startStudio('bent', '# taught by pointing, then bending the path\n');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    const cdp = await browser.context.newCDPSession(page);
    await page.locator('#demo').tap();
    await until(page, () => window.studio.mode === 'demonstrating');
    const tapped = await onMap(page, ...TAPPED);
    await page.touchscreen.tap(tapped.x, tapped.y);
    await until(page, () => (window.studio.robot.waypoints || []).length === 1);

    // A finger on the path, a third of the way from the robot to the waypoint.
    const pose = await page.evaluate(() => window.studio.robot.pose);
    const on = await onMap(page, pose.x + (TAPPED[0] - pose.x) / 3, pose.y + (TAPPED[1] - pose.y) / 3);
    const to = await onMap(page, ...PULLED_TO);
    await dragByTouch(page, cdp, on, to, 10, async () => {
      const drawn = await page.evaluate(() => window.studio.map.bending());
      assert.ok(drawn && drawn.before === 0 && Math.hypot(drawn.x - PULLED_TO[0], drawn.y - PULLED_TO[1]) < 0.05,
                JSON.stringify(drawn));
      assert.equal(await page.evaluate(() => window.studio.robot.waypoints.length), 1, 'the server not yet told');
      await keep(page, 'bending_the_path');
    });
    await until(page, ([x, y]) => {
      const ws = window.studio.robot.waypoints || [];
      return ws.length === 2 && ws[0].index === 1 && Math.hypot(ws[0].x - x, ws[0].y - y) < 0.05 && ws[1].index === 0;
    }, PULLED_TO);

    await until(page, () => window.studio.robot.waypoints.length === 0, undefined, 30000);
    const nearest = await nearestOnTrail(page, ...PULLED_TO);
    assert.ok(nearest < 0.2, `the robot passed ${nearest} m from where the path was pulled to`);
    await keep(page, 'bent_the_path');

    await stopDemonstrating(page);
    const text = studio.text();
    const places = achievedPlaces(text);
    assert.equal(places.length, 2, text);
    assert.ok(Math.hypot(places[0][0] - PULLED_TO[0], places[0][1] - PULLED_TO[1]) < 0.05, text);
    assert.deepEqual(places[1], TAPPED, text);
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
