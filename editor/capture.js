// Intention capture on the map (the paper, Section VI): the touched step's predicates
// drawn as shapes where they mean something, in the step's pose, and the tools that say
// what the user meant, each an edit of the text (POST /api/edit, docs/editing.md):
// choose or unchoose, new arguments, a predicate that was not observed, a break
// condition, a parameter; and the transitions left out of the task, restored
// (POST /api/restore). The page keeps nothing the server does not have.

const SVG = 'http://www.w3.org/2000/svg';
const DEG = Math.PI / 180;
const SIDE_ANGLE = { front: 0, left: Math.PI / 2, back: Math.PI, right: -Math.PI / 2 };
const SIDES = Object.keys(SIDE_ANGLE);
// How long the arrows and arcs of the heading predicates are drawn, in metres (as the
// models' draw() in stdlib/models/ draws them).
const HEADING_LENGTH = 1.0;
const TURN_RADIUS = 0.5;

// "at(1.02, -0.5)" -> {name: 'at', args: ['1.02', '-0.5']}; null for anything else.
export function parseAtom(text) {
  const m = /^\s*([A-Za-z_]\w*)\s*\((.*)\)\s*$/s.exec(text || '');
  if (!m) return null;
  const inner = m[2].trim();
  return { name: m[1], args: inner ? inner.split(',').map((a) => a.trim()) : [] };
}

const isNumber = (s) => s !== '' && Number.isFinite(Number(s));

// --- the geometry: one function per predicate, in world metres and radians -------------
// Each takes the atom's arguments and the step's geometry (below) and gives primitive
// shapes, or null when the atom has no sensible shape there (it is then listed only).

const circle = (x, y, r) => ({ kind: 'circle', x, y, r });
const sector = (x, y, r, from, to) => ({ kind: 'sector', x, y, r, from, to });
const arc = (x, y, r, from, to) => ({ kind: 'arc', x, y, r, from, to });
const segment = (x, y, x2, y2) => ({ kind: 'segment', x, y, x2, y2 });
const arrow = (x, y, a, len) => ({ kind: 'arrow', x, y, x2: x + Math.cos(a) * len, y2: y + Math.sin(a) * len });

// The sector of each side named ('_': all four) around the step's pose, out to `distance`
// beyond the robot's footprint on that side: where the side predicates look.
function sideSectors(g, side, half, distance) {
  if (half === undefined || distance === undefined || !g.reach) return null;
  const sides = side === '_' ? SIDES : SIDES.filter((s) => s === side);
  if (!sides.length) return null;
  return sides.map((s) => {
    const dir = g.pose.a + SIDE_ANGLE[s];
    return sector(g.pose.x, g.pose.y, g.reach[s] + distance, dir - half, dir + half);
  });
}

// The objects an argument names: its name, its fiducial id, or '_' for all.
function objectsNamed(what, g) {
  if (what === '_') return g.objects;
  return g.objects.filter((o) => o.name === what || (isNumber(what) && o.fiducial === Number(what)));
}

