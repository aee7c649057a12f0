// editor.js — edits of a maze *document* (the JSON file format of docs/design.md, as a plain
// object): toggle a cell open/solid, place / rename / delete goals and starts, toggle
// blocked cells, with an undo stack. Validation is not done here: the page hands every
// draft to the Rust validator (`check_maze`) and only a valid draft replaces the maze.

/** A deep copy of a maze document. */
export function copyDoc(doc) {
  return JSON.parse(JSON.stringify(doc));
}

/** Normalises a parsed file to the editor's shape (all optional fields present). */
export function normalise(doc) {
  const d = copyDoc(doc);
  d.goals = d.goals ?? {};
  d.starts = d.starts ?? [];
  d.blocked = d.blocked ?? [];
  return d;
}

const same = (a, b) => a[0] === b[0] && a[1] === b[1];

/** Whether cell `[c, r]` is open in `doc`. */
export function isOpen(doc, [c, r]) {
  return doc.rows[r]?.[c] === '.';
}

/** `doc` with cell `[c, r]` set open (`true`) or solid. */
export function setOpen(doc, [c, r], open) {
  const d = copyDoc(doc);
  const row = d.rows[r];
  if (row === undefined || c < 0 || c >= row.length) return d;
  d.rows[r] = row.slice(0, c) + (open ? '.' : '#') + row.slice(c + 1);
  if (!open) {
    // Nothing may stand in a wall.
    for (const [name, cell] of Object.entries(d.goals)) if (same(cell, [c, r])) delete d.goals[name];
    d.starts = d.starts.filter((s) => !same(s.cell, [c, r]));
    d.blocked = d.blocked.filter((b) => !same(b, [c, r]));
  }
  return d;
}

/** The goal name at `cell`, or null. */
export function goalAt(doc, cell) {
  for (const [name, at] of Object.entries(doc.goals)) if (same(at, cell)) return name;
  return null;
}

/** The index of the start at `cell`, or -1. */
export function startAt(doc, cell) {
  return doc.starts.findIndex((s) => same(s.cell, cell));
}

/** `doc` with a goal `name` at `cell` (moved there if it exists). */
export function placeGoal(doc, cell, name) {
  const d = copyDoc(doc);
  const old = goalAt(d, cell);
  if (old !== null) delete d.goals[old];
  d.goals[name] = [cell[0], cell[1]];
  return d;
}

/** `doc` with goal `from` renamed `to` (order kept). */
export function renameGoal(doc, from, to) {
  const d = copyDoc(doc);
  const goals = {};
  for (const [name, cell] of Object.entries(d.goals)) goals[name === from ? to : name] = cell;
  d.goals = goals;
  return d;
}

/** `doc` without goal `name`. */
export function deleteGoal(doc, name) {
  const d = copyDoc(doc);
  delete d.goals[name];
  return d;
}

/** `doc` with a start at `cell` heading `heading` (replacing one there). */
export function placeStart(doc, cell, heading) {
  const d = copyDoc(doc);
  const i = startAt(d, cell);
  const s = { cell: [cell[0], cell[1]], heading };
  if (i >= 0) d.starts[i] = s; else d.starts.push(s);
  return d;
}

/** `doc` without the start at `cell`. */
export function deleteStart(doc, cell) {
  const d = copyDoc(doc);
  d.starts = d.starts.filter((s) => !same(s.cell, cell));
  return d;
}

/** `doc` with `cell` added to or removed from its blocked cells. */
export function toggleBlocked(doc, cell) {
  const d = copyDoc(doc);
  const i = d.blocked.findIndex((b) => same(b, cell));
  if (i >= 0) d.blocked.splice(i, 1); else d.blocked.push([cell[0], cell[1]]);
  return d;
}

/** A bounded undo stack of documents. */
export class History {
  constructor(limit = 200) {
    this.limit = limit;
    this.stack = [];
  }
  push(doc) {
    this.stack.push(copyDoc(doc));
    if (this.stack.length > this.limit) this.stack.shift();
  }
  pop() {
    return this.stack.pop() ?? null;
  }
  get size() {
    return this.stack.length;
  }
}
