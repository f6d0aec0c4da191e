// Demonstration by pointing: Demonstrate, two taps make a path the robot drives, stop:
// the recording is compiled into a new task of the text, its transitions are dots on
// the map, and the task plays back to completion.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { startStudio, startBrowser, keep, onMap, until, stopDemonstrating } from './harness.mjs';

test('DemonstrateByTapping', { timeout: 90000 }, async () => {
  const studio = await startStudio('taught', '# taught by pointing\n');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    await page.locator('#demo').tap();
    await until(page, () => window.studio.mode === 'demonstrating');
    for (const [x, y] of [[0, 0.8], [0.6, 0.8]]) {
      const at = await onMap(page, x, y);
      await page.touchscreen.tap(at.x, at.y);
    }
    await until(page, () => (window.studio.robot.waypoints || []).length > 0);
    await keep(page, 'demonstrating');
    // Until it is at the last: a tap that reached the server late (a loaded machine) may
    // leave the path empty for a moment at the first.
    await until(page, () => {
      const r = window.studio.robot;
      return r.waypoints.length === 0 && Math.hypot(r.pose.x - 0.6, r.pose.y - 0.8) < 0.25;
    }, undefined, 40000);
    const pose = await page.evaluate(() => window.studio.robot.pose);
    assert.ok(Math.hypot(pose.x - 0.6, pose.y - 0.8) < 0.25, JSON.stringify(pose));

    await stopDemonstrating(page);
    const text = await page.locator('#text').inputValue();
    assert.match(text, /^# taught by pointing\n\ntask demo_1 from "demo_1\.json" \{\n/);
    assert.equal(studio.text(), text);
    assert.ok(existsSync(join(studio.folder, 'demo_1.json')));
    const dots = await page.evaluate(() => window.studio.map.dots.length);
    assert.ok(dots >= 2, `${dots} dots`);
    await keep(page, 'demonstrated');

    await page.locator('#run').tap();
    // The step that plays is highlighted in the list and in the text.
    await until(page, () => document.querySelector('#steps li.current') && document.querySelector('#backdrop .current'));
    await until(page, () => window.studio.mode === 'idle' && /^completed/.test(window.studio.state.outcome || ''),
                undefined, 40000);
    await keep(page, 'played_back');
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
