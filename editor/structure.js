// The task as a picture: its steps as boxes in order, a block (loop, or, in order) as a
// box holding its steps, breaks and branches on the box they watch over; the step that
// runs lit, a touch selects a step. Drawn from the document's task (session JSON), no
// logic of its own.

const MOTION_WORDS = { forward: 'forward', backward: 'backward', turn_left: 'turn left', turn_right: 'turn right',
                       neutral: 'wait' };
const BLOCK_WORDS = { loop: 'loop', or: 'the first that succeeds (or)', sequence: 'in order' };

// The step as written, without its pose, `guessed` and what was seen there.
function written(step) {
  return step.text.split(' @(')[0].replace(/ guessed$/, '').replace(/\s*\{$/, '');
}

function title(step) {
  if (step.kind === 'motor') return MOTION_WORDS[step.motor] || step.motor;
  if (step.kind === 'achieve') return 'reach';
  if (step.kind === 'call') return `run ${step.name}`;
  if (step.kind === 'command') return step.name;
  return BLOCK_WORDS[step.block] || 'block';
}

// The watches (breaks and branches) of a task or a block, as chips.
function watches(owner) {
  const out = [];
  for (const b of owner.breaks || []) out.push(chip(`break when ${b}`, 'break'));
  for (const b of owner.branches || []) out.push(chip(`on ${b.guard} → ${b.handler}`, 'branch'));
  return out;
}

function chip(text, kind) {
  const span = document.createElement('span');
  span.className = `watch ${kind}`;
  span.textContent = text;
  return span;
}

// Draws `task` into `container`. `isCurrent(step)` and `isSelected(step)` say which to
// light; `onSelect(step)` is called when one is touched.
export function drawStructure(container, task, { isCurrent, isSelected, onSelect }) {
  container.replaceChildren();
  if (!task) return;
  const root = document.createElement('div');
  root.className = 'box task';
  const head = document.createElement('div');
  head.className = 'head';
  head.textContent = `task ${task.name}`;
  root.append(head, ...watches(task));
  const boxes = new Map([['', root]]);
  for (const step of task.steps) {
    const parent = step.path.includes('.') ? step.path.slice(0, step.path.lastIndexOf('.')) : '';
    const box = document.createElement('div');  // not a button: a block's box holds its steps' boxes
    box.setAttribute('role', 'button');
    box.tabIndex = 0;
    box.className = `box step ${step.kind}`;
    box.dataset.path = step.path;
    if (isCurrent(step)) box.classList.add('current');
    if (isSelected(step)) box.classList.add('selected');
    const name = document.createElement('span');
    name.className = 'head';
    name.textContent = `${step.path.split('.').pop()}. ${title(step)}`;
    const detail = document.createElement('span');
    detail.className = 'detail';
    detail.textContent = step.kind === 'block' ? written(step).replace(/\{.*$/, '').trim() : written(step);
    const sentences = Object.values(step.sentences || {}).slice(0, step.guard.length);
    if (sentences.length) detail.title = sentences.join('; ');
    box.append(name, detail, ...watches(step));
    box.addEventListener('click', (e) => { e.stopPropagation(); onSelect(step); });
    box.addEventListener('keydown', (e) => { if (e.key === 'Enter') { e.stopPropagation(); onSelect(step); } });
    (boxes.get(parent) || root).append(box);
    if (step.kind === 'block') boxes.set(step.path, box);
  }
  container.append(root);
}