export const SHAPES = {
  // at(x, y): a ring at the point, its radius the model's tolerance.
  at(args, g) {
    const [x, y] = [g.number(args[0]), g.number(args[1])];
    const tolerance = g.param('at', 'tolerance');
    if (x === undefined || y === undefined || tolerance === undefined) return null;
    return [circle(x, y, tolerance), segment(x - 0.05, y, x + 0.05, y), segment(x, y - 0.05, x, y + 0.05)];
  },
  // orientation(a): an arrow along a from the step's pose, in the wedge of the tolerance.
  orientation(args, g) {
    const a = g.number(args[0]), tolerance = g.param('orientation', 'tolerance');
    if (a === undefined || tolerance === undefined) return null;
    const p = g.pose;
    return [sector(p.x, p.y, HEADING_LENGTH, a * DEG - tolerance, a * DEG + tolerance), arrow(p.x, p.y, a * DEG, HEADING_LENGTH)];
  },
  // turnedBy(a): the arc turned from the heading the step began with, the way it turned,
  // and an arrow where that turn ends.
  turnedBy(args, g) {
    const a = g.number(args[0]);
    if (a === undefined) return null;
    const sign = g.motor === 'turn_right' ? -1 : g.motor === 'turn_left' ? 1
      : g.start ? Math.sign(Math.sin(g.pose.a - g.start.a)) || 1 : Math.sign(a) || 1;
    const turn = sign * Math.abs(a) * DEG;
    const from = g.start ? g.start.a : g.pose.a - turn;
    const p = g.pose;
    return [arc(p.x, p.y, TURN_RADIUS, Math.min(from, from + turn), Math.max(from, from + turn)),
            arrow(p.x, p.y, from + turn, TURN_RADIUS + 0.2)];
  },
  // movedBy(d): a circle of radius d around where the step began.
  movedBy(args, g) {
    const d = g.number(args[0]);
    if (d === undefined || !g.start) return null;
    return [circle(g.start.x, g.start.y, Math.abs(d)), segment(g.start.x, g.start.y, g.pose.x, g.pose.y)];
  },
  clear: (args, g) => sideSectors(g, args[0], g.param('clear', 'sector'), g.param('clear', 'distance')),
  adjacent: (args, g) => sideSectors(g, args[0], g.param('adjacent', 'sector'), g.param('adjacent', 'distance')),
  // obstacle(side, near|far): the side's sector out to the band's outer edge.
  obstacle(args, g) {
    const band = args[1] === 'near' ? 'near' : 'far';
    return sideSectors(g, args[0], g.param('obstacle', 'sector'), g.param('obstacle', band));
  },
  // objectSpotted(what, where): the part of the fiducial finder's view the bearing names,
  // and a line from the robot to the object.
  objectSpotted(args, g) {
    const center = g.param('objectSpotted', 'center');
    const finder = g.fiducial;
    if (center === undefined || !finder) return null;
    const half = finder.fov / 2, p = g.pose;
    const wedge = { left: [center, half], right: [-half, -center], center: [-center, center], _: [-half, half] }[args[1]];
    if (!wedge) return null;
    const shapes = [sector(p.x, p.y, finder.range, p.a + wedge[0], p.a + wedge[1])];
    if (args[0] !== '_') for (const o of objectsNamed(args[0], g)) shapes.push(segment(p.x, p.y, o.x, o.y));
    return shapes;
  },
  // near(who, what): a circle of the model's range around the thing(s) named, and a line
  // from the robot (or the other thing) to each.
  near(args, g) {
    const max = g.param('near', 'max');
    if (max === undefined) return null;
    const [who, what] = args[1] === 'robot' ? [args[1], args[0]] : args;
    const others = objectsNamed(what, g);
    const from = who === 'robot' ? [g.pose] : objectsNamed(who, g);
    if (!others.length || !from.length) return null;
    const shapes = others.map((o) => circle(o.x, o.y, max));
    for (const f of from) for (const o of others) if (f !== o) shapes.push(segment(f.x, f.y, o.x, o.y));
    return shapes;
  },
};

// --- the panel and the shapes --------------------------------------------------------

// What the robot did in each motor state, as a person says it.
const MOTION_WORDS = { forward: 'forward', backward: 'backward', turn_left: 'turn left', turn_right: 'turn right',
                       neutral: 'a pause' };

export class Capture {
  // `api(path, body)` posts to the server and shows the state it answers with;
  // `map` is the MapView; `studio` the page's state (studio.js).
  constructor({ api, map, studio, $ }) {
    this.api = api;
    this.map = map;
    this.studio = studio;
    this.$ = $;
    this.svg = $('shapes');
    this.predicates = [];       // GET /api/predicates
    this.robot = null;          // its reach and fiducial finder, from the same
    this.selection = null;      // {task, path}: the step shown
    this.selectedAtom = null;   // the text of the atom touched last
    this.shown = null;          // what the panel was built from, to rebuild only on a change
    this.drawn = [];            // [{atom, chosen, shapes}]
    this.transitions = { key: null, list: null, error: null };
  }

