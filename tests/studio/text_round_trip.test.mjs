// Text -> graphics -> text: a pose typed in the text moves its dot on the map at once;
// while the text has errors they show inline and the map keeps the last good text;
// touching the dot and one of its seen predicates chooses it, in the text and the file.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, typeText, until } from './harness.mjs';

const hop = (pose) => `# a hop, demonstrated\ntask hop {\n  forward until movedBy(0.5) @(${pose}) seen { clear(front) }  # the hop\n}\n`;

test('TextToGraphicsToText', { timeout: 60000 }, async () => {
  const studio = await startStudio('hop', hop('1, 2, 0'));
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    const dot = () => page.evaluate(() => window.studio.map.dots.map((d) => [d.x, d.y, d.a]));
    assert.deepEqual(await dot(), [[1, 2, 0]]);

    await typeText(page, hop('2, 1, 90'));
    await until(page, () => window.studio.map.dots.length === 1 && window.studio.map.dots[0].x === 2);
    assert.deepEqual(await dot(), [[2, 1, 90]]);
    assert.equal(studio.text(), hop('2, 1, 90'));

    // Broken: the error is shown inline and listed; the dot stays where the good text put it.
    await typeText(page, hop('2, 1, 90').replace('movedBy(0.5)', 'movedBy(0.5'));
    await until(page, () => document.querySelectorAll('#diagnostics li.error').length > 0);
    assert.match(await page.locator('#diagnostics li.error').first().textContent(), /^3:\d+: error: /);
    assert.equal(await page.locator('#backdrop .err').count() > 0, true);
    assert.deepEqual(await dot(), [[2, 1, 90]]);
    await keep(page, 'text_with_an_error');

    await typeText(page, hop('3, 0.5, 180'));
    await until(page, () => window.studio.map.dots[0].x === 3 && !document.querySelector('#diagnostics li'));

    // Graphics -> text: touch the dot, then the predicate seen there.
    const at = await onMap(page, 3, 0.5);
    await page.touchscreen.tap(at.x, at.y);
    await page.waitForSelector('#transition:not([hidden])');
    assert.equal(await page.locator('#transition-pose').textContent(), '@(3, 0.5, 180)');
    await page.locator('#seen button', { hasText: 'clear(front)' }).tap();
    const chosen = '  forward until movedBy(0.5) and clear(front) @(3, 0.5, 180)  # the hop\n';
    await until(page, (line) => document.querySelector('#text').value.includes(line), chosen);
    assert.ok(studio.text().includes(chosen), studio.text());
    assert.equal(await page.locator('#chosen button.atom-name').count(), 2);
    await keep(page, 'transition_chosen');
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
