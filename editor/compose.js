// Composition in the studio (the paper's Section VI): pick tasks of the file and combine
// them with and / or / loop into a new task; put break conditions and branches on a task,
// or on a block (a loop) of it, and take them off. Every change is an edit sent to
// /api/edit (docs/editing.md): the text is the server's, this page only asks. The
// predicate entry offers what GET /api/predicates lists (the models the session loaded).
const studio = window.studio;
const $ = (id) => document.getElementById(id);

const compose = {
  picked: [],       // task names picked for combining, in the order touched
  predicates: [],   // GET /api/predicates
  objects: [],      // names an object argument may take: the world's objects, 'robot'
  body: '',         // where a new break or branch goes: '' the task's body, else a block's path
  entry: null,      // the predicate being filled in by touch: {name, args: [{name, kind, symbols}], values}
};
studio.compose = compose;

// --- picking and combining ---------------------------------------------------------

// A toggle beside each task of the list: touch to pick it for combining (its number says
// its place in the new task), touch again to put it back.
function decorateTaskList() {
  const names = new Set(studio.good ? studio.good.tasks.map((t) => t.name) : []);
  compose.picked = compose.picked.filter((n) => names.has(n));
  for (const li of document.querySelectorAll('#tasks li[data-task]')) {
    const name = li.dataset.task;
    const at = compose.picked.indexOf(name);
    const pick = studio.button(at >= 0 ? String(at + 1) : '+', () => togglePick(name));
    pick.className = 'pick' + (at >= 0 ? ' picked' : '');
    pick.setAttribute('aria-pressed', at >= 0 ? 'true' : 'false');
    pick.setAttribute('aria-label', `${at >= 0 ? 'Unpick' : 'Pick'} ${name} for combining`);
    li.prepend(pick);
  }
  const n = compose.picked.length;
  $('compose-picked').textContent = n ? compose.picked.join(', ') : 'Touch + beside tasks to pick them.';
  $('combine-and').disabled = $('combine-or').disabled = n < 2;
  $('combine-loop').disabled = n < 1;
}

function togglePick(name) {
  const at = compose.picked.indexOf(name);
  if (at >= 0) compose.picked.splice(at, 1);
  else compose.picked.push(name);
  decorateTaskList.redraw();
}

// A reply in the panel it concerns: its first line (the Session's replies go on with the
// lines changed, which the text beside shows anyway).
function say(id, text, bad) {
  $(id).textContent = bad ? text || '' : (text || '').split('\n')[0];
  $(id).classList.toggle('bad', !!bad);
}

async function combine(how) {
  const name = $('compose-name').value.trim();
  if (!name) return say('compose-message', 'Give the new task a name first.', true);
  const answer = await studio.api('edit', { op: 'combine', how, name, tasks: compose.picked });
  if (answer.error) return say('compose-message', answer.error, true);
  say('compose-message', answer.message);
  compose.picked = [];
  $('compose-name').value = '';
  studio.selectedTask = name;
  studio.selectedStep = null;
  studio.showTasks();
}

for (const how of ['and', 'or', 'loop']) $(`combine-${how}`).addEventListener('click', () => combine(how));

// --- breaks and branches ------------------------------------------------------------

function selectedTask() {
  return studio.good && studio.good.tasks.find((t) => t.name === studio.selectedTask);
}

// The bodies of the task that a break or branch may watch over: its own, and each block's.
function bodiesOf(task) {
  const bodies = [{ path: '', label: `task ${task.name}`, breaks: task.breaks || [], branches: task.branches || [] }];
  for (const s of task.steps)
    if (s.kind === 'block')
      bodies.push({ path: s.path, label: `${s.block || 'block'} (step ${s.path})`, breaks: s.breaks || [], branches: s.branches || [] });
  return bodies;
}