  async start() {
    const res = await fetch('/api/predicates');
    if (!res.ok) return;
    const j = await res.json();
    this.predicates = j.predicates;
    this.robot = j.robot;
  }

  predicate(name) { return this.predicates.find((p) => p.name === name); }

  // --- what the studio calls ---------------------------------------------------------

  // The step touched (or none): its atoms listed with their tools, drawn on the map.
  show(task, step) {
    const key = step ? JSON.stringify([task.name, task.params, task.breaks, step, this.bodyBreaks(task, step)]) : null;
    if (key !== this.shown) {
      this.shown = key;
      this.selection = step ? { task: task.name, path: step.path } : null;
      this.error('');
      if (step) this.build(task, step);
      else this.selectedAtom = null;
    }
    this.task = task;
    this.step = step;
    this.drawn = step ? this.shapesOf(task, step) : [];
    this.paint();
  }

  // The transitions of the selected task that are not in it, each restorable.
  async showLeftOut(task, version) {
    const panel = this.$('left-out');
    if (!task || !task.recording) { panel.hidden = true; this.map.setLeftOut([]); return; }
    panel.hidden = false;
    this.$('left-out-title').textContent = `Transitions left out of ${task.name}`;
    const key = `${task.name}@${version}`;
    if (this.transitions.key !== key) {
      // the last list stays until the new one comes, so that no shape blinks meanwhile
      const last = this.transitions.task === task.name ? this.transitions : { list: null };
      this.transitions = { key, task: task.name, list: last.list, error: null };
      const res = await fetch('/api/transitions?task=' + encodeURIComponent(task.name));
      const j = await res.json().catch(() => ({ error: `${res.status} ${res.statusText}` }));
      if (this.transitions.key !== key) return;  // another came meanwhile
      if (res.ok) this.transitions.list = j.transitions;
      else this.transitions = { key, task: task.name, list: null, error: j.error || `${res.status}` };
      if (this.step) this.show(this.task, this.step);  // where its steps began is known now
    }
    this.listLeftOut(task);
  }

  listLeftOut(task) {
    const { list, error } = this.transitions;
    const out = (list || []).filter((t) => t.step === null || t.step === undefined);
    this.map.setLeftOut(out.map((t) => ({ ...t.pose, task: task.name, number: t.number })));
    this.$('left-out-list').replaceChildren(...out.map((t) => {
      const li = document.createElement('li');
      li.dataset.transition = t.number;
      li.dataset.from = t.from;
      li.dataset.to = t.to;
      // In the user's words: what the robot did until then, and when.
      const b = this.button(`restore: ${MOTION_WORDS[t.from] || t.from} (at ${Number(t.time || 0).toFixed(1)} s)`,
                            () => this.restore(task.name, t.number));
      b.title = t.step_text;
      const step = document.createElement('span');
      step.className = 'step';
      step.textContent = t.step_text.split(' @(')[0];  // the step it puts back, without its pose and what was seen
      const why = document.createElement('span');
      why.className = 'why';
      why.textContent = t.why;
      li.append(b, step, why);
      return li;
    }));
    const note = this.$('left-out-error');
    note.textContent = error || (list && !out.length ? 'Every transition of the recording is in the task.' : '');
  }

  async restore(task, number) {
    const answer = await this.api('restore', { task, transition: number });
    this.$('left-out-error').textContent = answer.error || '';
  }

  // --- the panel ---------------------------------------------------------------------

