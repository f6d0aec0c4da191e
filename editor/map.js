// The overhead view: the world drawn on a canvas (grid, walls, objects with names, the
// robot with its heading and trail, the laser, transition dots), panned and zoomed with
// two fingers or the wheel. A tap (a touch that hardly moved) is reported in world
// coordinates, or as the dot it hit; a finger put on a demonstration's waypoint ahead
// drags it, and where it is let go is reported with the waypoint's index; a finger put
// on the path between two waypoints bends it through a new one, reported with the
// index of the waypoint it goes before.

const DOT_RADIUS = 11;       // px drawn; the touch target is twice as wide (44 px)
const TAP_SLOP = 10;         // px a finger may move and still tap
const WAYPOINT_RADIUS = 9;   // px drawn; the touch target is 44 px wide, as a dot's

// Stage's X11 colour names that CSS lacks (gray30 ...); the rest CSS knows.
function cssColour(name) {
  const grey = /^gr[ae]y(\d+)$/.exec(name || '');
  if (grey) { const v = Math.round(Number(grey[1]) * 2.55); return `rgb(${v},${v},${v})`; }
  return name || 'grey';
}

// The distance in px from (px, py) to the segment from a to b.
function distanceToSegment(px, py, a, b) {
  const dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
  const t = length2 ? Math.max(0, Math.min(1, ((px - a.x) * dx + (py - a.y) * dy) / length2)) : 0;
  return Math.hypot(px - (a.x + t * dx), py - (a.y + t * dy));
}

