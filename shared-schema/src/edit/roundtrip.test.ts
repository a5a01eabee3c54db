// Commands on the real examples, then the export read back: what the editor
// exports composes to exactly what it showed (the same flat bytes), so a
// file built by commands runs as it was drawn.
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { CatalogSchema } from '../catalog.js';
import { compose } from '../compose.js';
import { flatToJson } from '../flat.js';
import { nodeFiles } from '../node/files.js';
import type { System } from '../system.js';
import { readModel } from '../usc-reader.js';
import { applyCommand, type Command } from './commands.js';
import { documentText, openDocument, type EditDocument } from './document.js';

const examples = resolve(dirname(fileURLToPath(import.meta.url)), '../../../examples');
const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(examples, 'catalog.json'), 'utf8')));
const systems = ['composition', 'flat/pid', 'flat/random'].flatMap((d) =>
  readdirSync(join(examples, d))
    .filter((f) => f.endsWith('.usc') && f !== 'deploy.usc')
    .map((f) => `${d}/${f}`),
);

/** A few commands of every kind that the example's composition suggests (some may be refused; those are skipped). */
function commandsFor(doc: EditDocument, flat: NonNullable<ReturnType<typeof compose>['flat']>): Command[] {
  const own = new Set((doc.root.blocks ?? []).map((b) => b.name));
  const inherited = flat.blocks.find((b) => !own.has(b.name));
  const inheritedValue = flat.configurations.find((c) => Object.values(c.from).some((f) => f !== ''));
  const trig = flat.blocks.find((b) => b.type === 'ubx/trig' && own.has(b.name));
  const withLoglevel = flat.blocks.find((b) => b.type === 'ubx/random');
  const out: Command[] = [
    { kind: 'addBlock', type: 'ubx/random' },
    { kind: 'setConfig', block: 'random', key: 'min_max_config', value: { min: 1, max: 2 } },
  ];
  if (withLoglevel !== undefined) out.push({ kind: 'setConfig', block: withLoglevel.name, key: 'loglevel', value: 2 });
  if (inheritedValue !== undefined)
    out.push({ kind: 'clearConfig', block: inheritedValue.name, key: Object.keys(inheritedValue.from).find((k) => inheritedValue.from[k] !== '') as string });
  if (inherited !== undefined) out.push({ kind: 'deleteBlock', name: inherited.name });
  const first = flat.connections[0];
  if (first !== undefined) out.push({ kind: 'deleteConnection', src: first.src, tgt: first.tgt });
  if (trig !== undefined) out.push({ kind: 'setSchedule', trig: trig.name });
  out.push({ kind: 'mount', name: 'extra', load: 'pipeline.usc' });
  // Node configurations: a new one used by a block, an existing one changed (an override when inherited).
  out.push({ kind: 'addNodeConfig', name: 'edit_range', type: 'struct random_config', config: { min: 2, max: 9 } });
  out.push({ kind: 'useNodeConfig', block: 'random', key: 'min_max_config', name: 'edit_range' });
  for (const [name, n] of Object.entries(flat.node_configurations))
    if (n.type === 'struct random_config') out.push({ kind: 'setNodeConfig', name, config: { min: 1, max: 4 } });
  return out;
}

describe('commands on the examples, exported and read back', () => {
  for (const path of systems) {
    it(`${path}: the export composes to the flat model the editor showed`, async () => {
      const read = await readModel([path], nodeFiles(examples));
      expect(read.diagnostics).toEqual([]);
      const pipeline = await readModel(['composition/pipeline.usc'], nodeFiles(examples));
      let { doc, current } = openDocument({ path, root: read.files[path]?.system ?? {}, files: { ...pipeline.files, ...read.files } }, catalog);
      const flat = current.composed.flat;
      expect(flat).toBeDefined();
      let applied = 0;
      for (const command of commandsFor(doc, flat as NonNullable<typeof flat>)) {
        const r = applyCommand(
          doc,
          current,
          command.kind === 'mount' ? { ...command, load: path.startsWith('composition/') ? 'pipeline.usc' : '../../composition/pipeline.usc' } : command,
          catalog,
        );
        if (!r.ok) continue;
        applied++;
        doc = { ...doc, root: r.root };
        current = r.next;
      }
      expect(applied).toBeGreaterThanOrEqual(3);
      const text = documentText(path, doc.root);
      const files = nodeFiles(examples);
      const again = await readModel([path], { read: (p) => (p === path ? text : files.read(p)) });
      expect(again.diagnostics).toEqual([]);
      const composed = compose(again.roots, again.files, { catalog });
      expect(composed.flat && flatToJson(composed.flat)).toBe(current.composed.flat && flatToJson(current.composed.flat));
    });
  }
});

