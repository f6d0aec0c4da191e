// At 1024x768 (a small tablet): a step's details come into view when its dot is touched,
// and the text wraps its long lines instead of hiding them past the panel's edge.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, until } from './harness.mjs';

const TEXT = 'task walk {\n' +
  '  forward until movedBy(0.5) @(0, 0.5, 90) guessed seen { at(0, 0.5) clear(front) clear(back) clear(left) clear(right) objectSpotted(target, left) obstacle(front, far) }\n' +
  '  turn_left until turnedBy(90) @(0, 0.5, 180) guessed seen { clear(front) clear(back) }\n}\n';

test('SmallScreen', { timeout: 60000 }, async () => {
  const studio = await startStudio('small', TEXT);
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    await page.setViewportSize({ width: 1024, height: 768 });
    await until(page, () => window.studio.map.dots.length === 2);
    const text = await page.evaluate(() => { const t = document.getElementById('text'); return { scroll: t.scrollWidth, client: t.clientWidth }; });
    assert.ok(text.scroll <= text.client, `the text is ${text.scroll} px wide in ${text.client} px`);
    const at = await onMap(page, 0, 0.5);
    await page.touchscreen.tap(at.x, at.y);
    await until(page, () => !document.getElementById('transition').hidden);
    await until(page, () => {
      const r = document.getElementById('transition').getBoundingClientRect();
      return r.top < window.innerHeight && r.bottom > 0;
    });
    await keep(page, 'small_screen');
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
