// constraintProblem (constraints.ts) on each kind of declared check, with the
// messages runtime/src/test_constraint.c expects of the runtime's init for
// the same declarations (the two must agree byte for byte).
import { describe, expect, it } from 'vitest';
import type { CatalogConfig } from './catalog.js';
import { checksDefault, constraintProblem } from './constraints.js';
import type { ConfigMap } from './system.js';
import type { JsonValue } from './canonical.js';

/** The problem of config `name` of a block declaring `decls`, configured as `config`. */
function problem(decls: CatalogConfig[], name: string, config: ConfigMap, unresolved?: Set<string>): string | undefined {
  const c = decls.find((d) => d.name === name)!;
  const byName = (n: string): CatalogConfig | undefined => decls.find((d) => d.name === n);
  return constraintProblem(c, config[name] as JsonValue | undefined, c.type, byName, config, unresolved);
}

describe('length checks', () => {
  const decls: CatalogConfig[] = [
    { name: 'n', type: 'long' },
    { name: 'vals', type: 'double', checks: [{ kind: 'length', of: 'n', or_one: true }] },
    { name: 'hi', type: 'double', checks: [{ kind: 'length', like: 'vals' }] },
    { name: 'both', type: 'double', checks: [{ kind: 'length', like: 'vals', or_one: true }] },
    { name: 'triples', type: 'int', checks: [{ kind: 'length', multiple_of: 3 }] },
    { name: 'exact', type: 'double', checks: [{ kind: 'length', of: 'n' }] },
  ];

  it('of: the value of that config, or one value with or_one', () => {
    expect(problem(decls, 'vals', { n: 2, vals: [1, 2, 3] })).toBe('3 values, expected 1 or n (2)');
    expect(problem(decls, 'vals', { n: 2, vals: [1, 2] })).toBeUndefined();
    expect(problem(decls, 'vals', { n: 2, vals: [1] })).toBeUndefined();
    expect(problem(decls, 'exact', { n: 2, exact: [1] })).toBe('1 value, expected n (2)');
    expect(problem(decls, 'exact', { n: 2, exact: [1, 2, 3] })).toBe('3 values, expected n (2)');
    // n unset and without a default: nothing to compare with
    expect(problem(decls, 'exact', { exact: [1, 2, 3] })).toBeUndefined();
  });

  it('like: as many as that config has, when it is set', () => {
    expect(problem(decls, 'hi', { vals: [1], hi: [1, 2] })).toBe('2 values, expected as many as vals (1)');
    expect(problem(decls, 'hi', { vals: [1, 2, 3], hi: [1] })).toBe('1 value, expected as many as vals (3)');
    expect(problem(decls, 'hi', { vals: [1, 2], hi: [3, 4] })).toBeUndefined();
    expect(problem(decls, 'hi', { hi: [3, 4] })).toBeUndefined(); // vals unset
    expect(problem(decls, 'both', { vals: [1, 2], both: [5] })).toBeUndefined(); // or_one
    expect(problem(decls, 'both', { vals: [1, 2], both: [5, 6, 7] })).toBe('3 values, expected 1 or as many as vals (2)');
  });

  it('multiple_of, and an unset value or a char value is not measured', () => {
    expect(problem(decls, 'triples', { triples: [1, 2, 3, 4] })).toBe('4 values, expected a multiple of 3');
    expect(problem(decls, 'triples', { triples: [1, 2, 3, 4, 5, 6] })).toBeUndefined();
    expect(problem(decls, 'triples', {})).toBeUndefined();
    const text: CatalogConfig[] = [{ name: 's', type: 'char', checks: [{ kind: 'length', multiple_of: 3 }] }];
    expect(problem(text, 's', { s: 'abcd' })).toBeUndefined();
  });

  it('a check reading a config whose "&N" does not resolve is not made', () => {
    expect(problem(decls, 'hi', { vals: [1], hi: [1, 2] }, new Set(['vals']))).toBeUndefined();
    expect(problem(decls, 'hi', { vals: [1], hi: [1, 2] }, new Set(['n']))).toBe('2 values, expected as many as vals (1)');
  });
});

