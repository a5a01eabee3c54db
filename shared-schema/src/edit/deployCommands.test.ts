import { readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { CatalogSchema, type Catalog } from '../catalog.js';
import { nodeFiles } from '../node/files.js';
import type { JsonValue } from '../canonical.js';
import type { System } from '../system.js';
import { readModel } from '../usc-reader.js';
import { writeUsc } from '../usc-writer.js';
import { triggerCandidates } from './deployDocument.js';
import { applyDeployCommand, type DeployCommand } from './deployCommands.js';
import { composeDocument, type EditDocument } from './document.js';

const examples = resolve(dirname(fileURLToPath(import.meta.url)), '../../../examples');
const catalog = CatalogSchema.parse(JSON.parse(readFileSync(join(examples, 'catalog.json'), 'utf8')));
const PATH = 'flat/pid/deploy.usc';
const PERIOD = { period: { sec: 0, usec: 1000 } };
let doc: EditDocument;

beforeAll(async () => {
  const read = await readModel(['flat/pid/system.usc'], nodeFiles(examples));
  doc = { path: 'flat/pid/system.usc', root: read.files['flat/pid/system.usc']!.system, files: read.files };
});

const apply = (deploy: System, c: DeployCommand, cat: Catalog | undefined = catalog) => applyDeployCommand(doc, { path: PATH, system: deploy }, c, cat);
/** Applies commands in turn from an empty deploy document; the last result. */
const run = (...cs: DeployCommand[]) => {
  let deploy: System = {};
  let last = apply(deploy, cs[0]!);
  for (const c of cs) {
    last = apply(deploy, c);
    if (!last.ok) return last;
    deploy = last.deploy;
  }
  return last;
};
const bindFifo: DeployCommand = { kind: 'bind', trig: 'trig', config: { ...PERIOD, sched_policy: 'SCHED_FIFO', sched_priority: 10, autostop_steps: 200 } };

describe('bind', () => {
  it('adds a ubx/ptrig stepping the trig, with its module imported and its values', () => {
    const r = run(bindFifo);
    expect(r.ok && r.deploy).toEqual({
      imports: ['ptrig', 'stdtypes'],
      blocks: [{ name: 'ptrig', type: 'ubx/ptrig' }],
      configurations: [
        { name: 'ptrig', config: { ...PERIOD, sched_policy: 'SCHED_FIFO', sched_priority: 10, autostop_steps: 200, chain0: [{ b: '#trig', num_steps: 1 }] } },
      ],
    });
    expect(r.ok && r.next.composed.flat?.blocks.find((b) => b.name === 'ptrig')).toMatchObject({ type: 'ubx/ptrig', from: '' });
    expect(r.ok && r.next.checked.filter((d) => d.severity === 'error')).toEqual([]);
    const system = composeDocument(doc, catalog).composed.flat!;
    expect(r.ok && triggerCandidates(system, catalog, r.deploy).find((c) => c.name === 'trig')?.boundBy).toEqual(['ptrig']);
  });
  it('writes what the usc writer writes, which the runtime reads', () => {
    const r = run(bindFifo);
    expect(r.ok && writeUsc(r.deploy)).toContain(
      '{ name = "ptrig", config = { autostop_steps = 200, chain0 = { { b = "#trig", num_steps = 1 } }, period = { sec = 0, usec = 1000 }, sched_policy = "SCHED_FIFO", sched_priority = 10 } }',
    );
  });
  it('refuses an unknown trig, a block that is no candidate and a trig bound already', () => {
    expect(run({ kind: 'bind', trig: 'nosuch', config: PERIOD })).toEqual({
      ok: false,
      refusal: { reason: "unknown trig 'nosuch'", path: '$.configurations[0].config.chain0' },
    });
    expect(run({ kind: 'bind', trig: 'plant', config: PERIOD })).toMatchObject({
      ok: false,
      refusal: { reason: "'plant' is not a trigger candidate (a passive trigger that no other trigger steps)" },
    });
    expect(run(bindFifo, { ...bindFifo, name: 'p2' })).toEqual({
      ok: false,
      refusal: { reason: "'trig' is already bound to 'ptrig'", path: '$.configurations[1].config.chain0' },
    });
  });
  it('refuses a type that is no active trigger, and a name taken', () => {
    expect(run({ kind: 'bind', trig: 'trig', type: 'ubx/trig', config: {} })).toEqual({
      ok: false,
      refusal: { reason: "'ubx/trig' is not an active trigger (TRIGGER and ACTIVE attributes)", path: '$.blocks[0].type' },
    });
    expect(run({ kind: 'bind', trig: 'trig', type: 'ubx/nope', config: {} })).toMatchObject({
      ok: false,
      refusal: { reason: "unknown block type 'ubx/nope'" },
    });
    expect(run({ ...bindFifo, name: 'plant' })).toEqual({ ok: false, refusal: { reason: "the name 'plant' is already taken", path: '$.blocks[0].name' } });
  });
  it('refuses a priority out of range for the policy, with the path of the value', () => {
    expect(run({ kind: 'bind', trig: 'trig', config: { ...PERIOD, sched_policy: 'SCHED_FIFO', sched_priority: 200 } })).toEqual({
      ok: false,
      refusal: {
        reason: `block 'ptrig' (ubx/ptrig): config 'sched_priority': 200, expected 1..99 (when sched_policy is "SCHED_FIFO")`,
        path: '$.configurations[0].config.sched_priority',
      },
    });
    expect(run({ kind: 'bind', trig: 'trig', config: { ...PERIOD, sched_policy: 'SCHED_RR' } })).toMatchObject({
      ok: false,
      refusal: {
        reason: `block 'ptrig' (ubx/ptrig): config 'sched_priority': default 0, expected 1..99 (when sched_policy is "SCHED_RR")`,
        path: '$.configurations[0].config.sched_priority',
      },
    });
    expect(run({ kind: 'bind', trig: 'trig', config: { ...PERIOD, sched_priority: 5 } })).toMatchObject({
      ok: false,
      refusal: { reason: `block 'ptrig' (ubx/ptrig): config 'sched_priority': 5, expected 0..0 (when sched_policy is "SCHED_OTHER")` },
    });
  });
  it('refuses values of the wrong catalog type before the rules look at them', () => {
    expect(run({ kind: 'bind', trig: 'trig', config: { ...PERIOD, sched_priority: 'high' } })).toEqual({
      ok: false,
      refusal: {
        reason: "block 'ptrig' (ubx/ptrig): config 'sched_priority': expected a number (int), got string",
        path: '$.configurations[0].config.sched_priority',
      },
    });
    expect(run({ kind: 'bind', trig: 'trig', config: { period: { sec: 0, msec: 1 } } })).toMatchObject({
      ok: false,
      refusal: { reason: "block 'ptrig' (ubx/ptrig): config 'period': at msec: struct ptrig_period has no field 'msec'" },
    });
    expect(run({ kind: 'bind', trig: 'trig', config: { ...PERIOD, nope: 1 } })).toMatchObject({
      ok: false,
      refusal: { reason: "block 'ptrig' (ubx/ptrig): unknown config 'nope'" },
    });
  });
  it('without a catalog, has no declared constraints to hold values to', () => {
    const none = (c: DeployCommand) => applyDeployCommand(doc, { path: PATH, system: {} }, c, undefined);
    expect(none({ kind: 'bind', trig: 'trig', config: { ...PERIOD, sched_policy: 'SCHED_FIFO', sched_priority: 0 } })).toMatchObject({ ok: true });
    expect(none(bindFifo)).toMatchObject({ ok: true, deploy: { imports: ['ptrig'] } });
  });
});

describe('rebind and unbind', () => {
  it('changes the values, keeping the chain', () => {
    const r = run(bindFifo, { kind: 'rebind', block: 'ptrig', config: { period: { sec: 0, usec: 2000 }, sched_policy: 'SCHED_OTHER', sched_priority: 0 } });
    expect(r.ok && r.deploy.configurations).toEqual([
      { name: 'ptrig', config: { period: { sec: 0, usec: 2000 }, sched_policy: 'SCHED_OTHER', sched_priority: 0, chain0: [{ b: '#trig', num_steps: 1 }] } },
    ]);
  });
  it('keeps the chains a file wrote while the trig stays; another trig gets a chain0 of its own', () => {
    const deploy: System = {
      imports: ['ptrig'],
      blocks: [{ name: 'p', type: 'ubx/ptrig' }],
      configurations: [{ name: 'p', config: { ...PERIOD, num_chains: 2, chain0: [{ b: '#trig', num_steps: 2 }], chain1: [{ b: '#trig', num_steps: 1 }] } }],
    };
    const r = apply(deploy, { kind: 'rebind', block: 'p', config: { period: { sec: 1, usec: 0 }, num_chains: 2 } });
    expect(r.ok && r.deploy.configurations).toEqual([
      { name: 'p', config: { period: { sec: 1, usec: 0 }, num_chains: 2, chain0: [{ b: '#trig', num_steps: 2 }], chain1: [{ b: '#trig', num_steps: 1 }] } },
    ]);
    expect(apply(deploy, { kind: 'rebind', block: 'p', trig: 'plant', config: PERIOD })).toMatchObject({
      ok: false,
      refusal: { reason: "'plant' is not a trigger candidate (a passive trigger that no other trigger steps)" },
    });
  });
  it('refuses a change that breaks a rule, and a block the deploy document does not bind', () => {
    expect(run(bindFifo, { kind: 'rebind', block: 'ptrig', config: { ...PERIOD, sched_policy: 'SCHED_FIFO', sched_priority: 100 } })).toMatchObject({
      ok: false,
      refusal: { path: '$.configurations[0].config.sched_priority' },
    });
    expect(run(bindFifo, { kind: 'rebind', block: 'trig', config: PERIOD })).toMatchObject({
      ok: false,
      refusal: { reason: "'trig' is declared in the system, not in the deploy document" },
    });
    expect(run({ kind: 'unbind', block: 'nosuch' })).toMatchObject({ ok: false, refusal: { reason: "no binding 'nosuch' in the deploy document" } });
  });
  it('unbinds: the block, its configuration, its connections and its module go', () => {
    const r = run(bindFifo, { kind: 'exportPort', src: 'ptrig.tstats' }, { kind: 'unbind', block: 'ptrig' });
    expect(r.ok && r.deploy).toEqual({ imports: ['stdtypes', 'mqueue'], blocks: [], configurations: [], connections: [] });
  });
});

describe('exportPort at deploy time', () => {
  it('adds a connection with one end, as examples/robot/deploy.usc has', () => {
    const r = run({ kind: 'exportPort', src: 'plant.out' });
    // plant.out is exported by the system already: refused
    expect(r).toEqual({ ok: false, refusal: { reason: "'plant.out' is already exported to a ubx/mqueue", path: '$.connections[0].src' } });
    const ok = run({ kind: 'exportPort', src: 'controller.out' });
    expect(ok.ok && ok.deploy).toEqual({ imports: ['mqueue'], connections: [{ src: 'controller.out', type: 'ubx/mqueue' }] });
  });
  it('refuses a port that is no output, with compose() or the catalog saying why', () => {
    expect(run({ kind: 'exportPort', src: 'plant.msr' })).toMatchObject({
      ok: false,
      refusal: { reason: "port 'plant.msr' is not an output", path: '$.connections[0]' },
    });
    expect(run({ kind: 'deleteConnection', src: 'plant.out', tgt: null })).toMatchObject({
      ok: false,
      refusal: { reason: "no connection 'plant.out' -> '-' in the deploy document" },
    });
  });
  it('drops a connection of its own', () => {
    const r = run({ kind: 'exportPort', src: 'controller.out' }, { kind: 'deleteConnection', src: 'controller.out', tgt: null });
    expect(r.ok && r.deploy.connections).toEqual([]);
  });
});

describe('compose() of [system, deploy] decides', () => {
  it('refuses a result that does not compose, with its message', () => {
    const deploy: System = {
      imports: ['ptrig'],
      blocks: [{ name: 'x', type: 'ubx/ptrig' }],
      configurations: [{ name: 'x', config: { chain0: [{ b: '#gone' }] } }],
    };
    expect(apply(deploy, bindFifo)).toMatchObject({ ok: false, refusal: { reason: expect.stringContaining("'gone'") } });
    expect(apply({}, { kind: 'exportPort', src: 'gone.out' })).toMatchObject({ ok: false, refusal: { reason: "unknown block 'gone'" } });
  });
  it('a binding whose trig the system no longer has can still be unbound', () => {
    const deploy: System = {
      imports: ['ptrig'],
      blocks: [{ name: 'x', type: 'ubx/ptrig' }],
      configurations: [{ name: 'x', config: { chain0: [{ b: '#gone' }] } }],
    };
    expect(apply(deploy, { kind: 'unbind', block: 'x' })).toMatchObject({ ok: true, deploy: { blocks: [], configurations: [] } });
  });
});

describe('the declared constraints of ptrig (the catalog, as its init checks them)', () => {
  const refusedAt = (config: Record<string, JsonValue>): string | undefined => {
    const r = applyDeployCommand(doc, { path: PATH, system: {} }, { kind: 'bind', trig: 'trig', config }, catalog);
    return r.ok ? undefined : r.refusal.path;
  };
  it('refuses each value init would refuse, at its key', () => {
    expect(refusedAt({ period: { sec: 0, usec: -1 } })).toBe('$.configurations[0].config.period');
    expect(refusedAt({ ...PERIOD, thread_name: 'a_very_long_thread_name' })).toBe('$.configurations[0].config.thread_name');
    expect(refusedAt({ ...PERIOD, stacksize: 100 })).toBe('$.configurations[0].config.stacksize');
    expect(refusedAt({ ...PERIOD, autostop_steps: -1 })).toBe('$.configurations[0].config.autostop_steps');
    expect(refusedAt({ ...PERIOD, affinity: [0, -1] })).toBe('$.configurations[0].config.affinity');
    expect(refusedAt({ ...PERIOD, tstats_mode: 3 })).toBe('$.configurations[0].config.tstats_mode');
    expect(refusedAt({ ...PERIOD, sched_policy: 'SCHED_BATCH' })).toBe('$.configurations[0].config.sched_policy');
  });
  it('accepts values at the edges, and a free-running period', () => {
    expect(
      refusedAt({ period: { sec: 0, usec: 0 }, sched_policy: 'SCHED_FIFO', sched_priority: [99], stacksize: 0, affinity: 1, tstats_mode: 2 }),
    ).toBeUndefined();
    expect(refusedAt({ ...PERIOD, stacksize: 16384 })).toBeUndefined();
  });
});
