// The root system as "Export .usc" writes it: run outside the served tree
// with that tree on UBX_USC_PATH (`UBX_USC_PATH=examples ubx-launch -c
// FILE`), so a subsystem the root loads relatively to its own folder is
// written as its path in the served tree (`robot_basic.usc` of
// robot/robot_cart.usc becomes `robot/robot_basic.usc`), which the search
// path finds wherever the export is put. Input files the root names
// relatively (rule book 4.9) cannot be found that way: rootInputFiles says
// which to lay beside the export.
import { dirName, joinPath } from '../paths.js';
import type { System } from '../system.js';

/** A relative load of `rootPath` as its path in the served tree (one leaving the tree, or absolute, as written). */
function servedLoad(rootPath: string, load: string): string {
  if (load.startsWith('/')) return load;
  const served = joinPath(dirName(rootPath), load);
  return served.startsWith('../') || served === '..' ? load : served;
}

/** `root` with its subsystems' loads written as paths in the served tree (the system itself when none changes). */
export function exportedRoot(root: System, rootPath: string): System {
  const subs = root.subsystems;
  if (subs === undefined || dirName(rootPath) === '') return root;
  if (Array.isArray(subs)) {
    return { ...root, subsystems: subs.map((m) => ('load' in m && typeof m.load === 'string' ? { ...m, load: servedLoad(rootPath, m.load) } : m)) };
  }
  const out: NonNullable<System['subsystems']> = {};
  for (const [name, m] of Object.entries(subs)) out[name] = 'load' in m && typeof m.load === 'string' ? { load: servedLoad(rootPath, m.load) } : m;
  return { ...root, subsystems: out };
}
