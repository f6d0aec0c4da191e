// Tap the floor and the robot goes there: its planned trajectory, its pose, its trail and
// the status follow.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, until } from './harness.mjs';

test('TapToDrive', { timeout: 60000 }, async () => {
  const studio = await startStudio('empty', 'task idle { neutral }\n');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    const target = { x: 1, y: 1.5 };
    const at = await onMap(page, target.x, target.y);
    await page.touchscreen.tap(at.x, at.y);
    await until(page, () => window.studio.mode === 'running');
    // The planned trajectory is drawn from the robot to the point tapped.
    await until(page, () => (window.studio.robot.plan || []).length > 0);
    const plan = await page.evaluate(() => window.studio.map.robot.plan);
    const end = plan[plan.length - 1];
    assert.ok(Math.hypot(end[0] - target.x, end[1] - target.y) < 0.01, JSON.stringify(plan));
    await until(page, () => window.studio.mode === 'idle', undefined, 30000);
    const pose = await page.evaluate(() => window.studio.robot.pose);
    assert.ok(Math.hypot(pose.x - target.x, pose.y - target.y) < 0.3, JSON.stringify(pose));
    assert.ok(await page.evaluate(() => window.studio.map.trail.length) > 5);
    assert.match(await page.locator('#status').textContent(), /^completed/);
    await keep(page, 'tap_to_drive');
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
