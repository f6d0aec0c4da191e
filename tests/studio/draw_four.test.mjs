// The paper's trajectory-following example (Section VII-A) by touch: the number "4"
// drawn with the drive buttons while demonstrating (up its stem, a turn, down its
// diagonal, a turn, along its bar), compiled into runs and turns (movedBy, turnedBy:
// a relative trajectory), and replayed from where it was shown, ending where it ended.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, until, stopDemonstrating, holdByTouch } from './harness.mjs';

test('DrawTheFourByTouch', { timeout: 90000 }, async () => {
  const studio = await startStudio('four', '');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    const cdp = await browser.context.newCDPSession(page);
    await page.locator('#demo').tap();
    await until(page, () => window.studio.mode === 'demonstrating');
    // From (0, 0) facing 90 degrees: up the stem, round to face south-west, down the
    // diagonal, round to face east, along the bar.
    await holdByTouch(page, cdp, 'forward', () => window.studio.robot.pose.y > 0.6);
    await holdByTouch(page, cdp, 'turn_left', () => { const a = window.studio.robot.pose.a; return a > -140 && a < -90; });
    await holdByTouch(page, cdp, 'forward', () => window.studio.robot.pose.y < 0.35);
    await holdByTouch(page, cdp, 'turn_left', () => { const a = window.studio.robot.pose.a; return a > -10 && a < 30; });
    await holdByTouch(page, cdp, 'forward', () => window.studio.robot.pose.x > 0.2);
    const shown = await page.evaluate(() => window.studio.robot.pose);
    await keep(page, 'four_drawn');

    await stopDemonstrating(page);
    const text = await page.locator('#text').inputValue();
    const steps = [...text.matchAll(/\n {2}(forward|turn_left) until (movedBy|turnedBy)\(/g)].map((m) => m[1]);
    assert.deepEqual(steps, ['forward', 'turn_left', 'forward', 'turn_left', 'forward'], text);
    assert.doesNotMatch(text, /achieve at\(/, text);

    // Replayed as fast as the studio goes, from where the demonstration began.
    await page.locator('[data-speed="0"]').tap();
    await page.locator('#run').tap();
    await until(page, () => window.studio.mode === 'idle' && /^completed/.test(window.studio.state.outcome || ''),
                undefined, 30000);
    const replayed = await page.evaluate(() => window.studio.robot.pose);
    assert.ok(Math.hypot(replayed.x - shown.x, replayed.y - shown.y) < 0.2, `${JSON.stringify(replayed)} vs ${JSON.stringify(shown)}`);
    await keep(page, 'four_replayed');
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
