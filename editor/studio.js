// The studio's page: the overhead view, the .task text beside it, the task list,
// playback and driving. All state lives in the server's session; this page shows it
// and sends what the user touches or types (/api/...), and follows /api/events.
import { MapView } from './map.js';
import { Capture } from './capture.js';
import { drawStructure } from './structure.js';

const $ = (id) => document.getElementById(id);
const TEXT_DELAY_MS = 150;           // typing pauses this long before the text is sent
const DOT_COLOURS = ['#8e24aa', '#3949ab', '#00897b', '#f4511e', '#6d4c41', '#d81b60'];

const studio = {
  state: null,        // the last /api/state (or a POST's answer's state)
  good: null,         // the last document that checked cleanly: the graphics show it
  robot: null,
  selectedTask: null,
  selectedStep: null, // {task, path}
  currentStep: null,  // {line, col} of the step playing now, from the trace
  sending: false,     // a text change is on its way
  dirty: false,       // the textarea holds text the server has not acknowledged
  hooks: [],          // other parts of the page (compose.js) draw after the task list
};
window.studio = studio;  // for the browser tests and the curious

const map = new MapView($('map'), {
  onTap: (p) => drive(p),
  onDot: (d) => { selectStep(d.task, d.path); $('transition').scrollIntoView({ block: 'nearest' }); },
  onDrag: (w) => api('demo/repoint', { index: w.index, x: round2(w.x), y: round2(w.y) }),
  onBend: (w) => api('demo/insert', { before: w.before, x: round2(w.x), y: round2(w.y) }),
  onLeftOut: (d) => capture.restore(d.task, d.number),
  onPlace: (p) => api('place', { x: p.x, y: p.y, a: p.a }),
});
studio.map = map;
const capture = new Capture({ api, map, studio, $ });  // the touched step's predicates: shapes and tools
studio.capture = capture;
map.onView = () => capture.paint();

// --- talking to the server -----------------------------------------------------------

async function api(path, body) {
  const init = body === undefined ? { method: 'POST' } : {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) };
  const res = await fetch('/api/' + path, init);
  const answer = await res.json().catch(() => ({ error: `${res.status} ${res.statusText}` }));
  if (!res.ok) { showStatus(answer.error || `${res.status}`, true); return { error: answer.error, status: res.status, answer }; }
  if (answer.state) show(answer.state);
  return answer;
}

async function refresh() {
  const res = await fetch('/api/state');
  if (res.ok) show(await res.json());
}

// A taught task plays from where its demonstration began (the robot is put there first)
// unless "From its start" is unticked; another from where the robot is.
function runTask(name) {
  const task = studio.good && studio.good.tasks.find((t) => t.name === name);
  return api('run', { task: name, from_start: $('from-start').checked && !!(task && task.recording) });
}

function drive(p) {
  return api('drive', { command: 'goto', values: [round2(p.x), round2(p.y)] });
}

const round2 = (v) => Math.round(v * 100) / 100;

// --- the text ------------------------------------------------------------------------

const textarea = $('text');
let textTimer = null;
textarea.addEventListener('input', () => {
  studio.dirty = true;
  $('saved').textContent = 'editing…';
  paintBackdrop();
  clearTimeout(textTimer);
  textTimer = setTimeout(sendText, TEXT_DELAY_MS);
});
textarea.addEventListener('scroll', () => {
  $('backdrop').scrollTop = textarea.scrollTop;
  $('backdrop').scrollLeft = textarea.scrollLeft;
});

async function sendText() {
  if (studio.sending) { textTimer = setTimeout(sendText, TEXT_DELAY_MS); return; }
  studio.sending = true;
  const text = textarea.value;
  const version = studio.state ? studio.state.document.version : undefined;
  const answer = await api('text', { text, version });
  studio.sending = false;
  if (answer.status === 409) {  // another page changed it first: theirs is shown
    studio.dirty = false;
    await refresh();
    return;
  }
  if (textarea.value === text) studio.dirty = false;
  if (!answer.error && !studio.dirty) $('saved').textContent = 'saved';
  paintBackdrop();  // the marks of the errors of the text just acknowledged
}

