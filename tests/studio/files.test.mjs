// Files from the page: touch the file's name, make a new file, save the document under
// another name, and open the first again; nothing outside the folder, nothing overwritten.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { startStudio, startBrowser, keep, until, typeText } from './harness.mjs';

test('OpenNewSaveAs', { timeout: 60000 }, async () => {
  const first = 'task first { forward until movedBy(0.5) }\n';
  const studio = await startStudio('filed', first);
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    const firstName = await page.locator('#file').textContent();
    await page.locator('#file').tap();
    await until(page, () => !document.getElementById('files').hidden && document.querySelectorAll('#file-list li').length === 1);
    await page.locator('#file-name').fill('second');
    await page.locator('#file-new').tap();
    await until(page, () => window.studio.state.file === 'second.task' && window.studio.state.text === '');
    assert.ok(existsSync(join(studio.folder, 'second.task')));
    assert.match(await page.locator('#tasks').textContent(), /^No tasks yet/);
    await typeText(page, 'task second { turn_left until turnedBy(90) }\n');
    await until(page, () => window.studio.state.text.startsWith('task second'));
    await page.locator('#file-name').fill('third.task');
    await page.locator('#file-save-as').tap();
    await until(page, () => window.studio.state.file === 'third.task');
    assert.equal(readFileSync(join(studio.folder, 'third.task'), 'utf8'), 'task second { turn_left until turnedBy(90) }\n');
    // Not over a file that exists: said, and nothing changed.
    await page.locator('#file-name').fill(firstName);
    await page.locator('#file-save-as').tap();
    await until(page, () => /exists already/.test(document.getElementById('files-message').textContent));
    assert.equal(readFileSync(join(studio.folder, firstName), 'utf8'), first);
    await keep(page, 'files');
    await page.locator('#file-list li button', { hasText: firstName }).tap();
    await until(page, (name) => window.studio.state.file === name && window.studio.good.tasks[0].name === 'first', firstName);
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