function showWatches() {
  const task = selectedTask();
  $('watch').hidden = !task;
  if (!task) return;
  $('watch-title').textContent = `Breaks and branches of ${task.name}`;
  const bodies = bodiesOf(task);
  if (!bodies.some((b) => b.path === compose.body)) compose.body = '';
  $('watch-where').replaceChildren(...bodies.map((b) => {
    const choice = studio.button(b.label, () => { compose.body = b.path; showWatches(); });
    choice.setAttribute('aria-pressed', b.path === compose.body ? 'true' : 'false');
    choice.classList.toggle('chosen', b.path === compose.body);
    return choice;
  }));
  const items = [];
  for (const b of bodies) {
    const step = b.path ? { step: b.path } : {};
    for (const g of b.breaks)
      items.push(watchItem(`${b.path ? b.label + ': ' : ''}break when ${g}`,
                           { op: 'unbreak', task: task.name, ...step, guard: g }));
    for (const br of b.branches)
      items.push(watchItem(`${b.path ? b.label + ': ' : ''}on ${br.guard} -> ${br.handler}`,
                           { op: 'unbranch', task: task.name, ...step, guard: br.guard }));
  }
  if (!items.length) {
    const none = document.createElement('li');
    none.className = 'none';
    none.textContent = 'None yet.';
    items.push(none);
  }
  $('watch-list').replaceChildren(...items);
  showHandlers(task);
  showSuggestions(task);
}

function watchItem(text, removal) {
  const li = document.createElement('li');
  const label = document.createElement('span');
  label.textContent = text;
  const remove = studio.button('Remove', async () => {
    const answer = await studio.api('edit', removal);
    say('watch-message', answer.error || answer.message, !!answer.error);
  });
  remove.setAttribute('aria-label', `Remove ${text}`);
  li.append(label, remove);
  return li;
}

// The handler of a new branch: one of the file's other tasks (a task handling its own
// condition would call itself).
function showHandlers(task) {
  const select = $('branch-handler');
  const kept = select.value;
  const names = studio.good.tasks.map((t) => t.name).filter((n) => n !== task.name);
  select.replaceChildren(...names.map((n) => Object.assign(document.createElement('option'), { value: n, textContent: n })));
  if (names.includes(kept)) select.value = kept;
  $('branch-add').disabled = names.length === 0;
}

async function addWatch(op, extra) {
  const task = selectedTask();
  const guard = $('watch-guard').value.trim();
  if (!task) return;
  if (!guard) return say('watch-message', 'Say the condition first: touch a predicate, or type one.', true);
  const where = compose.body ? { step: compose.body } : {};
  const answer = await studio.api('edit', { op, task: task.name, ...where, guard, ...extra });
  if (answer.error) return say('watch-message', answer.error, true);
  say('watch-message', answer.message);
  $('watch-guard').value = '';
  compose.entry = null;
  showEntry();
}

$('break-when').addEventListener('click', () => addWatch('break', {}));
$('break-when-not').addEventListener('click', () => addWatch('break', { negate: true }));
$('branch-add').addEventListener('click', () => addWatch('branch', { handler: $('branch-handler').value }));

// --- the predicate entry: a field, the predicates as touch targets, their arguments' words

function entryText(e) {
  return `${e.name}(${e.args.map((a, k) => e.values[k] ?? a.name).join(', ')})`;
}

// The words the next unfilled argument may take: its symbols, or the world's objects.
function wordsFor(arg) {
  if (!arg) return [];
  if (arg.symbols && arg.symbols.length) return arg.symbols;
  if (arg.kind === 'object') return compose.objects;
  return [];
}

// "adjacent(side: direction)": how the predicate is written, from GET /api/predicates.
const signature = (p) => `${p.name}(${p.args.map((a) => `${a.name}: ${a.kind}`).join(', ')})`;

function showEntry() {
  const e = compose.entry;
  const next = e ? e.args.findIndex((a, k) => e.values[k] === undefined) : -1;
  const pred = e && compose.predicates.find((p) => p.name === e.name);
  $('watch-hint').textContent = pred ? `${signature(pred)}: ${pred.summary}` +
    (next >= 0 ? `. Now its ${e.args[next].name}${wordsFor(e.args[next]).length ? '' : ' (type it)'}` : '') : '';
  const words = next >= 0 ? wordsFor(e.args[next]) : [];
  $('watch-words').replaceChildren(...words.map((w) => studio.button(w, () => {
    e.values[next] = w;
    $('watch-guard').value = entryText(e);
    showEntry();
  })));
  if (e && next >= 0 && !words.length) selectArgument(e, next);
}

// Selects the placeholder of argument `k` in the field, so that typing replaces it.
function selectArgument(e, k) {
  const text = $('watch-guard').value;
  const open = text.indexOf('(') + 1;
  const parts = text.slice(open, -1).split(', ');
  const begin = open + parts.slice(0, k).reduce((n, p) => n + p.length + 2, 0);
  const field = $('watch-guard');
  field.focus();
  field.setSelectionRange(begin, begin + (parts[k] || '').length);
}

