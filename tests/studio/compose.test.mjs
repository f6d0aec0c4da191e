// Composition by touch: pick tasks in the list, combine them with and / or under a new
// name (a refusal, a name taken or a task that needs an argument, is shown and changes
// nothing); then a break when not, on the task's loop, and a branch to another task, each
// listed and taken off again; the new task runs.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, until } from './harness.mjs';

const TASKS = `# three tasks to compose
task hop { forward until movedBy(0.3) }

task spin { turn_left until turnedBy(90) }

task side(d) { forward until movedBy(d) }
`;

const pick = (page, name) => page.locator(`#tasks li[data-task="${name}"] button.pick`).tap();
const named = async (page, name) => {
  await page.locator('#compose-name').fill(name);
};
const hasTask = (name) => window.studio.good && window.studio.good.tasks.some((t) => t.name === name);

test('ComposeTasks', { timeout: 60000 }, async () => {
  const studio = await startStudio('composed', TASKS);
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    await until(page, () => document.body.dataset.compose === 'ready');
    assert.equal(await page.locator('#combine-and').isDisabled(), true, 'and needs two tasks');

    // Picked in the order touched: spin, then hop.
    await pick(page, 'spin');
    await pick(page, 'hop');
    assert.deepEqual(await page.evaluate(() => window.studio.compose.picked), ['spin', 'hop']);
    assert.equal(await page.locator('#tasks li[data-task="spin"] button.pick').textContent(), '1');
    assert.equal(await page.locator('#tasks li[data-task="hop"] button.pick').getAttribute('aria-pressed'), 'true');
    const small = await page.locator('#tasks li[data-task="hop"] button.pick').boundingBox();
    assert.ok(small.width >= 44 && small.height >= 44, JSON.stringify(small));

    // A name taken: refused, shown, nothing changed.
    await named(page, 'hop');
    await page.locator('#combine-and').tap();
    await until(page, () => /already a task 'hop'/.test(document.querySelector('#compose-message').textContent));
    assert.equal(studio.text(), TASKS);
    await keep(page, 'compose_refused');

    await named(page, 'spin_then_hop');
    await page.locator('#combine-and').tap();
    await until(page, hasTask, 'spin_then_hop');
    assert.match(studio.text(), /\ntask spin_then_hop \{\n  spin\n  hop\n\}\n/);
    assert.equal(await page.evaluate(() => window.studio.selectedTask), 'spin_then_hop');
    assert.deepEqual(await page.evaluate(() => window.studio.compose.picked), [], 'the picks are put back');

    // A task that needs an argument cannot be called without one.
    const before = studio.text();
    await pick(page, 'side');
    await named(page, 'sides');
    await page.locator('#combine-loop').tap();
    await until(page, () => /needs a value for 'd'/.test(document.querySelector('#compose-message').textContent));
    assert.equal(studio.text(), before);
    await pick(page, 'side');  // put back

    // or, then a loop of it to watch over.
    await pick(page, 'hop');
    await pick(page, 'spin');
    await named(page, 'either');
    await page.locator('#combine-or').tap();
    await until(page, hasTask, 'either');
    assert.match(studio.text(), /\ntask either \{\n  or \{\n    hop\n    spin\n  \}\n\}\n/);
    await pick(page, 'either');
    await named(page, 'again');
    await page.locator('#combine-loop').tap();
    await until(page, hasTask, 'again');

    // break when not clear(front), on the loop: built by touch.
    await page.locator('#watch-where button', { hasText: 'loop (step 1)' }).tap();
    await page.locator('#watch-predicates button', { hasText: /^clear$/ }).tap();
    assert.equal(await page.locator('#watch-guard').inputValue(), 'clear(side)');
    assert.match(await page.locator('#watch-hint').textContent(), /^clear\(side: direction\): .+\. Now its side$/);
    await page.locator('#watch-words button', { hasText: /^front$/ }).tap();
    await page.locator('#break-when-not').tap();
    await until(page, () => window.studio.good.tasks.find((t) => t.name === 'again').steps[0].breaks.length === 1);
    assert.match(studio.text(), /\n  loop \{\n    either\n    break when not clear\(front\)\n  \}\n/);
    // A branch on the task's own body, to another task, with a condition it saw typed in.
    await page.locator('#watch-where button', { hasText: 'task again' }).tap();
    await page.locator('#watch-guard').fill('adjacent(back)');
    await page.locator('#branch-handler').selectOption('hop');
    await page.locator('#branch-add').tap();
    await until(page, () => window.studio.good.tasks.find((t) => t.name === 'again').branches.length === 1);
    assert.match(studio.text(), /\n  on adjacent\(back\) -> hop\n\}\n/);
    const listed = await page.locator('#watch-list li span').allTextContents();
    assert.deepEqual(listed, ['on adjacent(back) -> hop', 'loop (step 1): break when not clear(front)']);
    await keep(page, 'composed_and_watched');

    // Taken off again, one touch each.
    await page.locator('#watch-list li', { hasText: 'on adjacent(back)' }).locator('button').tap();
    await until(page, () => window.studio.good.tasks.find((t) => t.name === 'again').branches.length === 0);
    await page.locator('#watch-list li', { hasText: 'break when not' }).locator('button').tap();
    await until(page, () => window.studio.good.tasks.find((t) => t.name === 'again').steps[0].breaks.length === 0);
    assert.doesNotMatch(studio.text(), /break when|on adjacent/);

    // The composed task plays: spin, then hop.
    await page.locator('#tasks li[data-task="spin_then_hop"] button.name').tap();
    await page.locator('#run').tap();
    await until(page, () => window.studio.mode === 'idle' && /^completed/.test(window.studio.state.outcome || ''),
                undefined, 30000);
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
