// What every browser test needs: `spbd studio` on a free port in a folder of its own,
// and Debian's Chromium, headless, with touch, driven by playwright-core (which never
// downloads a browser of its own).
import { spawn } from 'node:child_process';
import { mkdtempSync, mkdirSync, writeFileSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
export const sourceDir = resolve(here, '../..');
export const spbd = process.env.SPBD_BINARY || join(sourceDir, 'build/interpreter/spbd');
export const artefacts = process.env.SPBD_STUDIO_ARTEFACTS || join(sourceDir, 'build/tests/studio');
const chromiumPath = process.env.SPBD_CHROMIUM || '/usr/bin/chromium';

// Starts the studio on `text` (written to NAME.task in a fresh folder), with `models` (Lua,
// written to models.lua beside it and given as --models) when there are any; resolves
// when it has printed its address.
export async function startStudio(name, text, { models } = {}) {
  const folder = mkdtempSync(join(tmpdir(), 'spbd-studio-'));
  const file = join(folder, `${name}.task`);
  writeFileSync(file, text);
  const extra = [];
  if (models) {
    writeFileSync(join(folder, 'models.lua'), models);
    extra.push('--models', join(folder, 'models.lua'));
  }
  const child = spawn(spbd, ['studio', file, '--port', '0', '--world', join(sourceDir, 'examples/worlds/patrol.world'),
                             '--editor', join(sourceDir, 'editor'), ...extra], { stdio: ['ignore', 'pipe', 'pipe'] });
  let errors = '';
  child.stderr.on('data', (d) => { errors += d; });
  const address = await new Promise((ok, fail) => {
    let out = '';
    const timer = setTimeout(() => fail(new Error(`spbd studio printed no address: ${out} ${errors}`)), 10000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = /(http:\/\/127\.0\.0\.1:\d+\/)/.exec(out);
      if (m) { clearTimeout(timer); ok(m[1]); }
    });
    child.on('exit', (code) => fail(new Error(`spbd studio ended (${code}): ${errors}`)));
  });
  return {
    address, folder, file,
    text: () => readFileSync(file, 'utf8'),
    async stop() {
      child.kill('SIGTERM');
      await new Promise((ok) => { if (child.exitCode !== null) ok(); else child.on('exit', ok); });
      rmSync(folder, { recursive: true, force: true });
    },
  };
}

// Chromium with a fresh profile; pages are phones-sized touch screens unless told otherwise.
export async function startBrowser() {
  const profile = mkdtempSync(join(tmpdir(), 'spbd-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    hasTouch: true,
    viewport: { width: 1280, height: 800 },
  });
  return {
    context,
    async page(address) {
      const page = await context.newPage();
      await page.goto(address);
      await page.waitForSelector('body[data-ready="yes"]', { timeout: 10000 });
      return page;
    },
    async stop() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

// A screenshot kept under build/tests/studio/ as the test's artefact.
export async function keep(page, name) {
  mkdirSync(artefacts, { recursive: true });
  await page.screenshot({ path: join(artefacts, `${name}.png`) });
}

// The page's own idea of where world point (x, y) is on the map, in page pixels.
export async function onMap(page, x, y) {
  const box = await page.locator('#map').boundingBox();
  const s = await page.evaluate(([wx, wy]) => window.studio.map.toScreen(wx, wy), [x, y]);
  return { x: box.x + s.x, y: box.y + s.y };
}

// Types into the text: select all, then the new text, as a person would.
export async function typeText(page, text) {
  await page.locator('#text').click();
  await page.keyboard.press('Control+A');
  await page.keyboard.insertText(text);
}

// Waits until `predicate(window.studio)` holds in the page.
export async function until(page, predicate, arg, timeout = 10000) {
  await page.waitForFunction(predicate, arg, { timeout, polling: 50 });
}

// A finger put down at `from`, moved to `to` in `steps`, and lifted: real touch events
// (Chromium makes the pointer events of them), which playwright's touchscreen lacks.
// `beforeLifting` runs while the finger is still down.
export async function dragByTouch(page, cdp, from, to, steps, beforeLifting = async () => {}) {
  const at = (k) => [{ x: from.x + (to.x - from.x) * k / steps, y: from.y + (to.y - from.y) * k / steps }];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) });
  for (let k = 1; k <= steps; ++k) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(k) });
    await page.waitForTimeout(20);
  }
  await beforeLifting();
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
}

// A finger put down on the drive button for `state`, held until `done` holds on the page,
// and lifted: real touch events, as a tablet makes them (`cdp`: the page's CDP session).
export async function holdByTouch(page, cdp, state, done) {
  const box = await page.locator(`[data-hold="${state}"]`).boundingBox();
  const at = [{ x: box.x + box.width / 2, y: box.y + box.height / 2 }];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at });
  await until(page, (s) => document.querySelector(`[data-hold="${s}"]`).classList.contains('held'), state);
  await until(page, done, undefined, 30000);
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await until(page, (s) => !document.querySelector(`[data-hold="${s}"]`).classList.contains('held'), state);
}

// Compares `actual` with the golden file tests/studio/NAME; SPBD_UPDATE_GOLDENS=1 writes
// it instead (review the diff).
export function expectGolden(name, actual, assertEqual) {
  const golden = join(here, name);
  const update = process.env.SPBD_UPDATE_GOLDENS;
  if (update && update !== '0') { writeFileSync(golden, actual); return; }
  let expected;
  try { expected = readFileSync(golden, 'utf8'); } catch {
    throw new Error(`${golden} is missing; run with SPBD_UPDATE_GOLDENS=1 to create it`);
  }
  assertEqual(actual, expected, `${name} differs (SPBD_UPDATE_GOLDENS=1 rewrites it)`);
}

// How near the robot's drawn trail came to (x, y), in metres.
export async function nearestOnTrail(page, x, y) {
  return page.evaluate(([px, py]) => Math.min(...window.studio.map.trail.map(
    (p) => Math.hypot(p.x - px, p.y - py))), [x, y]);
}

// Ends a demonstration from the page and waits for its task, the file's only one.
export async function stopDemonstrating(page) {
  await page.locator('#demo').tap();
  await until(page, () => window.studio.mode === 'idle' && window.studio.good &&
                          window.studio.good.tasks.length === 1);
}

// The places of the text's `achieve at(x, y)` steps, in order, as [x, y].
export function achievedPlaces(text) {
  return [...text.matchAll(/achieve at\((-?[\d.]+), (-?[\d.]+)\)/g)].map((m) => [Number(m[1]), Number(m[2])]);
}
