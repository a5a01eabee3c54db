import { describe, expect, it } from 'vitest';
import { parseValueInput } from './valueInput.js';

describe('parseValueInput', () => {
  it('reads JSON and Lua table constructors', () => {
    expect(parseValueInput('{"min": 1, "max": 9}')).toEqual({ ok: true, value: { min: 1, max: 9 } });
    expect(parseValueInput('{ min = 1, max = 9 }')).toEqual({ ok: true, value: { min: 1, max: 9 } });
    expect(parseValueInput("{ 1, 2.5, -3e2; 'x', true }")).toEqual({ ok: true, value: [1, 2.5, -300, 'x', true] });
    expect(parseValueInput('{ { b = "#a", num_steps = 1 } }')).toEqual({ ok: true, value: [{ b: '#a', num_steps: 1 }] });
    expect(parseValueInput('0.5')).toEqual({ ok: true, value: 0.5 });
    expect(parseValueInput('{ }')).toEqual({ ok: true, value: {} });
  });
  it('takes bare text as the string of a char config', () => {
    expect(parseValueInput('SCHED_FIFO', true)).toEqual({ ok: true, value: 'SCHED_FIFO' });
    expect(parseValueInput('"quoted"', true)).toEqual({ ok: true, value: 'quoted' });
  });
  it('says why a text is no value', () => {
    expect(parseValueInput('{ min = 1')).toEqual({ ok: false, reason: "not a value: a '}' is missing" });
    expect(parseValueInput('{ 1, a = 2 }')).toEqual({ ok: false, reason: 'not a value: a table must be a list or have only named keys' });
    expect(parseValueInput('SCHED_FIFO')).toMatchObject({ ok: false });
    expect(parseValueInput('')).toMatchObject({ ok: false });
  });
});