export class MapView {
  constructor(canvas, { onTap, onDot, onDrag, onBend, onLeftOut, onPlace }) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.onTap = onTap;
    this.onDot = onDot;
    this.onLeftOut = onLeftOut;              // (a hollow dot) when one is touched: restore it
    this.onDrag = onDrag;                    // ({index, x, y}) once a dragged waypoint is let go
    this.onBend = onBend;                    // ({before, x, y}) once the path bent is let go
    this.onPlace = onPlace;                  // ({x, y, a}) once the robot carried (or turned) is let go
    this.onView = null;                      // () after every draw
    this.view = { x: 0, y: 0, scale: 50 };   // world point at the canvas centre, px per metre
    this.world = null;
    this.walls = null;                       // the grid's occupied cells, drawn once
    this.robot = null;                       // the latest robot state
    this.objects = new Map();                // moving objects' poses by index
    this.trail = [];
    this.laser = [];
    this.dots = [];                          // {x, y, a, colour, label, key}
    this.leftOut = [];                       // {x, y, a, task, number}: transitions not in the task, hollow
    this.selectedDot = null;
    this.target = null;                      // the last tapped point
    this.moved = null;                       // {index, x, y}: a waypoint dragged, shown there until the server has it
    this.bent = null;                        // {before, x, y}: a waypoint put into the path, likewise
    this.placed = null;                      // {x, y, a}: the robot carried there, likewise
    this.marked = null;                      // {x, y, a}: where a touched line of the log had the robot
    this.pointers = new Map();
    this.gesture = null;
    this.listen();
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
  }

  setWorld(world) {
    this.world = world;
    const g = world.grid;
    this.walls = null;
    if (g && g.width > 0 && g.height > 0 && g.runs.length) {
      const off = document.createElement('canvas');
      off.width = g.width; off.height = g.height;
      const c = off.getContext('2d');
      c.fillStyle = '#455a64';
      for (const [row, col, len] of g.runs) c.fillRect(col, g.height - 1 - row, len, 1);
      this.walls = off;
    }
    this.fit();
  }

  // The whole world in view.
  fit() {
    const b = this.bounds();
    const w = this.canvas.clientWidth || 800, h = this.canvas.clientHeight || 600;
    this.view.x = (b.minX + b.maxX) / 2;
    this.view.y = (b.minY + b.maxY) / 2;
    this.view.scale = Math.max(5, Math.min(w / (b.maxX - b.minX + 1), h / (b.maxY - b.minY + 1)));
    this.draw();
  }

  bounds() {
    let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
    const add = (x, y) => { minX = Math.min(minX, x); maxX = Math.max(maxX, x); minY = Math.min(minY, y); maxY = Math.max(maxY, y); };
    const w = this.world;
    if (w && w.grid && w.grid.width > 0) {
      const g = w.grid;
      add(g.origin[0], g.origin[1]);
      add(g.origin[0] + g.width * g.resolution, g.origin[1] + g.height * g.resolution);
    }
    if (w) for (const o of w.objects) for (const s of o.shapes) for (const [x, y] of s) add(o.pose.x + x, o.pose.y + y);
    if (this.robot) add(this.robot.pose.x, this.robot.pose.y);
    if (minX === Infinity) return { minX: -5, minY: -5, maxX: 5, maxY: 5 };
    return { minX, minY, maxX, maxY };
  }

  resize() {
    const r = window.devicePixelRatio || 1;
    this.canvas.width = Math.round(this.canvas.clientWidth * r);
    this.canvas.height = Math.round(this.canvas.clientHeight * r);
    this.draw();
  }

  // World metres to canvas CSS pixels, and back (y is up in the world).
  toScreen(x, y) {
    return { x: this.canvas.clientWidth / 2 + (x - this.view.x) * this.view.scale,
             y: this.canvas.clientHeight / 2 - (y - this.view.y) * this.view.scale };
  }
  toWorld(px, py) {
    return { x: this.view.x + (px - this.canvas.clientWidth / 2) / this.view.scale,
             y: this.view.y - (py - this.canvas.clientHeight / 2) / this.view.scale };
  }

  setRobot(robot, laser) {
    this.robot = robot;
    for (const o of robot.objects || []) this.objects.set(o.index, o.pose);
    const last = this.trail[this.trail.length - 1];
    const p = robot.pose;
    if (!last || Math.hypot(last.x - p.x, last.y - p.y) > 0.02) this.trail.push({ x: p.x, y: p.y });
    if (this.trail.length > 5000) this.trail.splice(0, this.trail.length - 5000);
    this.laser = laser ? (robot.laser || []) : [];
    this.scheduleDraw();
  }

  // The transitions of the selected task's recording that are not in it, drawn hollow.
  setLeftOut(leftOut) {
    this.leftOut = leftOut;
    this.scheduleDraw();
  }

  setDots(dots, selectedKey) {
    this.dots = dots;
    this.selectedDot = selectedKey;
    this.scheduleDraw();
  }

  scheduleDraw() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => { this.pending = false; this.draw(); });
  }

  draw() {
    const c = this.ctx, r = window.devicePixelRatio || 1;
    c.setTransform(r, 0, 0, r, 0, 0);
    c.clearRect(0, 0, this.canvas.clientWidth, this.canvas.clientHeight);
    this.drawGrid();
    if (!this.world) return;
    const g = this.world.grid;
    if (this.walls) {
      const tl = this.toScreen(g.origin[0], g.origin[1] + g.height * g.resolution);
      c.imageSmoothingEnabled = false;
      c.drawImage(this.walls, tl.x, tl.y, g.width * g.resolution * this.view.scale, g.height * g.resolution * this.view.scale);
    }
    this.world.objects.forEach((o, i) => this.drawObject(o, this.objects.get(i) || o.pose));
    this.drawTrail();
    this.drawPlan();
    this.drawWaypoints();
    this.drawLaser();
    this.drawDots();
    this.drawTarget();
    this.drawMark();
    this.drawRobot();
    if (this.onView) this.onView();  // a layer over the map follows its pan and zoom
  }

  drawGrid() {
    const c = this.ctx, w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    const a = this.toWorld(0, h), b = this.toWorld(w, 0);
    const step = this.view.scale < 8 ? 10 : 1;
    c.strokeStyle = '#e0e0e0'; c.lineWidth = 1;
    c.beginPath();
    for (let x = Math.ceil(a.x / step) * step; x <= b.x; x += step) { const s = this.toScreen(x, 0); c.moveTo(s.x, 0); c.lineTo(s.x, h); }
    for (let y = Math.ceil(a.y / step) * step; y <= b.y; y += step) { const s = this.toScreen(0, y); c.moveTo(0, s.y); c.lineTo(w, s.y); }
    c.stroke();
    const o = this.toScreen(0, 0);
    c.strokeStyle = '#b0bec5';
    c.beginPath(); c.moveTo(o.x, 0); c.lineTo(o.x, h); c.moveTo(0, o.y); c.lineTo(w, o.y); c.stroke();
  }

  polygon(points, pose) {
    const c = this.ctx, cos = Math.cos(pose.a * Math.PI / 180), sin = Math.sin(pose.a * Math.PI / 180);
    c.beginPath();
    points.forEach(([x, y], k) => {
      const s = this.toScreen(pose.x + cos * x - sin * y, pose.y + sin * x + cos * y);
      if (k === 0) c.moveTo(s.x, s.y); else c.lineTo(s.x, s.y);
    });
    c.closePath();
  }

  drawObject(o, pose) {
    const c = this.ctx;
    c.fillStyle = cssColour(o.color);
    for (const s of o.shapes) { this.polygon(s, pose); c.fill(); }
    const s = this.toScreen(pose.x, pose.y);
    c.fillStyle = '#263238'; c.font = '13px system-ui';
    c.fillText(o.name + (o.fiducial ? ` #${o.fiducial}` : ''), s.x + 8, s.y - 8);
  }

  drawTrail() {
    if (this.trail.length < 2) return;
    const c = this.ctx;
    c.strokeStyle = '#1e88e5'; c.lineWidth = 2;
    c.beginPath();
    this.trail.forEach((p, k) => { const s = this.toScreen(p.x, p.y); if (k === 0) c.moveTo(s.x, s.y); else c.lineTo(s.x, s.y); });
    c.stroke();
  }

  // The planned trajectory: from the robot through the corners its goto has still to go.
  drawPlan() {
    const plan = (this.robot && this.robot.plan) || [];
    if (!plan.length) return;
    const c = this.ctx, from = this.toScreen(this.robot.pose.x, this.robot.pose.y);
    c.strokeStyle = 'rgba(142, 36, 170, 0.8)'; c.lineWidth = 3;
    c.beginPath(); c.moveTo(from.x, from.y);
    for (const [x, y] of plan) { const s = this.toScreen(x, y); c.lineTo(s.x, s.y); }
    c.stroke();
  }

  // The waypoints not yet reached ({index, x, y}), the one dragged where the finger has it.
  waypointsAhead() {
    const ahead = (this.robot && this.robot.waypoints) || [];
    const held = (this.gesture && this.gesture.kind === 'drag') ? this.gesture : this.moved;
    return ahead.map((w) => (held && held.index === w.index ? { index: w.index, x: held.x, y: held.y } : w));
  }

  // The new waypoint of the path being bent (or just let go), {before, x, y}; else null.
  bending() {
    const g = this.gesture;
    return g && g.kind === 'bend' && g.moved ? g : this.bent;
  }

  // A demonstration's path ahead: from the robot through the waypoints not yet reached
  // (and the new one of a bend, hollow, before the waypoint it goes before).
  drawWaypoints() {
    const ahead = this.waypointsAhead();
    if (!ahead.length) return;
    const c = this.ctx, from = this.toScreen(this.robot.pose.x, this.robot.pose.y);
    const dragging = this.gesture && this.gesture.kind === 'drag' ? this.gesture.index : null;
    const bend = this.bending();
    c.setLineDash([8, 6]); c.strokeStyle = '#00897b'; c.lineWidth = 2;
    c.beginPath(); c.moveTo(from.x, from.y);
    for (const w of ahead) {
      if (bend && bend.before === w.index) { const b = this.toScreen(bend.x, bend.y); c.lineTo(b.x, b.y); }
      const s = this.toScreen(w.x, w.y); c.lineTo(s.x, s.y);
    }
    c.stroke(); c.setLineDash([]);
    if (bend) {
      const b = this.toScreen(bend.x, bend.y);
      c.beginPath(); c.arc(b.x, b.y, WAYPOINT_RADIUS + 5, 0, 2 * Math.PI);
      c.fillStyle = 'white'; c.fill(); c.lineWidth = 3; c.strokeStyle = '#00897b'; c.stroke();
    }
    ahead.forEach((w, k) => {
      const s = this.toScreen(w.x, w.y), held = w.index === dragging;
      c.beginPath(); c.arc(s.x, s.y, held ? WAYPOINT_RADIUS + 5 : WAYPOINT_RADIUS, 0, 2 * Math.PI);
      c.fillStyle = '#00897b'; c.fill();
      if (held) { c.lineWidth = 3; c.strokeStyle = '#000'; c.stroke(); }
      c.fillStyle = 'white'; c.font = 'bold 11px system-ui'; c.textAlign = 'center'; c.textBaseline = 'middle';
      c.fillText(String(k + 1), s.x, s.y);
      c.textAlign = 'start'; c.textBaseline = 'alphabetic';
    });
  }

  drawLaser() {
    if (!this.laser.length || !this.robot) return;
    const c = this.ctx, o = this.toScreen(this.robot.pose.x, this.robot.pose.y);
    c.strokeStyle = 'rgba(229, 57, 53, 0.25)'; c.lineWidth = 1;
    c.beginPath();
    for (const [x, y] of this.laser) { const s = this.toScreen(x, y); c.moveTo(o.x, o.y); c.lineTo(s.x, s.y); }
    c.stroke();
  }

  drawDots() {
    const c = this.ctx;
    for (const d of this.leftOut) {
      const s = this.toScreen(d.x, d.y);
      c.beginPath(); c.arc(s.x, s.y, DOT_RADIUS, 0, 2 * Math.PI);
      c.fillStyle = 'rgba(255, 255, 255, 0.85)'; c.fill();
      c.setLineDash([4, 3]); c.lineWidth = 2; c.strokeStyle = '#616161'; c.stroke(); c.setLineDash([]);
      c.fillStyle = '#616161'; c.font = 'bold 13px system-ui'; c.textAlign = 'center'; c.textBaseline = 'middle';
      c.fillText('+', s.x, s.y);
      c.textAlign = 'start'; c.textBaseline = 'alphabetic';
    }
    for (const d of this.dots) {
      const s = this.toScreen(d.x, d.y);
      const selected = d.key === this.selectedDot;
      c.beginPath(); c.arc(s.x, s.y, selected ? DOT_RADIUS + 4 : DOT_RADIUS, 0, 2 * Math.PI);
      c.fillStyle = d.colour; c.fill();
      c.lineWidth = selected ? 4 : 2; c.strokeStyle = selected ? '#000' : 'white'; c.stroke();
      const a = d.a * Math.PI / 180;
      c.beginPath(); c.moveTo(s.x, s.y); c.lineTo(s.x + Math.cos(a) * 22, s.y - Math.sin(a) * 22);
      c.strokeStyle = d.colour; c.lineWidth = 3; c.stroke();
      c.fillStyle = 'white'; c.font = 'bold 11px system-ui'; c.textAlign = 'center'; c.textBaseline = 'middle';
      c.fillText(d.label, s.x, s.y);
      c.textAlign = 'start'; c.textBaseline = 'alphabetic';
    }
  }

  // Where the robot was at a line of the log the user touched: a ring and its heading.
  mark(pose) {
    this.marked = pose;
    this.scheduleDraw();
  }

  drawMark() {
    if (!this.marked) return;
    const c = this.ctx, p = this.marked, s = this.toScreen(p.x, p.y), a = p.a * Math.PI / 180;
    c.strokeStyle = '#ef6c00'; c.lineWidth = 3;
    c.beginPath(); c.arc(s.x, s.y, 14, 0, 2 * Math.PI); c.stroke();
    c.beginPath(); c.moveTo(s.x, s.y); c.lineTo(s.x + Math.cos(a) * 26, s.y - Math.sin(a) * 26); c.stroke();
  }

  drawTarget() {
    if (!this.target) return;
    const c = this.ctx, s = this.toScreen(this.target.x, this.target.y);
    c.strokeStyle = '#00897b'; c.lineWidth = 3;
    c.beginPath(); c.arc(s.x, s.y, 12, 0, 2 * Math.PI); c.moveTo(s.x - 18, s.y); c.lineTo(s.x + 18, s.y);
    c.moveTo(s.x, s.y - 18); c.lineTo(s.x, s.y + 18); c.stroke();
  }

  // Where the robot is drawn: where a finger carries (or turns) it, or where it was let
  // go until the server has it there, else where it is.
  robotPose() {
    const g = this.gesture;
    if (g && (g.kind === 'carry' || g.kind === 'aim') && g.moved) return g.pose;
    return this.placed || this.robot.pose;
  }

  drawRobot() {
    if (!this.robot || !this.world) return;
    const c = this.ctx, p = this.robotPose(), r = this.world.robot;
    c.fillStyle = cssColour(r.color); c.strokeStyle = '#000'; c.lineWidth = 1.5;
    this.polygon(r.footprint, p); c.fill(); c.stroke();
    const s = this.toScreen(p.x, p.y), a = p.a * Math.PI / 180, len = Math.max(24, (r.radius + 0.2) * this.view.scale);
    c.strokeStyle = '#000'; c.lineWidth = 3;
    c.beginPath(); c.moveTo(s.x, s.y); c.lineTo(s.x + Math.cos(a) * len, s.y - Math.sin(a) * len); c.stroke();
    const tip = { x: s.x + Math.cos(a) * len, y: s.y - Math.sin(a) * len };
    c.beginPath();
    c.moveTo(tip.x, tip.y);
    c.lineTo(tip.x - Math.cos(a - 0.5) * 10, tip.y + Math.sin(a - 0.5) * 10);
    c.lineTo(tip.x - Math.cos(a + 0.5) * 10, tip.y + Math.sin(a + 0.5) * 10);
    c.closePath(); c.fillStyle = '#000'; c.fill();
  }

  // --- pointers: one finger taps, drags a waypoint, bends the path or pans, two pinch;
  // the wheel zooms -----------------------------------------------------------------
  listen() {
    const el = this.canvas;
    el.addEventListener('pointerdown', (e) => {
      el.setPointerCapture(e.pointerId);
      this.pointers.set(e.pointerId, { x: e.offsetX, y: e.offsetY, x0: e.offsetX, y0: e.offsetY });
      const grabbed = this.pointers.size === 1 && this.waypointAt(e.offsetX, e.offsetY);
      const robot = this.pointers.size === 1 && !grabbed && this.robotPartAt(e.offsetX, e.offsetY);
      if (robot) {
        const f = this.toWorld(e.offsetX, e.offsetY), p = this.robot.pose;
        this.gesture = { kind: robot, moved: false, pose: { ...p }, dx: p.x - f.x, dy: p.y - f.y };
      } else if (grabbed) {
        // Held where it was grabbed: the waypoint keeps its offset from the finger.
        const f = this.toWorld(e.offsetX, e.offsetY);
        const t = this.target;  // the tap's mark stays behind no more when its waypoint moves
        if (t && Math.hypot(t.x - grabbed.x, t.y - grabbed.y) < 0.02) this.target = null;
        this.gesture = { kind: 'drag', index: grabbed.index, x: grabbed.x, y: grabbed.y, dx: grabbed.x - f.x,
                         dy: grabbed.y - f.y, moved: false };
      }
      else if (this.pointers.size === 1) {
        const before = this.segmentAt(e.offsetX, e.offsetY);
        this.gesture = before === null ? { kind: 'tap' } : { kind: 'bend', before, moved: false };
      }
      else this.gesture = { kind: 'pinch', ...this.pinch() };
      this.scheduleDraw();
    });
    el.addEventListener('pointermove', (e) => {
      const p = this.pointers.get(e.pointerId);
      if (!p) return;
      const dx = e.offsetX - p.x, dy = e.offsetY - p.y;
      p.x = e.offsetX; p.y = e.offsetY;
      if (!this.gesture) return;
      const far = Math.hypot(p.x - p.x0, p.y - p.y0) > TAP_SLOP;
      if (this.gesture.kind === 'tap' && far) this.gesture.kind = 'pan';
      if (this.gesture.kind === 'carry' || this.gesture.kind === 'aim') {
        if (far) this.gesture.moved = true;
        if (this.gesture.moved) this.gesture.pose = this.carried(p);
        this.scheduleDraw();
      } else if (this.gesture.kind === 'drag') {
        if (far) this.gesture.moved = true;
        if (this.gesture.moved) Object.assign(this.gesture, this.held(p));
        this.scheduleDraw();
      } else if (this.gesture.kind === 'bend') {
        if (far) this.gesture.moved = true;
        if (this.gesture.moved) Object.assign(this.gesture, this.toWorld(p.x, p.y));
        this.scheduleDraw();
      } else if (this.gesture.kind === 'pan') {
        this.view.x -= dx / this.view.scale; this.view.y += dy / this.view.scale; this.scheduleDraw();
      } else if (this.gesture.kind === 'pinch' && this.pointers.size === 2) {
        const now = this.pinch(), before = this.gesture;
        const anchor = this.toWorld(before.cx, before.cy);
        this.view.scale = Math.min(400, Math.max(3, this.view.scale * now.d / before.d));
        const moved = this.toWorld(now.cx, now.cy);
        this.view.x += anchor.x - moved.x; this.view.y += anchor.y - moved.y;
        this.gesture = { kind: 'pinch', ...now };
        this.scheduleDraw();
      }
    });
    const end = (e) => {
      const p = this.pointers.get(e.pointerId);
      this.pointers.delete(e.pointerId);
      const g = this.gesture, up = p && g && e.type === 'pointerup';
      // A waypoint or the path touched but not moved was a tap, as anywhere else.
      const held = g && ['drag', 'bend', 'carry', 'aim'].includes(g.kind);
      if (up && (g.kind === 'tap' || (held && !g.moved))) this.tap(p.x0, p.y0);
      if (up && (g.kind === 'carry' || g.kind === 'aim') && g.moved) this.place(this.carried(p));
      if (up && g.kind === 'drag' && g.moved) this.drop({ index: g.index, ...this.held(p) });
      if (up && g.kind === 'bend' && g.moved) this.putIn({ before: g.before, ...this.toWorld(p.x, p.y) });
      this.gesture = this.pointers.size ? { kind: 'none' } : null;
      this.scheduleDraw();
    };
    el.addEventListener('pointerup', end);
    el.addEventListener('pointercancel', end);
    el.addEventListener('wheel', (e) => {
      e.preventDefault();
      const anchor = this.toWorld(e.offsetX, e.offsetY);
      this.view.scale = Math.min(400, Math.max(3, this.view.scale * Math.exp(-e.deltaY / 500)));
      const moved = this.toWorld(e.offsetX, e.offsetY);
      this.view.x += anchor.x - moved.x; this.view.y += anchor.y - moved.y;
      this.scheduleDraw();
    }, { passive: false });
  }

  pinch() {
    const [a, b] = [...this.pointers.values()];
    return { d: Math.max(1, Math.hypot(a.x - b.x, a.y - b.y)), cx: (a.x + b.x) / 2, cy: (a.y + b.y) / 2 };
  }

  // The waypoint ahead under (px, py) within 22 px (a 44 px target), the nearest; else null.
  waypointAt(px, py) {
    let best = null, bestDistance = 22;
    for (const w of this.waypointsAhead()) {
      const s = this.toScreen(w.x, w.y), dist = Math.hypot(s.x - px, s.y - py);
      if (dist <= bestDistance) { best = w; bestDistance = dist; }
    }
    return best;
  }

  // The index of the waypoint ahead whose leg of the path (from the robot or the waypoint
  // before it) passes within 22 px of (px, py), the nearest; else null.
  segmentAt(px, py) {
    const ahead = this.waypointsAhead();
    if (!ahead.length || !this.robot) return null;
    let from = this.toScreen(this.robot.pose.x, this.robot.pose.y), best = null, bestDistance = 22;
    for (const w of ahead) {
      const to = this.toScreen(w.x, w.y), dist = distanceToSegment(px, py, from, to);
      if (dist <= bestDistance) { best = w.index; bestDistance = dist; }
      from = to;
    }
    return best;
  }

  // The part of the robot under (px, py): the tip of its heading arrow ('aim': turn it
  // about its centre), else its body ('carry': move it, facing as it faces); else null.
  robotPartAt(px, py) {
    if (!this.robot || !this.world) return null;
    const p = this.robot.pose, s = this.toScreen(p.x, p.y), a = p.a * Math.PI / 180;
    const len = Math.max(24, (this.world.robot.radius + 0.2) * this.view.scale);
    if (Math.hypot(px - (s.x + Math.cos(a) * len), py - (s.y - Math.sin(a) * len)) <= 22) return 'aim';
    if (Math.hypot(px - s.x, py - s.y) <= Math.max(22, this.world.robot.radius * this.view.scale)) return 'carry';
    return null;
  }

  // The robot's pose with the finger at `p` (canvas px): carried, it keeps the offset it
  // was grabbed with and its heading; turned, it faces the finger (whole degrees).
  carried(p) {
    const g = this.gesture, f = this.toWorld(p.x, p.y), from = this.robot.pose;
    if (g.kind === 'aim') return { x: from.x, y: from.y, a: Math.round(Math.atan2(f.y - from.y, f.x - from.x) * 180 / Math.PI) };
    return { x: Math.round((f.x + g.dx) * 100) / 100, y: Math.round((f.y + g.dy) * 100) / 100, a: from.a };
  }

  // The robot let go at `pose`: drawn there while the server is told (its answer has it
  // there, or says why not, and it is drawn where it is).
  async place(pose) {
    this.placed = pose;
    try { await this.onPlace(pose); } finally {
      if (this.placed === pose) this.placed = null;
      this.scheduleDraw();
    }
  }

  // Where the waypoint dragged is with the finger at `p` (canvas px).
  held(p) {
    const f = this.toWorld(p.x, p.y);
    return { x: f.x + this.gesture.dx, y: f.y + this.gesture.dy };
  }

  // A waypoint let go at `w`: it stays drawn there while the server is told (its next
  // state has it there, or says why not).
  async drop(w) {
    this.moved = w;
    try { await this.onDrag(w); } finally {
      if (this.moved === w) this.moved = null;
      this.scheduleDraw();
    }
  }

  // The path let go bent through `w`: drawn so while the server is told.
  async putIn(w) {
    this.bent = w;
    try { await this.onBend(w); } finally {
      if (this.bent === w) this.bent = null;
      this.scheduleDraw();
    }
  }

  // The dot under (px, py) within 22 px (a 44 px target), a step's or a hollow one of a
  // transition left out (the nearest), else the floor.
  tap(px, py) {
    let best = null, bestDistance = 2 * DOT_RADIUS, hollow = false;
    for (const [list, isHollow] of [[this.dots, false], [this.leftOut, true]])
      for (const d of list) {
        const s = this.toScreen(d.x, d.y), dist = Math.hypot(s.x - px, s.y - py);
        if (dist <= bestDistance) { best = d; bestDistance = dist; hollow = isHollow; }
      }
    if (best) return hollow ? this.onLeftOut(best) : this.onDot(best);
    const w = this.toWorld(px, py);
    this.target = w;
    this.scheduleDraw();
    this.onTap(w);
  }
}
