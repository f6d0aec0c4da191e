// Teach motion by touch: while demonstrating, a finger held on ▲ drives the robot ahead
// and one held on ⟲ turns it, each press a motor state recorded; the compiled task has
// the run and the turn, and replayed ends where the demonstration did. Outside a
// demonstration the arrow keys drive it too, and the robot stops when the key is let go;
// so does the joystick, pushed up, swung round to the left, and let go.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, until, stopDemonstrating, holdByTouch } from './harness.mjs';

test('HoldToDrive', { timeout: 90000 }, async () => {
  const studio = await startStudio('held', '# taught by holding\n');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    const cdp = await browser.context.newCDPSession(page);
    assert.match(await page.locator('#tasks').textContent(), /^No tasks yet: press Demonstrate/);
    assert.equal(await page.locator('#diagnostics').textContent(), 'No tasks yet: press Demonstrate to teach one, or type one here.');
    await page.locator('#demo').tap();
    await until(page, () => window.studio.mode === 'demonstrating');
    assert.match(await page.locator('#said').textContent(),
                 /^demonstrating into demo_1\.json: tap the floor or hold the drive buttons/);
    // The robot starts at (0, 0) facing 90 degrees: ahead is +y.
    await holdByTouch(page, cdp, 'forward', () => window.studio.robot.pose.y > 0.5);
    // Let go, it comes to rest: it goes no farther than its braking takes it.
    const stoppedAt = await page.evaluate(() => window.studio.robot.pose.y);
    await holdByTouch(page, cdp, 'turn_left', () => window.studio.robot.pose.a > 150);
    const turned = await page.evaluate(() => window.studio.robot.pose);
    assert.ok(turned.y < stoppedAt + 0.2, `ran on to ${turned.y} after let go at ${stoppedAt}`);
    await keep(page, 'held_to_drive');

    await stopDemonstrating(page);
    const text = await page.locator('#text').inputValue();
    assert.match(text, /task demo_1 from "demo_1\.json" \{\n/);
    assert.match(text, /\n {2}forward until movedBy\(0\.[5-9]\d\)/, text);
    assert.match(text, /\n {2}turn_left until turnedBy\(\d+\)/, text);
    assert.doesNotMatch(text, /achieve at\(/, text);

    // Replayed from where it was shown, the run and the turn end where the demonstration did.
    await page.locator('#run').tap();
    await until(page, () => window.studio.mode === 'idle' && /^completed/.test(window.studio.state.outcome || ''),
                undefined, 30000);
    const replayed = await page.evaluate(() => window.studio.robot.pose);
    assert.ok(Math.hypot(replayed.x - turned.x, replayed.y - turned.y) < 0.15, `${JSON.stringify(replayed)} vs ${JSON.stringify(turned)}`);
    assert.ok(Math.abs(replayed.a - turned.a) < 15, `${JSON.stringify(replayed)} vs ${JSON.stringify(turned)}`);

    // Outside a demonstration: the down arrow key held drives it back, let go it stops.
    const before = await page.evaluate(() => window.studio.robot.pose);
    await page.locator('#map').click({ position: { x: 5, y: 5 }, trial: true });
    await page.keyboard.down('ArrowDown');
    await until(page, () => window.studio.mode === 'running');
    await until(page, (b) => {
      const p = window.studio.robot.pose;
      return Math.hypot(p.x - b.x, p.y - b.y) > 0.2;
    }, before, 30000);
    await page.keyboard.up('ArrowDown');
    await until(page, () => window.studio.mode === 'idle' && /^let go of backward/.test(window.studio.state.outcome || ''));

    // The joystick: pushed up it drives ahead, swung round to the left it turns left, and
    // let go the robot stops.
    const ring = await page.locator('#joystick').boundingBox();
    const centre = { x: ring.x + ring.width / 2, y: ring.y + ring.height / 2 }, r = ring.width / 2;
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: centre.x, y: centre.y - 0.8 * r }] });
    await until(page, () => window.studio.robot.task === 'forward held');
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: centre.x - 0.8 * r, y: centre.y }] });
    await until(page, () => window.studio.robot.task === 'turn_left held');
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    await until(page, () => window.studio.mode === 'idle' && /^let go of turn_left/.test(window.studio.state.outcome || ''));
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