  build(task, step) {
    const atoms = [...step.guard.map((a) => ({ text: a, chosen: true })), ...(step.seen || []).map((a) => ({ text: a, chosen: false }))];
    if (!atoms.some((a) => a.text === this.selectedAtom)) this.selectedAtom = this.follow(atoms);
    const row = (a) => {
      const div = document.createElement('div');
      div.className = 'atom';
      div.dataset.atom = a.text;
      if (a.text === this.selectedAtom) div.classList.add('selected');
      const name = this.button(a.text, () => {
        this.selectedAtom = a.text;
        this.edit(a.chosen ? 'unchoose' : 'choose', { atom: a.text });
      });
      name.className = 'atom-name';
      // The model's sentence ("moved 1.45 m") first, the atom as written beneath it.
      const sentence = (step.sentences || {})[a.text];
      if (sentence) {
        name.replaceChildren();
        const said = document.createElement('span');
        said.className = 'sentence';
        said.textContent = sentence;
        const written = document.createElement('span');
        written.className = 'written';
        written.textContent = a.text;
        name.append(said, written);
        name.setAttribute('aria-label', `${sentence}: ${a.text}`);
      }
      const tools = this.button('✎', () => this.select(a.text === this.selectedAtom ? null : a.text));
      tools.className = 'atom-tools';
      tools.setAttribute('aria-label', `Change ${a.text}`);
      div.append(name, tools);
      return div;
    };
    this.$('chosen').replaceChildren(...atoms.filter((a) => a.chosen).map(row));
    this.$('seen').replaceChildren(...atoms.filter((a) => !a.chosen).map(row));
    this.buildTools(task, step, atoms.find((a) => a.text === this.selectedAtom));
    this.buildBreaks(task, step);
    this.buildPicker(step);
  }

  // After an edit the atom touched may read differently (new arguments, chosen): the one
  // of the same predicate, in the guard first.
  follow(atoms) {
    const was = parseAtom(this.selectedAtom);
    if (!was) return null;
    const same = atoms.filter((a) => (parseAtom(a.text) || {}).name === was.name);
    const best = same.find((a) => a.chosen) || same[0];
    return best ? best.text : null;
  }

  select(atomText) {
    this.selectedAtom = atomText;
    for (const div of document.querySelectorAll('#transition .atom'))
      div.classList.toggle('selected', div.dataset.atom === atomText);
    const a = this.step && [...this.step.guard.map((t) => ({ text: t, chosen: true })),
                           ...(this.step.seen || []).map((t) => ({ text: t, chosen: false }))].find((x) => x.text === atomText);
    this.buildTools(this.task, this.step, a);
    this.paint();
  }

  // The atom touched: its arguments, a break on it, a parameter of one of its numbers.
  buildTools(task, step, atom) {
    const box = this.$('atom-tools');
    box.replaceChildren();
    box.hidden = !atom;
    if (!atom) return;
    const parsed = parseAtom(atom.text);
    const title = document.createElement('div');
    title.className = 'tools-title';
    title.textContent = `${atom.text}: ${atom.chosen ? 'in the guard' : 'seen here'}`;
    box.append(title);
    if (!parsed) return;
    const spec = this.predicate(parsed.name);
    const fields = parsed.args.map((value, k) => this.argField(spec && spec.args[k], value, `arg-${k}`));
    const set = this.button('Set arguments', () => {
      const values = fields.map((f) => f.value.trim());
      if (values.some((v) => v === '')) return this.error('every argument needs a value');
      this.edit('set_args', { atom: atom.text, args: values.join(', ') });
    });
    set.id = 'set-args';
    box.append(this.row(...fields.map((f, k) => this.labelled(spec && spec.args[k] ? spec.args[k].name : `${k + 1}`, f)), set));
    const body = this.body(step);
    const on = body ? `block ${body}` : `task ${task.name}`;
    const brk = this.button('Break when this', () => this.edit('break', { guard: atom.text, step: body }, true));
    const brkNot = this.button('Break when not this', () => this.edit('break_not', { guard: atom.text, step: body }, true));
    brk.id = 'break-this'; brkNot.id = 'break-not-this';
    brk.setAttribute('aria-label', `Break ${on} when ${atom.text}`);
    brkNot.setAttribute('aria-label', `Break ${on} when not ${atom.text}`);
    box.append(this.row(brk, brkNot));
    const numbers = parsed.args.map((a, k) => (isNumber(a) ? k : -1)).filter((k) => k >= 0);
    if (numbers.length) box.append(this.paramTools(atom, spec, parsed, numbers));
  }