// The text's lines, with errors and the step playing now marked behind the textarea.
function paintBackdrop() {
  const lines = textarea.value.split('\n');
  const marks = new Map();
  const doc = studio.state && studio.state.document;
  if (doc && !studio.dirty && !emptyFile())
    for (const d of doc.diagnostics)
      for (let l = d.line; l <= Math.max(d.line, d.end_line); ++l) marks.set(l, d.severity === 'error' ? 'err' : 'warn');
  if (studio.currentStep && !marks.has(studio.currentStep.line)) marks.set(studio.currentStep.line, 'current');
  const esc = (s) => s.replace(/&/g, '&amp;').replace(/</g, '&lt;');
  $('backdrop').innerHTML = lines.map((l, i) => {
    const m = marks.get(i + 1);
    return m ? `<span class="${m}">${esc(l) || ' '}</span>` : esc(l);
  }).join('\n') + '\n';
}

// --- showing the state ---------------------------------------------------------------

function show(state) {
  const another = studio.state && studio.state.file !== state.file;  // a file opened: its own last good
  studio.state = state;
  const doc = state.document;
  if (doc.ok || another) studio.good = doc;
  $('file').textContent = state.file;
  if (!studio.dirty && !studio.sending && textarea.value !== state.text) {
    const at = textarea.selectionStart;
    textarea.value = state.text;
    textarea.selectionStart = textarea.selectionEnd = Math.min(at, state.text.length);
  }
  if (!studio.dirty) $('saved').textContent = 'saved';
  if (state.speed !== undefined) showSpeed(state.speed);
  showDiagnostics(doc);
  paintBackdrop();
  showRobot(state.robot, state.mode, state.outcome);
  showTasks();
}

// A file with no task in it yet (and no error): said in the page's words, not as the
// language's warning.
const emptyFile = () => {
  const doc = studio.state && studio.state.document;
  return !!doc && !doc.tasks.length && !doc.diagnostics.some((d) => d.severity === 'error');
};

function showDiagnostics(doc) {
  const list = $('diagnostics');
  if (emptyFile()) {
    const li = document.createElement('li');
    li.className = 'note';
    li.textContent = 'No tasks yet: press Demonstrate to teach one, or type one here.';
    return list.replaceChildren(li);
  }
  list.replaceChildren(...doc.diagnostics.map((d) => {
    const li = document.createElement('li');
    li.className = d.severity;
    li.textContent = `${d.line}:${d.col}: ${d.severity}: ${d.message}`;
    li.addEventListener('click', () => jumpTo(d.begin));
    return li;
  }));
  if (!doc.ok && studio.good) {
    const li = document.createElement('li');
    li.className = 'warning';
    li.textContent = 'The map and the task list show the last text without errors.';
    list.append(li);
  }
}

function jumpTo(offset) {
  textarea.focus();
  textarea.selectionStart = textarea.selectionEnd = offset;
}

// The tasks and steps of the last good document; the dots of its @(x, y, a) poses.
function showTasks() {
  const doc = studio.good;
  const tasks = doc ? doc.tasks : [];
  if (!tasks.some((t) => t.name === studio.selectedTask)) studio.selectedTask = tasks.length ? tasks[0].name : null;
  $('tasks').replaceChildren(...tasks.map((t) => {
    const li = document.createElement('li');
    li.dataset.task = t.name;
    if (t.name === studio.selectedTask) li.className = 'selected';
    const name = button(t.name + (t.params.length ? `(${t.params.map((p) => p.name).join(', ')})` : ''), () => {
      studio.selectedTask = t.name; showTasks();
    });
    name.className = 'name';
    const run = button('▶ Run', () => runTask(t.name));
    run.setAttribute('aria-label', `Run ${t.name}`);
    li.append(name, run);
    return li;
  }));
  if (!tasks.length && doc) {  // the words of the screen, not of the language
    const empty = document.createElement('li');
    empty.className = 'empty';
    empty.textContent = 'No tasks yet: press Demonstrate, then tap the floor or hold the drive buttons to teach one.';
    $('tasks').append(empty);
  }
  const task = tasks.find((t) => t.name === studio.selectedTask);
  capture.showLeftOut(task, doc ? doc.version : 0);
  const now = studio.currentStep, picked = studio.selectedStep;
  drawStructure($('structure'), task, {
    isCurrent: (s) => !!now && now.line === s.line && now.col === s.col,
    isSelected: (s) => !!picked && picked.task === task.name && picked.path === s.path,
    onSelect: (s) => selectStep(task.name, s.path),
  });
  $('steps-title').textContent = task ? `Steps of ${task.name}` : 'Steps';
  const current = studio.currentStep;
  $('steps').replaceChildren(...(task ? task.steps : []).map((s) => {
    const li = document.createElement('li');
    li.dataset.path = s.path;
    if (current && current.line === s.line && current.col === s.col) li.classList.add('current');
    const sel = studio.selectedStep;
    if (sel && sel.task === task.name && sel.path === s.path) li.classList.add('selected');
    const b = button('', () => selectStep(task.name, s.path));
    if (s.pose) {
      const dot = document.createElement('span');
      dot.className = 'dot';
      dot.style.background = dotColour(task.steps, s);
      b.append(dot);
    }
    b.append(`${s.path}  ${s.text.trim()}`);
    li.append(b);
    return li;
  }));
  $('run').disabled = !task;
  $('run').textContent = task ? `Run ${task.name}` : 'Run';
  showDots();
  showTransition();
  for (const hook of studio.hooks) hook();
}

