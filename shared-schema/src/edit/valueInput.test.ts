import { describe, expect, it } from 'vitest';
import { luaValue } from '../usc-writer.js';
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

describe('parseValueInput: values no usc file can hold', () => {
  it('refuses null (JSON) anywhere in the value, which would not write out as Lua', () => {
    expect(parseValueInput('null')).toEqual({ ok: false, reason: 'not a value: null is no value in a usc file (the × button clears a value)' });
    expect(parseValueInput('{"min": null}')).toMatchObject({ ok: false });
    expect(parseValueInput('[1, null]')).toMatchObject({ ok: false });
  });
  it('reads a negative hexadecimal number as Lua does (not NaN)', () => {
    expect(parseValueInput('-0x10')).toEqual({ ok: true, value: -16 });
    expect(parseValueInput('{ -0x1, 0x1f }')).toEqual({ ok: true, value: [-1, 31] });
  });
});

describe('parseValueInput: references typed bare', () => {
  it('takes &name and #block/path as the string (they were "not a value")', () => {
    expect(parseValueInput('&range')).toEqual({ ok: true, value: '&range' });
    expect(parseValueInput(' #sub/rnd ')).toEqual({ ok: true, value: '#sub/rnd' });
    expect(parseValueInput('#')).toMatchObject({ ok: false });
    expect(parseValueInput('&a b')).toMatchObject({ ok: false });
  });
});

describe('parseValueInput: what the usc writer writes reads back', () => {
  it('takes ["key"] = v for keys that are no Lua name and \\ddd escapes', () => {
    expect(parseValueInput('{ ["a-b"] = 1, ["end"] = { 2 }, x = 3 }')).toEqual({ ok: true, value: { 'a-b': 1, end: [2], x: 3 } });
    expect(parseValueInput('"a\\001b\\127\\r\\"q\\\\"')).toEqual({ ok: true, value: 'a\u0001b\u007f\r"q\\' });
    expect(parseValueInput('{ [1] = 2 }')).toMatchObject({ ok: false });
  });
  it('reads every value as luaValue writes it', () => {
    for (const v of [{ 'a-b': 'x\u0002y', end: [1, -0.5, true], ключ: 'Grüße ✓' }, ['\t\n', { nil: [] }]]) {
      expect(parseValueInput(luaValue(v))).toEqual({ ok: true, value: v });
    }
  });
});
