// A break from an atom of a step inside a block goes on that block's body (docs/editing.md:
// the block's path), not on the task's; the panel lists the block's breaks with Unbreak.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, until } from './harness.mjs';

const patrol = '# a patrol, by hand\ntask patrol {\n  loop 2 {\n' +
  '    forward until movedBy(0.5) @(0, 0.5, 90) seen { clear(front) adjacent(left) }  # up\n  }\n}\n';

test('BreakOnABlock', { timeout: 60000 }, async () => {
  const studio = await startStudio('patrol', patrol);
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    const at = await onMap(page, 0, 0.5);
    await page.touchscreen.tap(at.x, at.y);
    await page.waitForSelector('#transition-title:has-text("Step 1.1 of patrol")');
    assert.equal(await page.locator('#breaks-label').textContent(), 'Breaks of block 1');
    // movedBy has no step before it to measure from: listed, not drawn; the others drawn.
    await until(page, () => document.querySelector('#shapes').dataset.shapes === '2');
    assert.equal(await page.locator('#transition .atom[data-atom="movedBy(0.5)"]').getAttribute('data-shape'), 'no');

    await page.locator('#seen .atom[data-atom="adjacent(left)"] button.atom-tools').tap();
    await until(page, () => document.querySelector('#shapes g.highlight')?.dataset.atom === 'adjacent(left)');
    await page.locator('#break-this').tap();
    const broken = '  loop 2 {\n    forward until movedBy(0.5) @(0, 0.5, 90) seen { clear(front) adjacent(left) }  # up\n' +
                   '    break when adjacent(left)\n  }\n}\n';
    await until(page, (t) => document.querySelector('#text').value.endsWith(t), broken);
    assert.ok(studio.text().endsWith(broken), studio.text());
    await page.waitForSelector('#breaks .break[data-guard="adjacent(left)"]');
    await keep(page, 'break_on_a_block');

    await page.locator('#breaks .break[data-guard="adjacent(left)"] button').tap();
    await until(page, (t) => document.querySelector('#text').value === t, patrol);
    assert.equal(studio.text(), patrol);
    assert.equal(await page.locator('#breaks .break').count(), 0);
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