function showPredicates() {
  $('watch-predicates').replaceChildren(...compose.predicates.map((p) => {
    const b = studio.button(p.name, () => {
      compose.entry = { name: p.name, args: p.args, values: [] };
      $('watch-guard').value = p.args.length ? entryText(compose.entry) : `${p.name}()`;
      showEntry();
    });
    b.title = signature(p);
    return b;
  }));
}

// The atoms the task's steps already wait for or saw: one touch puts one in the field.
function showSuggestions(task) {
  const atoms = new Set();
  for (const s of task.steps) for (const a of [...(s.guard || []), ...(s.seen || [])]) atoms.add(a);
  $('watch-seen').replaceChildren(...[...atoms].filter((a) => !/^(at|movedBy|turnedBy|orientation)\(/.test(a))
    .map((a) => studio.button(a, () => { compose.entry = null; $('watch-guard').value = a; showEntry(); })));
}

$('watch-guard').addEventListener('input', () => { compose.entry = null; showEntry(); });

// --- a goal that was meant as a run: the motor edit ------------------------------------

// A tap compiles to `achieve at(x, y)`: the place. When the user meant the run that
// ended there (a short way forward), the selected step offers to drive instead, in the
// motor state the recording shows for it (GET /api/transitions; forward if it cannot
// say): the `motor` edit, after which the run's movedBy is chosen among what was seen.
async function recordedMotor(task, path) {
  const list = await transitionsOf(task);
  const t = list.find((x) => String(x.step) === path);
  return t && t.from && t.from !== 'neutral' ? t.from : 'forward';
}

// The transitions of the recording a task names (GET /api/transitions), asked once for
// each version of the text; [] when the task has no recording.
const asked = new Map();
function transitionsOf(task) {
  const key = `${task}@${studio.good ? studio.good.version : 0}`;
  if (!asked.has(key)) {
    asked.clear();
    asked.set(key, fetch(`/api/transitions?task=${encodeURIComponent(task)}`)
      .then((r) => (r.ok ? r.json() : { transitions: [] })).then((a) => a.transitions || [], () => []));
  }
  return asked.get(key);
}

let motorShown = '';  // the step the row was made for (task/path@version), so it is asked once
async function showMotorChoice() {
  const row = $('compose-motor');
  const sel = studio.selectedStep;
  const step = sel && studio.good && (studio.good.tasks.find((t) => t.name === sel.task) || { steps: [] }).steps
    .find((s) => s.path === sel.path);
  if (!step || step.kind !== 'achieve' || $('transition').hidden) { row.hidden = true; motorShown = ''; return; }
  const key = `${sel.task}/${sel.path}@${studio.good.version}`;
  if (key === motorShown && !row.hidden) return;
  motorShown = key;
  const motor = await recordedMotor(sel.task, sel.path);
  if (motorShown !== key) return;  // another step was touched meanwhile
  row.replaceChildren(studio.button(`Drive ${motor} instead`, async () => {
    const answer = await studio.api('edit', { op: 'motor', task: sel.task, step: sel.path, motor });
    if (answer.error) say('compose-message', answer.error, true);
  }));
  row.hidden = false;
}

// The row goes at the foot of the transition panel, which studio.js (and capture.js) draw.
function motorRow() {
  if ($('compose-motor')) return;
  const row = document.createElement('div');
  row.className = 'row';
  row.id = 'compose-motor';
  row.hidden = true;
  $('transition').append(row);
}

// --- wiring into the page --------------------------------------------------------------

decorateTaskList.redraw = () => studio.showTasks();
motorRow();
studio.hooks.push(() => { decorateTaskList(); showWatches(); showMotorChoice(); });

async function start() {
  const [predicates, world] = await Promise.all([
    fetch('/api/predicates').then((r) => r.json()), fetch('/api/world').then((r) => r.json())]);
  compose.predicates = predicates.predicates || [];
  compose.objects = ['robot', ...world.objects.map((o) => o.name).filter((n) => n)];
  showPredicates();
  if (studio.good) studio.showTasks();
  document.body.dataset.compose = 'ready';
}

start();
