// Restoring by touch on the map: after a demonstration, the transitions compile left out
// (here the start from rest) are hollow dots; touching one puts its step back into the
// task, in the text and the file, and its dot becomes a step's. Undo takes it back.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, until, stopDemonstrating } from './harness.mjs';

test('RestoreByTouch', { timeout: 60000 }, async () => {
  const studio = await startStudio('restored', '# taught by pointing\n');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    await page.locator('#demo').tap();
    await until(page, () => window.studio.mode === 'demonstrating');
    const at = await onMap(page, 0, 0.8);
    await page.touchscreen.tap(at.x, at.y);
    await until(page, () => {
      const r = window.studio.robot;
      return r.waypoints.length === 0 && Math.hypot(r.pose.x, r.pose.y - 0.8) < 0.25;
    }, undefined, 30000);
    await stopDemonstrating(page);
    // Select the task: its hollow dot is where the robot set off.
    await page.locator('#tasks li[data-task="demo_1"] .name').tap();
    await until(page, () => window.studio.map.leftOut.length === 1);
    const hollow = await page.evaluate(() => window.studio.map.leftOut[0]);
    assert.equal(hollow.number, 1, JSON.stringify(hollow));  // the first transition: counted from 1
    assert.ok(Math.hypot(hollow.x, hollow.y) < 0.05, JSON.stringify(hollow));
    const steps = await page.evaluate(() => window.studio.map.dots.length);
    await keep(page, 'left_out');

    const before = studio.text();
    const dot = await onMap(page, hollow.x, hollow.y);
    await page.touchscreen.tap(dot.x, dot.y);
    await until(page, (n) => window.studio.map.dots.length === n + 1 && window.studio.map.leftOut.length === 0, steps);
    const after = studio.text();
    assert.notEqual(after, before);
    assert.equal(after.split('\n').length, before.split('\n').length + 1, after);
    assert.equal(await page.locator('#text').inputValue(), after);
    await keep(page, 'restored');

    await page.locator('#undo').tap();
    await until(page, () => window.studio.map.leftOut.length === 1);
    assert.equal(studio.text(), before);
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
