import { describe, expect, it } from 'vitest';
import { PluginRequestSchema, PluginResponseSchema } from './plugin.js';

describe('schedule plugin protocol', () => {
  it('checks answers', () => {
    expect(PluginResponseSchema.safeParse({ chain0: [{ b: '#a', num_steps: 1 }] }).success).toBe(true);
    expect(PluginResponseSchema.safeParse({ chain0: [{ b: 'a', num_steps: 1 }] }).success).toBe(false);
    expect(PluginResponseSchema.safeParse({ chain0: [], chain1: [{ b: '#x' }] }).success).toBe(true);
    expect(PluginResponseSchema.safeParse({ chain0: [], extra: [] }).success).toBe(false);
    expect(PluginResponseSchema.safeParse({ chain0: [{ b: '#a', measure: 1 }] }).success).toBe(false);
  });

  it('checks requests', () => {
    const system = { version: 1, imports: [], blocks: [], node_configurations: {}, configurations: [], connections: [] };
    expect(PluginRequestSchema.safeParse({ system, request: { trig: 't', plugin: 'p', from: '' } }).success).toBe(true);
    expect(PluginRequestSchema.safeParse({ system, request: { plugin: 'p' } }).success).toBe(false);
  });
});