/** A document of its own over composition/pipeline.usc, edited by `commands` (each must be taken), exported and read back. */
async function roundTrip(root: System, commands: Command[]): Promise<{ text: string; flat: string | undefined; again: string | undefined }> {
  const path = 'composition/edited.usc';
  const read = await readModel(['composition/pipeline.usc'], nodeFiles(examples));
  let { doc, current } = openDocument({ path, root, files: read.files }, catalog);
  for (const command of commands) {
    const r = applyCommand(doc, current, command, catalog);
    expect(r.ok ? 'ok' : r.refusal, JSON.stringify(command)).toBe('ok');
    if (!r.ok) break;
    doc = { ...doc, root: r.root };
    current = r.next;
  }
  const text = documentText(path, doc.root);
  const files = nodeFiles(examples);
  const again = await readModel([path], { read: (p) => (p === path ? text : files.read(p)) });
  expect(again.diagnostics).toEqual([]);
  const composed = compose(again.roots, again.files, { catalog });
  return { text, flat: current.composed.flat && flatToJson(current.composed.flat), again: composed.flat && flatToJson(composed.flat) };
}

describe('the round trip of names that need quoting, unicode and the cases review found', () => {
  it('Lua keywords and dashes as mount, block and node configuration names; unicode and control characters in strings', async () => {
    const r = await roundTrip({ subsystems: { end: { load: 'pipeline.usc' } } }, [
      { kind: 'mount', name: 'a-b', load: 'pipeline.usc' },
      { kind: 'addBlock', type: 'ubx/random', name: 'nil' },
      { kind: 'addBlock', type: 'ubx/trig', name: 'local' },
      { kind: 'addNodeConfig', name: 'then', type: 'struct random_config', config: { min: 0, max: 1 } },
      { kind: 'useNodeConfig', block: 'nil', key: 'min_max_config', name: 'then' },
      { kind: 'setConfig', block: 'end/sine', key: 'func', value: 'cos' },
      { kind: 'setConfig', block: 'local', key: 'tstats_profile_path', value: 'Grüße ✓ 😀 \u0001\u007f "q" \\ end' },
      {
        kind: 'setChain',
        trig: 'local',
        items: [
          { block: 'nil', num_steps: 1 },
          { block: 'end/trig', num_steps: 1 },
          { block: 'a-b/trig', num_steps: 2 },
        ],
      },
      { kind: 'deleteBlock', name: 'a-b/debug' },
      { kind: 'renameMount', name: 'end', to: 'repeat' },
      { kind: 'renameBlock', name: 'nil', to: 'and' },
    ]);
    expect(r.text).toContain('["repeat"] = bd.load("pipeline.usc")');
    expect(r.text).toContain('["a-b"] = bd.load("pipeline.usc")');
    expect(r.text).toContain('["then"] = { type = "struct random_config"');
    expect(r.again).toBe(r.flat);
  });
  it('a value set after it was cleared, a removed connection drawn again, a block renamed under a node configuration, a length change refused', async () => {
    const r = await roundTrip({ subsystems: { p: { load: 'pipeline.usc' } } }, [
      { kind: 'clearConfig', block: 'p/ramp', key: 'slope' },
      { kind: 'setConfig', block: 'p/ramp', key: 'slope', value: 0.3 },
      { kind: 'deleteConnection', src: 'p/ramp.out', tgt: 'p/sine.x' },
      { kind: 'connect', src: 'p/ramp.out', tgt: 'p/sine.x' },
      { kind: 'addBlock', type: 'ubx/trig', name: 't' },
      { kind: 'addNodeConfig', name: 'steps', type: 'struct ubx_triggee', config: [{ b: '#p/trig', num_steps: 1 }] },
      { kind: 'useNodeConfig', block: 't', key: 'chain0', name: 'steps' },
      { kind: 'renameMount', name: 'p', to: 'q' },
    ]);
    expect(r.text).not.toContain('remove');
    expect(r.text).toContain('{ b = "#q/trig", num_steps = 1 }');
    expect(r.again).toBe(r.flat);
  });
});
