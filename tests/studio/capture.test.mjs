// Intention capture by touch: demonstrate a short path by taps, open a step, and say what
// was meant: new arguments, a predicate that was not observed, a break, a parameter,
// a step discarded and restored. After each, the text holds what docs/editing.md says,
// and the step's atoms are drawn on the map, one shape each; the final text is compared
// with capture.golden.task (the robot's measured numbers normalised).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startStudio, startBrowser, keep, onMap, until, expectGolden, stopDemonstrating } from './harness.mjs';

const TAPS = [[0, 0.8], [0.6, 0.8]];

// The measured numbers (poses, what was seen, the angle a turn was guessed to be) vary
// with the robot's timing: each number inside @(...), seen { ... } and turnedBy(...)
// becomes #.
function normalised(text) {
  const hide = (m) => m.replace(/-?\d+(\.\d+)?/g, '#');
  return text.replace(/@\([^)]*\)/g, hide).replace(/seen \{[^}]*\}/g, hide).replace(/turnedBy\([^)]*\)/g, hide);
}

// The text, once the page shows a text for which `holds` is true.
async function textWhen(page, holds) {
  await until(page, (src) => new Function('t', `return (${src})(t)`)(document.querySelector('#text').value), holds.toString());
  return page.locator('#text').inputValue();
}

// The atoms listed for the open step, and the shapes on the map: one per atom that has one.
async function shapesMatchAtoms(page) {
  const [listed, drawn] = await page.evaluate(() => [
    [...document.querySelectorAll('#transition .atom')].map((d) => [d.dataset.atom, d.dataset.shape]),
    [...document.querySelectorAll('#shapes g[data-atom]')].map((g) => g.dataset.atom)]);
  const withShape = listed.filter(([, s]) => s === 'yes').map(([a]) => a);
  assert.deepEqual([...drawn].sort(), [...withShape].sort(), JSON.stringify(listed));
  return { listed, drawn };
}

