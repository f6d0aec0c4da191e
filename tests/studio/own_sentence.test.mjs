// A user's own predicate model says its atom in its own words: the step's guard is shown
// as the sentence its describe() gives, the atom as written beneath it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, until } from './harness.mjs';

const MODELS = `
model "charging" {
  signature = "charging(level: distance)",
  test = function(args, frame, ctx, p) return false end,
  describe = function(args, p) return "charged to " .. words_number(args[1] * 100) .. " %" end,
}
`;
const TEXT = 'task wait_for_power {\n  neutral until charging(0.8) @(1, 1, 90) seen { clear(front) }\n}\n';

test('ASentenceFromAUsersOwnModel', { timeout: 60000 }, async () => {
  const studio = await startStudio('powered', TEXT, { models: MODELS });
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    await until(page, () => window.studio.map.dots.length === 1);
    const at = await onMap(page, 1, 1);
    await page.touchscreen.tap(at.x, at.y);
    await until(page, () => !document.getElementById('transition').hidden);
    const atom = page.locator('#chosen .atom[data-atom="charging(0.8)"]');
    assert.equal(await atom.locator('.sentence').textContent(), 'charged to 80 %');
    assert.equal(await atom.locator('.written').textContent(), 'charging(0.8)');
    assert.equal(await page.locator('#seen .atom[data-atom="clear(front)"] .sentence').textContent(), 'nothing close in front');
    await keep(page, 'own_sentence');
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
