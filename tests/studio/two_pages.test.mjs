// Two pages open on the same file stay consistent: what is typed in one, and what is
// touched in the other, shows in both, and the file holds the last of them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, typeText, until } from './harness.mjs';

const text = 'task hop {\n  forward until movedBy(0.5) @(1, 1, 0) seen { clear(front) }\n}\n';

test('TwoPagesStayConsistent', { timeout: 60000 }, async () => {
  const studio = await startStudio('shared', text);
  const browser = await startBrowser();
  try {
    const a = await browser.page(studio.address);
    const b = await browser.page(studio.address);
    const typed = text.replace('movedBy(0.5)', 'movedBy(0.75)');
    await typeText(a, typed);
    await until(b, (t) => document.querySelector('#text').value === t, typed);
    await until(b, () => window.studio.good.tasks[0].steps[0].guard[0] === 'movedBy(0.75)');

    const at = await onMap(b, 1, 1);
    await b.touchscreen.tap(at.x, at.y);
    await b.locator('#seen button', { hasText: 'clear(front)' }).tap();
    const chosen = typed.replace('movedBy(0.75) @(1, 1, 0) seen { clear(front) }', 'movedBy(0.75) and clear(front) @(1, 1, 0)');
    await until(a, (t) => document.querySelector('#text').value === t, chosen);
    assert.equal(studio.text(), chosen);
    assert.equal(await a.evaluate(() => window.studio.state.document.version),
                 await b.evaluate(() => window.studio.state.document.version));
    await keep(a, 'two_pages_a');
    await keep(b, 'two_pages_b');
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