function dotColour(steps, step) {
  const withPose = steps.filter((s) => s.pose);
  return DOT_COLOURS[withPose.indexOf(step) % DOT_COLOURS.length];
}

function showDots() {
  const doc = studio.good;
  const dots = [];
  for (const t of doc ? doc.tasks : []) {
    if (t.name !== studio.selectedTask) continue;
    const withPose = t.steps.filter((s) => s.pose);
    withPose.forEach((s, k) => dots.push({
      x: s.pose.x, y: s.pose.y, a: s.pose.a, colour: DOT_COLOURS[k % DOT_COLOURS.length],
      label: String(k + 1), key: `${t.name}/${s.path}`, task: t.name, path: s.path }));
  }
  const sel = studio.selectedStep;
  map.setDots(dots, sel ? `${sel.task}/${sel.path}` : null);
}

function findStep(taskName, path) {
  const t = studio.good && studio.good.tasks.find((x) => x.name === taskName);
  return t && t.steps.find((s) => s.path === path);
}

function selectStep(task, path) {
  studio.selectedTask = task;
  studio.selectedStep = { task, path };
  showTasks();
}

// The selected transition: its pose, its guard's atoms and the atoms seen there.
function showTransition() {
  const sel = studio.selectedStep;
  const step = sel && findStep(sel.task, sel.path);
  $('transition').hidden = !step;
  const task = step && studio.good.tasks.find((t) => t.name === sel.task);
  capture.show(task, step);
  if (!step) return;
  $('transition-title').textContent = `Step ${step.path} of ${sel.task}`;
  $('transition-pose').textContent = step.pose ? `@(${step.pose.x}, ${step.pose.y}, ${step.pose.a})` : 'no pose recorded';
}

$('discard').addEventListener('click', async () => {
  const sel = studio.selectedStep;
  if (!sel) return;
  const answer = await api('edit', { op: 'discard', task: sel.task, step: sel.path });
  if (!answer.error) { studio.selectedStep = null; showTasks(); } else capture.error(answer.error);
});
$('close-transition').addEventListener('click', () => { studio.selectedStep = null; showTasks(); });

// What the other parts of the page (compose.js) use.
Object.assign(studio, { api, button, showTasks: () => showTasks() });

function button(text, onClick) {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = text;
  b.addEventListener('click', onClick);
  return b;
}

// --- the robot and playback ----------------------------------------------------------

function showRobot(robot, mode, outcome) {
  studio.robot = robot;
  studio.mode = mode;
  map.setRobot(robot, $('laser').checked);
  const running = mode !== 'idle' && mode !== 'demonstrating';
  $('pause').disabled = !(mode === 'running' || mode === 'stepping');
  $('continue').disabled = mode !== 'paused';
  $('step').disabled = !running;
  $('stop').disabled = !running && mode !== 'demonstrating';
  $('undo').disabled = !(studio.state && studio.state.document.undo);
  $('demo').textContent = mode === 'demonstrating' ? 'Stop demonstrating' : 'Demonstrate';
  $('demo').classList.toggle('recording', mode === 'demonstrating');
  $('run').disabled = mode === 'demonstrating' || !studio.selectedTask;
  const p = robot.pose;
  const where = `t=${robot.time.toFixed(1)} s  (${p.x.toFixed(2)}, ${p.y.toFixed(2)}, ${Math.round(p.a)}°)`;
  const said = running ? `${mode}: ${robot.task || ''}` : (outcome || '').trim();
  showStatus(said, /^(failed|error|timed)/.test(said), where);
}

function showStatus(said, bad, where = '') {
  $('said').textContent = said;
  $('where').textContent = where;
  $('status').classList.toggle('bad', !!bad);
}
$('status').addEventListener('click', () => $('status').classList.toggle('whole'));

