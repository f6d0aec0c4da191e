// The log of the last run and the playback speed: at 5x a task runs, its trace is listed
// line by line, and touching a line marks where the robot was then on the map.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, until } from './harness.mjs';

test('LogAndSpeed', { timeout: 60000 }, async () => {
  const studio = await startStudio('logged', 'task hop { forward until movedBy(0.5) }\n');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    await page.locator('[data-speed="5"]').tap();
    await until(page, () => window.studio.state.speed === 5);
    assert.equal(await page.locator('[data-speed="5"]').getAttribute('aria-pressed'), 'true');
    assert.equal(await page.locator('[data-speed="1"]').getAttribute('aria-pressed'), 'false');
    await page.locator('#run').tap();
    await until(page, () => window.studio.mode === 'idle' && /^completed/.test(window.studio.state.outcome || ''),
                undefined, 30000);
    await until(page, () => document.querySelectorAll('#log li.end').length === 1);
    const lines = await page.locator('#log li').allTextContents();
    assert.ok(lines.some((l) => /forward until movedBy\(0\.5\)/.test(l)), lines.join('\n'));
    // The last line: where the run ended, marked on the map when touched.
    await page.locator('#log li.end button').tap();
    const marked = await page.evaluate(() => window.studio.map.marked);
    const pose = await page.evaluate(() => window.studio.robot.pose);
    assert.ok(marked && Math.hypot(marked.x - pose.x, marked.y - pose.y) < 0.05, `${JSON.stringify(marked)} vs ${JSON.stringify(pose)}`);
    await keep(page, 'log_and_speed');
    // Run again: the log is the new run's alone.
    await page.locator('#run').tap();
    await until(page, () => document.querySelectorAll('#log li.start').length === 1 &&
                            document.querySelectorAll('#log li.end').length <= 1);
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