  // "make parameter": a name (a text field), which number when there are several.
  paramTools(atom, spec, parsed, numbers) {
    const name = document.createElement('input');
    name.type = 'text';
    name.id = 'param-name';
    name.placeholder = 'name';
    name.autocapitalize = 'off';
    name.spellcheck = false;
    const which = document.createElement('select');
    which.id = 'param-arg';
    for (const k of numbers) {
      const o = document.createElement('option');
      o.value = String(k + 1);
      o.textContent = `${spec && spec.args[k] ? spec.args[k].name : k + 1} = ${parsed.args[k]}`;
      which.append(o);
    }
    const make = this.button('Make parameter', () => {
      const n = name.value.trim();
      if (!/^[A-Za-z_]\w*$/.test(n)) return this.error('a parameter\'s name is a word: letters, digits and _, not first a digit');
      this.edit('param', { atom: atom.text, name: n, arg: Number(which.value) });
    });
    make.id = 'make-param';
    const parts = [this.labelled('parameter', name)];
    if (numbers.length > 1) parts.push(this.labelled('of', which));
    return this.row(...parts, make);
  }

  // The break conditions of the body the step is in, each with an unbreak.
  buildBreaks(task, step) {
    const breaks = this.bodyBreaks(task, step);
    const body = this.body(step);
    this.$('breaks-label').textContent = body ? `Breaks of block ${body}` : `Breaks of ${task.name}`;
    this.$('breaks').replaceChildren(...breaks.map((g) => {
      const div = document.createElement('div');
      div.className = 'break';
      div.dataset.guard = g;
      const text = document.createElement('code');
      text.textContent = `break when ${g}`;
      const un = this.button('Unbreak', () => this.edit('unbreak', { guard: g, step: body }, true));
      un.setAttribute('aria-label', `Unbreak ${g}`);
      div.append(text, un);
      return div;
    }));
    if (!breaks.length) this.$('breaks').textContent = 'none';
  }

  // A predicate that was not observed: the catalog's, with fields for its arguments.
  buildPicker(step) {
    const box = this.$('add-predicate');
    const names = document.createElement('select');
    names.id = 'add-name';
    names.setAttribute('aria-label', 'Predicate to add');
    for (const p of this.predicates) {
      const o = document.createElement('option');
      o.value = p.name;
      o.textContent = `${p.name}(${p.args.map((a) => a.name).join(', ')})`;
      names.append(o);
    }
    const fields = document.createElement('span');
    fields.className = 'fields';
    const fill = () => {
      const spec = this.predicate(names.value);
      fields.replaceChildren(...(spec ? spec.args : []).map((a, k) =>
        this.labelled(a.name, this.argField(a, this.suggest(spec, k, step), `add-arg-${k}`))));
    };
    names.addEventListener('change', fill);
    fill();
    const add = this.button('Add to the guard', () => {
      const values = [...fields.querySelectorAll('input, select')].map((f) => f.value.trim());
      if (values.some((v) => v === '')) return this.error('every argument needs a value');
      this.edit('add', { atom: `${names.value}(${values.join(', ')})` });
    });
    add.id = 'add-atom';
    box.replaceChildren(this.row(names, fields, add));
  }

  // A first value for an argument of a predicate added at the step: where the robot was.
  suggest(spec, k, step) {
    const a = spec.args[k], p = step.pose;
    if (a.symbols.length) return a.symbols[0];
    if (a.kind === 'object') return this.objects()[0] ? this.objects()[0].name : 'robot';
    if (!p) return '0';
    if (spec.name === 'at') return String(k === 0 ? p.x : p.y);
    if (a.kind === 'angle') return String(spec.name === 'orientation' ? p.a : 90);
    return '0.5';
  }