// The trace says which step plays: its place in the text (file:line:col).
function follow(trace) {
  let changed = false;
  for (const e of trace) {
    if (e.event === 'step' && e.where) {
      const m = /:(\d+):(\d+)$/.exec(e.where);
      if (m) { studio.currentStep = { line: Number(m[1]), col: Number(m[2]) }; changed = true; }
    }
    if (e.event === 'end') { studio.currentStep = null; changed = true; }
  }
  if (changed) { showTasks(); paintBackdrop(); }
}

// --- files: open another of the folder, a new one, the document under another name -------
async function showFiles() {
  const res = await fetch('/api/files');
  const files = res.ok ? (await res.json()).files : [];
  $('file-list').replaceChildren(...files.map((f) => {
    const li = document.createElement('li');
    if (studio.state && f === studio.state.file) li.className = 'current';
    li.append(button(f, () => openFile({ path: f })));
    return li;
  }));
}

async function openFile(body) {
  const answer = await api('open', body);
  $('files-message').textContent = answer.error || '';
  if (!answer.error) { studio.selectedTask = null; studio.selectedStep = null; showTasks(); showFiles(); }
}

const fileName = () => {
  const name = $('file-name').value.trim();
  return name.endsWith('.task') ? name : name + '.task';
};
$('file').addEventListener('click', () => {
  const open = $('files').hidden;
  $('files').hidden = !open;
  $('file').setAttribute('aria-expanded', String(open));
  if (open) showFiles();
});
$('file-new').addEventListener('click', () => $('file-name').value.trim() && openFile({ path: fileName(), create: true }));
$('file-save-as').addEventListener('click', async () => {
  if (!$('file-name').value.trim()) return;
  const answer = await api('save_as', { path: fileName() });
  $('files-message').textContent = answer.error || '';
  if (!answer.error) showFiles();
});

// --- the log: the last run's trace, a line a touch; the playback speed --------------------
const LOG_KEPT = 300;
function log(trace) {
  const list = $('log');
  for (const e of trace) {
    if (e.event === 'start') list.replaceChildren();  // a new run: its own log
    const li = document.createElement('li');
    li.className = e.event;
    const where = e.pose ? ` (${e.pose[0].toFixed(2)}, ${e.pose[1].toFixed(2)}, ${Math.round(e.pose[2])}°)` : '';
    const b = button(`${Number(e.t).toFixed(1)} s  ${e.text}${where}`, () => {
      if (e.pose) map.mark({ x: e.pose[0], y: e.pose[1], a: e.pose[2] });
    });
    li.append(b);
    list.append(li);
  }
  while (list.children.length > LOG_KEPT) list.firstChild.remove();
  if (trace.length) list.lastChild.scrollIntoView({ block: 'nearest' });
}
studio.log = log;

function showSpeed(speed) {
  for (const b of document.querySelectorAll('[data-speed]')) {
    const chosen = Number(b.dataset.speed) === speed;
    b.classList.toggle('chosen', chosen);
    b.setAttribute('aria-pressed', String(chosen));
  }
}
for (const b of document.querySelectorAll('[data-speed]'))
  b.addEventListener('click', () => api('speed', { speed: Number(b.dataset.speed) }));

function listen() {
  const source = new EventSource('/api/events' + ($('laser').checked ? '?laser=1' : ''));
  source.onmessage = (m) => {
    const e = JSON.parse(m.data);
    follow(e.trace);
    log(e.trace);
    if (studio.state) { studio.state.mode = e.mode; studio.state.outcome = e.outcome; studio.state.robot = e.robot; }
    showRobot(e.robot, e.mode, e.outcome);
    if (studio.state && e.version !== studio.state.document.version && !studio.sending) refresh();
  };
  studio.events = source;
}

// --- the drive buttons ---------------------------------------------------------------
// Held, the robot drives in that motor state; while demonstrating each press is recorded
// as one. The page says "held" again every HOLD_EVERY_MS, each time for HOLD_SECONDS of
// robot time: a page that falls silent (a lost connection, a closed tab) lets the robot
// stop within a second. Each request waits for the one before, so a release never
// overtakes the last "held".
const HOLD_SECONDS = 1.0, HOLD_EVERY_MS = 300;
const KEYS = { ArrowUp: 'forward', ArrowDown: 'backward', ArrowLeft: 'turn_left', ArrowRight: 'turn_right' };
let holding = null;
let holdChain = Promise.resolve();
// (A request that failed, the network gone, must not stop the ones after it.)
const send = (path, body) => (holdChain = holdChain.then(() => api(path, body)).catch(() => {}));

