import { describe, expect, it } from 'vitest';
import { joinFileValue } from './fileConfigs.js';

// The same cases as runtime/lua/tests/test_compose.lua's "file configs: the path rule".
describe('the path rule of input files (rule book 4.9)', () => {
  it('joins the folder of the file as the loader reached it with the value, normalized', () => {
    expect(joinFileValue('lib/arm.usc', 'models/a.urdf')).toBe('lib/models/a.urdf');
    expect(joinFileValue('arm.usc', './models/../a.urdf')).toBe('a.urdf');
    expect(joinFileValue('../lib/arm.usc', '../m.urdf')).toBe('../m.urdf');
    expect(joinFileValue('/opt/lib/arm.usc', 'm.urdf')).toBe('/opt/lib/m.urdf');
    expect(joinFileValue('/arm.usc', '../../m.urdf')).toBe('/m.urdf');
    expect(joinFileValue('a//b/./c.usc', 'm//x.urdf')).toBe('a/b/m/x.urdf');
  });
});