  // A field for one argument: a number field for a number, a choice for a word.
  argField(spec, value, id) {
    let f;
    const words = spec ? (spec.kind === 'object' ? [...this.objects().map((o) => o.name), 'robot'] : spec.symbols) : [];
    if (spec && !spec.numeric && words.length) {
      f = document.createElement('select');
      for (const w of [...new Set([...words, '_', value])]) {
        const o = document.createElement('option');
        o.value = o.textContent = w;
        f.append(o);
      }
    } else {
      f = document.createElement('input');
      // a number, or a parameter's name in its place
      f.type = spec && spec.numeric && isNumber(value) ? 'number' : 'text';
      if (f.type === 'number') f.step = 'any';
      f.inputMode = 'decimal';
    }
    f.value = value;
    f.id = id;
    return f;
  }

  // --- edits -------------------------------------------------------------------------

  // An edit of the shown step (or of its body, for breaks: `body` set and `step` given as
  // the block's path or none); the server's 422 (file:line:col) is shown in the panel,
  // and what was typed stays.
  async edit(op, fields, body = false) {
    const sel = this.selection;
    if (!sel) return;
    const request = { op, task: sel.task, ...fields };
    if (!body) request.step = sel.path;
    else if (!fields.step) delete request.step;
    const answer = await this.api('edit', request);
    if (answer.error) this.error(answer.error);
    else this.error('');
    return answer;
  }

  error(text) {
    const e = this.$('capture-error');
    e.textContent = text;
    e.hidden = !text;
  }

  // The path of the block the step is in ("3" for "3.2"), or '' for the task's body.
  body(step) {
    const k = step.path.lastIndexOf('.');
    return k < 0 ? '' : step.path.slice(0, k);
  }

  bodyBreaks(task, step) {
    const body = this.body(step);
    if (!body) return task.breaks || [];
    const block = task.steps.find((s) => s.path === body);
    return (block && block.breaks) || [];
  }

  // --- the shapes --------------------------------------------------------------------

  objects() {
    const world = this.map.world;
    if (!world) return [];
    return world.objects.map((o, i) => {
      const p = this.map.objects.get(i) || o.pose;
      return { name: o.name, fiducial: o.fiducial, x: p.x, y: p.y };
    });
  }

  // Where the step began: the pose of the transition before its own in the recording
  // (where the motor state it ends began: what movedBy and turnedBy measured from), else
  // the pose of the step before.
  startOf(task, step) {
    const list = this.transitions.task === task.name ? this.transitions.list : null;
    const own = list && list.find((t) => t.step !== null && String(t.step) === step.path);
    if (own && own.number > 1) return list[own.number - 2].pose;
    const before = task.steps.slice(0, task.steps.indexOf(step)).filter((s) => s.pose);
    return before.length ? before[before.length - 1].pose : null;
  }

  // What a step's shapes are drawn from: its pose, where it began, the models'
  // parameters, the robot's reach and fiducial finder, the world's objects.
  geometry(task, step) {
    const rad = (p) => p && { x: p.x, y: p.y, a: p.a * DEG };
    return {
      pose: rad(step.pose),
      start: rad(this.startOf(task, step)),
      motor: step.motor,
      reach: this.robot && this.robot.reach,
      fiducial: this.robot && this.robot.fiducial,
      objects: this.objects(),
      param: (name, key) => {
        const p = this.predicate(name);
        return p && typeof p.params[key] === 'number' ? p.params[key] : undefined;
      },
      // a number as written, or a parameter of the task with a numeric default
      number: (arg) => {
        if (isNumber(arg)) return Number(arg);
        const q = task.params.find((x) => x.name === arg);
        return q && isNumber(q.default || '') ? Number(q.default) : undefined;
      },
    };
  }

  shapesOf(task, step) {
    if (!step.pose) return [];
    const g = this.geometry(task, step);
    const atoms = [...step.guard.map((a) => [a, true]), ...(step.seen || []).map((a) => [a, false])];
    const out = [];
    for (const [text, chosen] of atoms) {
      const a = parseAtom(text), draw = a && SHAPES[a.name];
      const shapes = draw ? draw(a.args, g) : null;
      const row = document.querySelector(`#transition .atom[data-atom="${CSS.escape(text)}"]`);
      if (row) row.dataset.shape = shapes && shapes.length ? 'yes' : 'no';
      if (shapes && shapes.length) out.push({ atom: text, predicate: a.name, chosen, shapes });
    }
    return out;
  }

