import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { CatalogSchema, findBlockType } from '@usc/shared-schema';
import { describe, expect, it } from 'vitest';
import { bindingFields, fieldTexts, fieldValues, refusedKey } from './bindingFields';

const examples = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../../../examples');
const catalog = CatalogSchema.parse(JSON.parse(readFileSync(path.join(examples, 'catalog.json'), 'utf8')));
const fields = bindingFields(findBlockType(catalog, 'ubx/ptrig')!, catalog);

describe('bindingFields', () => {
  it("are the ptrig's configs typed per the catalog, without its chains", () => {
    expect(fields.map((f) => [f.key, f.input])).toEqual([
      ['period', 'struct'],
      ['sched_policy', 'choice'],
      ['sched_priority', 'number'],
      ['affinity', 'numbers'],
      ['thread_name', 'text'],
      ['stacksize', 'number'],
      ['autostop_steps', 'number'],
      ['tstats_mode', 'number'],
      ['tstats_profile_path', 'text'],
      ['tstats_format', 'choice'],
      ['tstats_output_rate', 'number'],
      ['tstats_skip_first', 'number'],
      ['loglevel', 'number'],
    ]);
    expect(fields.find((f) => f.key === 'period')?.fields).toEqual(['sec', 'usec']);
    expect(fields.find((f) => f.key === 'affinity')?.type).toBe('int[]');
  });
});

describe('fieldValues and fieldTexts', () => {
  it('make a config of what was typed (empty fields unset) and show it again', () => {
    const texts = {
      'period.sec': '0',
      'period.usec': '1000',
      sched_policy: 'SCHED_FIFO',
      sched_priority: '10',
      affinity: '0, 1',
      thread_name: 'ctl',
      autostop_steps: '',
    };
    const r = fieldValues(fields, texts);
    expect(r).toEqual({
      ok: true,
      config: { period: { sec: 0, usec: 1000 }, sched_policy: 'SCHED_FIFO', sched_priority: 10, affinity: [0, 1], thread_name: 'ctl' },
    });
    expect(r.ok && fieldTexts(fields, r.config)).toMatchObject({
      'period.sec': '0',
      'period.usec': '1000',
      sched_priority: '10',
      affinity: '0, 1',
      thread_name: 'ctl',
      autostop_steps: '',
    });
    expect(fieldValues(fields, { affinity: '{ 2, 3 }' })).toEqual({ ok: true, config: { affinity: [2, 3] } });
  });
  it('say why text is no value, per field', () => {
    expect(fieldValues(fields, { sched_priority: 'high', 'period.usec': '1ms', affinity: 'a, b' })).toEqual({
      ok: false,
      problems: {
        period: "period.usec: '1ms' is not a number",
        sched_priority: "'high' is not a number (int)",
        affinity: "'a, b' is not a list of numbers (int[])",
      },
    });
  });
});

describe('refusedKey', () => {
  it('is the config key of a refusal path', () => {
    expect(refusedKey('$.configurations[0].config.sched_priority')).toBe('sched_priority');
    expect(refusedKey('$.blocks[0].name')).toBeUndefined();
  });
});
