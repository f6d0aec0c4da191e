// Put the robot back by touch: taught a run, the robot is carried across the hall by
// dragging it and turned by dragging its arrow; Run plays the taught task from where
// its demonstration began (the robot put there first), unless "Run a taught task from where it was shown" is
// unticked; Reset puts the whole world back, after driving into the crate too.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, until, stopDemonstrating } from './harness.mjs';

// A mouse pressed at world point `from`, moved to `to` in steps, and let go.
async function dragOnMap(page, from, to) {
  const a = await onMap(page, from.x, from.y), b = await onMap(page, to.x, to.y);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  for (let k = 1; k <= 8; ++k) await page.mouse.move(a.x + (b.x - a.x) * k / 8, a.y + (b.y - a.y) * k / 8);
  await page.mouse.up();
}

const pose = (page) => page.evaluate(() => window.studio.robot.pose);

test('CarryAndReplay', { timeout: 90000 }, async () => {
  const studio = await startStudio('carried', '');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    await page.locator('#demo').tap();
    await until(page, () => window.studio.mode === 'demonstrating');
    await page.keyboard.down('ArrowUp');  // the robot starts at (0, 0) facing 90 degrees
    await until(page, () => window.studio.robot.pose.y > 0.4, undefined, 30000);
    await page.keyboard.up('ArrowUp');
    await stopDemonstrating(page);
    assert.match(await page.locator('#text').inputValue(), /forward until movedBy\(/);

    // Carried: dragged by its body to (1, -1), facing as it faced.
    const at = await pose(page);
    await dragOnMap(page, at, { x: 1, y: -1 });
    await until(page, () => Math.hypot(window.studio.robot.pose.x - 1, window.studio.robot.pose.y + 1) < 0.03);
    assert.ok(Math.abs((await pose(page)).a - at.a) < 1, JSON.stringify(await pose(page)));
    // Turned: its arrow's tip dragged round to the east.
    const tip = await page.evaluate(() => {
      const m = window.studio.map, p = m.robot.pose, len = Math.max(24, (m.world.robot.radius + 0.2) * m.view.scale);
      const a = p.a * Math.PI / 180;
      return { x: p.x + Math.cos(a) * len / m.view.scale, y: p.y + Math.sin(a) * len / m.view.scale };
    });
    await dragOnMap(page, tip, { x: 2.5, y: -1 });
    await until(page, () => Math.abs(window.studio.robot.pose.a) < 2 && Math.abs(window.studio.robot.pose.x - 1) < 0.03);
    await keep(page, 'carried_and_turned');

    // Run: from where the demonstration began, (0, 0) facing 90.
    await page.locator('#run').tap();
    await until(page, () => window.studio.mode === 'idle' && /^completed/.test(window.studio.state.outcome || ''),
                undefined, 30000);
    const end = await pose(page);
    assert.ok(Math.abs(end.x) < 0.05 && end.y > 0.3 && end.y < 0.7, JSON.stringify(end));

    // Unticked: from where the robot is.
    await page.locator('#from-start').uncheck();
    const here = await pose(page);
    await page.locator('#run').tap();
    await until(page, (h) => window.studio.mode === 'idle' && window.studio.robot.pose.y > h.y + 0.3, here, 30000);
    const after = await pose(page);
    assert.ok(after.y > here.y + 0.3, `${JSON.stringify(here)} -> ${JSON.stringify(after)}`);

    // Reset: the whole world as its file starts it, the robot at (0, 0) facing 90.
    await page.locator('#reset').tap();
    await until(page, () => /^the world as its file starts it/.test(window.studio.state.outcome || ''));
    const reset = await pose(page);
    assert.ok(Math.hypot(reset.x, reset.y) < 1e-6 && Math.abs(reset.a - 90) < 1e-6, JSON.stringify(reset));

    // Driven into the crate (3.3 m ahead; as fast as the studio goes), then reset: back at
    // the start, and free to drive again.
    await page.locator('[data-speed="0"]').tap();
    await page.keyboard.down('ArrowUp');
    await until(page, () => window.studio.robot.pose.y > 3.0, undefined, 30000);
    await page.keyboard.up('ArrowUp');
    await until(page, () => window.studio.mode === 'idle');
    const crashed = await pose(page);
    assert.ok(crashed.y < 3.2, `stopped by the crate: ${JSON.stringify(crashed)}`);
    await page.locator('#reset').tap();
    await until(page, () => Math.hypot(window.studio.robot.pose.x, window.studio.robot.pose.y) < 1e-6);
    await page.keyboard.down('ArrowUp');
    await until(page, () => window.studio.robot.pose.y > 0.3, undefined, 30000);
    await page.keyboard.up('ArrowUp');
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