  // The shapes on the SVG layer over the map, in its pixels: redrawn whenever the map is.
  paint() {
    const svg = this.svg;
    if (!svg) return;
    const groups = this.drawn.map((d) => {
      const g = document.createElementNS(SVG, 'g');
      g.dataset.atom = d.atom;
      g.dataset.predicate = d.predicate;
      g.setAttribute('class', `shape ${d.chosen ? 'chosen' : 'seen'}${d.atom === this.selectedAtom ? ' highlight' : ''}`);
      for (const s of d.shapes) g.append(this.element(s));
      return g;
    });
    // the highlighted one last, on top
    groups.sort((a, b) => a.classList.contains('highlight') - b.classList.contains('highlight'));
    svg.replaceChildren(...groups);
    svg.dataset.shapes = String(groups.length);
  }

  element(s) {
    const m = this.map, k = m.view.scale;
    const at = (x, y) => m.toScreen(x, y);
    const onCircle = (a) => { const c = at(s.x, s.y); return { x: c.x + Math.cos(a) * s.r * k, y: c.y - Math.sin(a) * s.r * k }; };
    const el = (name, attrs) => {
      const e = document.createElementNS(SVG, name);
      for (const [a, v] of Object.entries(attrs)) e.setAttribute(a, v);
      return e;
    };
    const f = (v) => v.toFixed(1);
    if (s.kind === 'circle') { const c = at(s.x, s.y); return el('circle', { cx: f(c.x), cy: f(c.y), r: f(s.r * k) }); }
    if (s.kind === 'segment') {
      const a = at(s.x, s.y), b = at(s.x2, s.y2);
      return el('line', { x1: f(a.x), y1: f(a.y), x2: f(b.x), y2: f(b.y) });
    }
    if (s.kind === 'arrow') {  // its head 12 px long, whatever the zoom
      const a = at(s.x, s.y), b = at(s.x2, s.y2), t = Math.atan2(b.y - a.y, b.x - a.x);
      const head = (da) => `${f(b.x - 12 * Math.cos(t + da))} ${f(b.y - 12 * Math.sin(t + da))}`;
      return el('path', { d: `M ${f(a.x)} ${f(a.y)} L ${f(b.x)} ${f(b.y)} M ${head(0.45)} L ${f(b.x)} ${f(b.y)} L ${head(-0.45)}`,
                          class: 'arrow' });
    }
    // A sector or an arc, counter-clockwise from `from` to `to` in the world: on the
    // screen, whose y grows downwards, SVG's sweep flag 0.
    const span = s.to - s.from;
    if (span >= 2 * Math.PI - 1e-6) { const c = at(s.x, s.y); return el('circle', { cx: f(c.x), cy: f(c.y), r: f(s.r * k) }); }
    const p = onCircle(s.from), q = onCircle(s.to), c = at(s.x, s.y), large = span > Math.PI ? 1 : 0;
    const curve = `A ${f(s.r * k)} ${f(s.r * k)} 0 ${large} 0 ${f(q.x)} ${f(q.y)}`;
    const d = s.kind === 'sector' ? `M ${f(c.x)} ${f(c.y)} L ${f(p.x)} ${f(p.y)} ${curve} Z` : `M ${f(p.x)} ${f(p.y)} ${curve}`;
    return el('path', { d, class: s.kind });
  }

  // --- little things -----------------------------------------------------------------

  button(text, onClick) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = text;
    b.addEventListener('click', onClick);
    return b;
  }

  row(...children) {
    const div = document.createElement('div');
    div.className = 'row wrap';
    div.append(...children);
    return div;
  }

  labelled(text, field) {
    const l = document.createElement('label');
    l.className = 'field';
    l.append(`${text} `, field);
    return l;
  }
}
