// The task as a picture: its steps and its loop as nested boxes, the loop's break on its
// box; the step that runs is lit during playback, and touching a box selects its step.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, until } from './harness.mjs';

const TEXT = 'task square {\n  loop 4 {\n    forward until movedBy(0.3)\n    turn_left until turnedBy(90)\n  }\n' +
  '  break when adjacent(front)\n}\n';

test('TheTaskAsAPicture', { timeout: 60000 }, async () => {
  const studio = await startStudio('pictured', TEXT);
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    const boxes = () => page.evaluate(() => [...document.querySelectorAll('#structure .box.step')].map((b) => ({
      path: b.dataset.path, head: b.querySelector('.head').textContent, inside: b.parentElement.dataset.path || '' })));
    assert.deepEqual(await boxes(), [
      { path: '1', head: '1. loop', inside: '' },
      { path: '1.1', head: '1. forward', inside: '1' },
      { path: '1.2', head: '2. turn left', inside: '1' },
    ]);
    assert.match(await page.locator('#structure .box.task > .watch.break').textContent(), /^break when adjacent\(front\)$/);
    await page.locator('#run').tap();
    await until(page, () => !!document.querySelector('#structure .box.step.current[data-path="1.2"]'), undefined, 30000);
    await keep(page, 'structure_lit');
    await page.locator('#stop').tap();
    await until(page, () => window.studio.mode === 'idle');
    await page.locator('#structure .box.step[data-path="1.1"]').tap();
    await until(page, () => window.studio.selectedStep && window.studio.selectedStep.path === '1.1' &&
                            !!document.querySelector('#structure .box.step.selected[data-path="1.1"]'));
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