test('CaptureIntentions', { timeout: 90000 }, async () => {
  const studio = await startStudio('capture', '# taught by pointing, then told what was meant\n');
  const browser = await startBrowser();
  try {
    const page = await browser.page(studio.address);
    await page.locator('#demo').tap();
    await until(page, () => window.studio.mode === 'demonstrating');
    for (const [x, y] of TAPS) {
      const at = await onMap(page, x, y);
      await page.touchscreen.tap(at.x, at.y);
    }
    await until(page, () => (window.studio.robot.waypoints || []).length > 0);
    await until(page, () => window.studio.robot.waypoints.length === 0 && window.studio.robot.time > 2, undefined, 40000);
    await stopDemonstrating(page);
    let text = await page.locator('#text').inputValue();
    assert.match(text, /task demo_1 from "demo_1\.json" \{\n  achieve at\(/, text);

    // Touch the first dot: its atoms are listed and drawn, the guard solid, the seen dashed.
    const first = await page.evaluate(() => window.studio.map.dots[0]);
    const dot = await onMap(page, first.x, first.y);
    await page.touchscreen.tap(dot.x, dot.y);
    await page.waitForSelector('#transition:not([hidden])');
    await until(page, () => Number(document.querySelector('#shapes').dataset.shapes) > 0);
    const { listed, drawn } = await shapesMatchAtoms(page);
    assert.ok(listed.length >= 4, JSON.stringify(listed));
    for (const [atom, shape] of listed)  // every standard predicate seen on this path has a shape
      assert.equal(shape, 'yes', `${atom} has no shape`);
    assert.equal(drawn.length, listed.length);
    assert.equal(await page.locator('#shapes g.chosen[data-predicate="at"]').count(), 1);
    assert.ok(await page.locator('#shapes g.seen').count() >= 3);
    // The shapes follow the map's zoom: closer in, the ring of at() is twice as wide.
    const ring = () => page.evaluate(() => Number(document.querySelector('#shapes g[data-predicate="at"] circle').getAttribute('r')));
    const before = await ring();
    await page.evaluate(([x, y]) => {
      const m = window.studio.map;
      m.view.scale *= 2; m.view.x = x; m.view.y = y; m.draw();
    }, [first.x, first.y]);
    assert.ok(Math.abs(await ring() - 2 * before) < 0.2, `${before} -> ${await ring()}`);
    await page.evaluate(() => { const m = window.studio.map; m.view.scale *= 2; m.draw(); });
    await keep(page, 'capture_shapes');

    // Touching an atom's ✎ highlights its shape and opens its tools.
    // Each atom is said as its model's sentence, the atom as written beneath it.
    assert.equal(await page.locator('#seen .atom[data-atom="clear(front)"] .sentence').textContent(), 'nothing close in front');
    assert.equal(await page.locator('#seen .atom[data-atom="clear(front)"] .written').textContent(), 'clear(front)');
    const clear = page.locator('#seen .atom[data-atom="clear(front)"] button.atom-tools');
    await clear.tap();
    await until(page, () => document.querySelector('#shapes g.highlight')?.dataset.atom === 'clear(front)');

    // Edit an argument: the guard's at(...), to (0.1, 0.9).
    await page.locator('#chosen .atom button.atom-tools').first().tap();
    await page.locator('#arg-0').fill('0.1');
    await page.locator('#arg-1').fill('0.9');
    await page.locator('#set-args').tap();
    text = await textWhen(page, (t) => t.includes('achieve at(0.1, 0.9) @('));
    assert.doesNotMatch(text.split('\n')[3], /guessed/, 'set_args in the guard removes guessed');
    await shapesMatchAtoms(page);

    // An achieve has no guard to add to: the server's error (file:line:col) is shown in
    // the panel, and what was picked stays.
    await page.locator('#add-name').selectOption('adjacent');
    await page.locator('#add-arg-0').selectOption('back');
    await page.locator('#add-atom').tap();
    await until(page, () => !document.querySelector('#capture-error').hidden);
    assert.match(await page.locator('#capture-error').textContent(), /capture\.task:4:3: error: step 1 of 'demo_1' is not a motor step/);
    assert.equal(await page.locator('#add-name').inputValue(), 'adjacent', 'what was picked stays');
    assert.equal(await page.locator('#add-arg-0').inputValue(), 'back');

    // Break when clear(back): on the task's body, after its last step; Unbreak takes it away.
    await page.locator('#seen .atom[data-atom="clear(back)"] button.atom-tools').tap();
    await page.locator('#break-this').tap();
    text = await textWhen(page, (t) => /\n  break when clear\(back\)\n\}\n$/.test(t));
    assert.ok(await page.locator('#capture-error').isHidden(), 'the error goes with the next edit');
    await page.locator('#breaks .break[data-guard="clear(back)"] button').tap();
    text = await textWhen(page, (t) => !t.includes('break when'));
    assert.equal(await page.locator('#breaks .break').count(), 0);

    // Break when not clear(front).
    await page.locator('#seen .atom[data-atom="clear(front)"] button.atom-tools').tap();
    await page.locator('#break-not-this').tap();
    text = await textWhen(page, (t) => /\n  break when not clear\(front\)\n\}\n$/.test(t));
    await page.waitForSelector('#breaks .break[data-guard="not clear(front)"]');

    // Make the at's x a parameter, named in a text field.
    await page.locator('#chosen .atom[data-atom="at(0.1, 0.9)"] button.atom-tools').tap();
    await page.locator('#param-name').fill('spot_x');
    await page.locator('#param-arg').selectOption('1');
    await page.locator('#make-param').tap();
    text = await textWhen(page, (t) => t.includes('task demo_1(spot_x = 0.1) from "demo_1.json" {') &&
                                       t.includes('achieve at(spot_x, 0.9) @('));
    // The parameter's default places the ring still.
    await until(page, () => !!document.querySelector('#shapes g.chosen[data-atom="at(spot_x, 0.9)"]'));
    await shapesMatchAtoms(page);
    await keep(page, 'capture_edited');

    // Discard the second step; the transitions left out list it, and Restore puts it back.
    await page.locator('#steps li[data-path="2"] button').tap();
    await page.waitForSelector('#transition-title:has-text("Step 2 of demo_1")');
    await page.locator('#discard').tap();
    text = await textWhen(page, (t) => !t.includes('achieve at(0.6'));
    assert.equal(await page.locator('#steps li').count(), 1);
    const back = page.locator('#left-out-list li[data-to="neutral"] button').last();
    await back.waitFor();
    await back.tap();
    text = await textWhen(page, (t) => t.includes('achieve at(0.6'));
    await until(page, () => document.querySelectorAll('#steps li').length === 2 && window.studio.map.dots.length === 2);

    // Restore the turn between them too (compile left it out): a motor step, between the two.
    const turn = page.locator('#left-out-list li[data-to="forward"] button', { hasText: /^restore: turn (left|right) \(at \d+\.\d s\)$/ }).first();
    await turn.waitFor();
    await turn.tap();
    await until(page, () => document.querySelectorAll('#steps li').length === 3);
    text = await page.locator('#text').inputValue();
    assert.match(text.split('\n')[4], /^  turn_(left|right) until turnedBy\(/, text);
    await keep(page, 'capture_restored');

    // Add a predicate that was not observed to the turn's guard: adjacent(back).
    await page.locator('#steps li[data-path="2"] button').tap();
    await page.waitForSelector('#transition-title:has-text("Step 2 of demo_1")');
    await page.locator('#add-name').selectOption('adjacent');
    await page.locator('#add-arg-0').selectOption('back');
    await page.locator('#add-atom').tap();
    text = await textWhen(page, (t) => /\n  turn_(left|right) until turnedBy\([\d.]+\) and adjacent\(back\) @\(/.test(t));
    await until(page, () => !!document.querySelector('#shapes g.chosen[data-atom="adjacent(back)"]'));
    await shapesMatchAtoms(page);
    await keep(page, 'capture_added');

    assert.equal(studio.text(), text, 'the file holds what the page shows');
    expectGolden('capture.golden.task', normalised(text), assert.equal);
  } finally {
    await browser.stop();
    await studio.stop();
  }
});