describe('range, one_of, order and unique checks', () => {
  it('range: bounds open or closed, 0 accepted or refused', () => {
    const decls: CatalogConfig[] = [
      { name: 'ratio', type: 'double', checks: [{ kind: 'range', min: -0.5, max: 2.5e-7, min_open: true, max_open: true }] },
      { name: 'size', type: 'double', checks: [{ kind: 'range', min: 1e21, or_zero: true }] },
      { name: 'scale', type: 'double', checks: [{ kind: 'range', nonzero: true }] },
      { name: 'level', type: 'int', default: 0, checks: [{ kind: 'range', min: 1, max: 9 }] },
    ];
    expect(problem(decls, 'ratio', { ratio: [0.1, -0.5] })).toBe('at [1]: 0.1, expected > -0.5 and < 2.5e-7');
    expect(problem(decls, 'ratio', { ratio: [1e-7, -0.4] })).toBeUndefined();
    expect(problem(decls, 'size', { size: 1e20 })).toBe('100000000000000000000, expected 0 or >= 1e+21');
    expect(problem(decls, 'size', { size: 0 })).toBeUndefined();
    expect(problem(decls, 'scale', { scale: [1, 0] })).toBe('at [2]: 0, expected a number other than 0');
    expect(problem(decls, 'level', {})).toBe('default 0, expected 1..9');
    expect(problem(decls, 'level', { level: 9 })).toBeUndefined();
    expect(problem(decls, 'level', { level: 10 })).toBe('10, expected 1..9');
    expect(checksDefault(decls[3]!)).toBe(true);
    expect(checksDefault(decls[0]!)).toBe(false);
  });

  it('one_of on a string or a struct field, and a check under when', () => {
    const decls: CatalogConfig[] = [
      { name: 'policy', type: 'char', default: 'A', checks: [{ kind: 'one_of', values: ['A', 'B'] }] },
      { name: 'level', type: 'int', checks: [{ kind: 'range', min: 1, max: 9, when: { config: 'policy', in: ['B'] } }] },
      { name: 'pts', type: 'struct test_point', checks: [{ kind: 'one_of', field: 'tag', values: ['a', 'b'] }] },
    ];
    expect(problem(decls, 'policy', { policy: 'C' })).toBe('"C", expected one of "A", "B"');
    expect(problem(decls, 'level', { policy: 'B', level: 10 })).toBe('10, expected 1..9 (when policy is "B")');
    expect(problem(decls, 'level', { level: 10 })).toBeUndefined(); // policy's default A
    expect(problem(decls, 'pts', { pts: { x: 0, y: 1, tag: 'zz' } })).toBe('at tag: "zz", expected one of "a", "b"');
  });

  it('order against another config, element by element or against its one value, and on fields', () => {
    const decls: CatalogConfig[] = [
      { name: 'vals', type: 'double', checks: [{ kind: 'order', not_above: 'hi' }] },
      { name: 'hi', type: 'double' },
      { name: 'lo', type: 'double', checks: [{ kind: 'order', not_below: 'vals' }] },
      { name: 'pts', type: 'struct test_point', checks: [{ kind: 'order', field: 'x', not_above: 'y' }] },
    ];
    expect(problem(decls, 'vals', { vals: [1, 2], hi: 1 })).toBe('at [2]: 2, expected <= hi (1)');
    expect(problem(decls, 'vals', { vals: [1, 2], hi: [5, 0.5] })).toBe('at [2]: 2, expected <= hi[2] (0.5)');
    expect(problem(decls, 'vals', { vals: 3, hi: [5, 2] })).toBe('3, expected <= hi[2] (2)');
    expect(problem(decls, 'vals', { vals: [1, 2, 3], hi: [5, 6] })).toBeUndefined(); // lengths differ: the length check's
    expect(problem(decls, 'vals', { vals: [1, 2] })).toBeUndefined();
    expect(problem(decls, 'lo', { vals: [1, 2], lo: [1, 1] })).toBe('at [2]: 1, expected >= vals[2] (2)');
    expect(
      problem(decls, 'pts', {
        pts: [
          { x: 1, y: 2 },
          { x: 3, y: 2 },
        ],
      }),
    ).toBe('at [2].x: 3, expected <= y (2)');
    expect(problem(decls, 'pts', { pts: [{ x: 1, y: 2 }] })).toBeUndefined();
  });

  it('unique: the first value seen twice, named with the other place', () => {
    const decls: CatalogConfig[] = [{ name: 'vals', type: 'double', checks: [{ kind: 'unique' }] }];
    expect(problem(decls, 'vals', { vals: [1, 2, 1] })).toBe('at [3]: 1, expected no value twice (also at [1])');
    expect(problem(decls, 'vals', { vals: [1, 2, 3] })).toBeUndefined();
  });
});