function press(state) {
  if (holding && holding.state === state) return;
  if (holding) letGo();
  const button = document.querySelector(`[data-hold="${state}"]`);
  button.classList.add('held');
  holding = { state, button, timer: setInterval(() => send('hold', { state, seconds: HOLD_SECONDS }), HOLD_EVERY_MS) };
  send('hold', { state, seconds: HOLD_SECONDS });
}

function letGo() {
  if (!holding) return;
  clearInterval(holding.timer);
  holding.button.classList.remove('held');
  holding = null;
  send('release', {});
}
studio.press = press;
studio.letGo = letGo;

for (const b of document.querySelectorAll('[data-hold]')) {
  b.addEventListener('pointerdown', (e) => { e.preventDefault(); b.setPointerCapture(e.pointerId); press(b.dataset.hold); });
  for (const ev of ['pointerup', 'pointercancel', 'lostpointercapture']) b.addEventListener(ev, letGo);
  b.addEventListener('contextmenu', (e) => e.preventDefault());
}
// The joystick: the knob follows the finger within the ring; pushed past a third of the
// way out, it holds the motor state of the nearest of the four directions (up forward,
// down backward, left and right the turns), and changes it as the finger swings round.
const JOYSTICK_DEAD = 1 / 3;
function joystickState(dx, dy) {  // dx right, dy up, as fractions of the ring's radius
  if (Math.hypot(dx, dy) < JOYSTICK_DEAD) return null;
  if (Math.abs(dy) >= Math.abs(dx)) return dy > 0 ? 'forward' : 'backward';
  return dx > 0 ? 'turn_right' : 'turn_left';
}
studio.joystickState = joystickState;
{
  const ring = $('joystick'), knob = $('knob');
  const follow = (e) => {
    const r = ring.getBoundingClientRect(), radius = r.width / 2;
    let dx = (e.clientX - r.left - radius) / radius, dy = -(e.clientY - r.top - radius) / radius;
    const far = Math.hypot(dx, dy);
    if (far > 1) dx /= far, dy /= far;
    knob.style.transform = `translate(${dx * (radius - 24)}px, ${-dy * (radius - 24)}px)`;
    const state = joystickState(dx, dy);
    if (state) press(state);
    else letGo();
    ring.classList.toggle('held', !!state);
  };
  const end = () => {
    knob.style.transform = '';
    ring.classList.remove('held');
    letGo();
  };
  ring.addEventListener('pointerdown', (e) => { e.preventDefault(); ring.setPointerCapture(e.pointerId); follow(e); });
  ring.addEventListener('pointermove', (e) => { if (ring.hasPointerCapture(e.pointerId)) follow(e); });
  for (const ev of ['pointerup', 'pointercancel', 'lostpointercapture']) ring.addEventListener(ev, end);
}

const typing = (e) => /^(INPUT|TEXTAREA|SELECT)$/.test(e.target.tagName);
document.addEventListener('keydown', (e) => {
  if (!KEYS[e.key] || typing(e)) return;
  e.preventDefault();
  press(KEYS[e.key]);
});
document.addEventListener('keyup', (e) => { if (holding && KEYS[e.key] === holding.state) letGo(); });
window.addEventListener('blur', letGo);
document.addEventListener('visibilitychange', () => { if (document.hidden) letGo(); });

// Demonstrate: start recording (taps then make the robot's path); again: stop, compile
// the recording into a new task of the text, and show its transitions' dots.
$('demo').addEventListener('click', async () => {
  if (studio.mode !== 'demonstrating') return api('demo/start', {});
  const stopped = await api('demo/stop', {});
  if (stopped.error) return;
  const before = new Set(studio.good ? studio.good.tasks.map((t) => t.name) : []);
  const compiled = await api('demo/compile', {});
  if (compiled.error) return;
  const added = studio.good.tasks.find((t) => !before.has(t.name));
  if (added) { studio.selectedTask = added.name; studio.selectedStep = null; showTasks(); }
});

$('laser').addEventListener('change', () => { studio.events.close(); listen(); });
$('run').addEventListener('click', () => studio.selectedTask && runTask(studio.selectedTask));
for (const what of ['pause', 'continue', 'step', 'stop', 'undo']) $(what).addEventListener('click', () => api(what));
$('fit').addEventListener('click', () => map.fit());
$('reset').addEventListener('click', () => api('reset', {}));

async function start() {
  const world = await (await fetch('/api/world')).json();
  map.setWorld(world);
  await capture.start();
  await refresh();
  map.fit();
  listen();
  document.body.dataset.ready = 'yes';
}

start();
