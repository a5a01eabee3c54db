import { describe, expect, it } from 'vitest';
import type { System } from '../system.js';
import { modelFilesFrom } from '../usc-reader.js';
import { composeDocument, documentFiles, removedView } from './document.js';

const LEAF: System = {
  blocks: [
    { name: 'a', type: 'x' },
    { name: 'b', type: 'x' },
  ],
  connections: [{ src: 'a.o', tgt: 'b.i' }],
};
const files = modelFilesFrom({ 'leaf.usc': { system: LEAF } });

describe('the document', () => {
  it('keeps the root text as read until the root changes, then writes it out', () => {
    const read = modelFilesFrom({ 'top.usc': { system: { blocks: [] }, text: '-- mine\nreturn bd.system { blocks = {} }\n' } });
    const root = read['top.usc']?.system as System;
    expect(documentFiles({ path: 'top.usc', root, files: read })['top.usc']?.text).toContain('-- mine');
    expect(documentFiles({ path: 'top.usc', root: { blocks: [] }, files: read })['top.usc']?.text).toBe(
      'local bd = require("blockdiagram")\n\nreturn bd.system {\n  blocks = {},\n}\n',
    );
  });
  it('tells what the root removes: blocks and connections, from the flat model without its removes', () => {
    const doc = { path: 'top.usc', root: { subsystems: { l: { load: 'leaf.usc' } }, remove: { blocks: ['l/a'] } }, files };
    const flat = composeDocument(doc, undefined).composed.flat;
    expect(flat?.blocks.map((b) => b.name)).toEqual(['l/b']);
    const removed = flat && removedView(doc, flat, undefined);
    expect(removed?.blocks).toEqual(['l/a']);
    expect(removed?.connections).toEqual([{ src: 'l/a.o', tgt: 'l/b.i' }]);
    expect(removed?.flat.blocks.map((b) => b.name)).toEqual(['l/a', 'l/b']);
    expect(flat && removedView({ ...doc, root: { subsystems: doc.root.subsystems } }, flat, undefined)).toBeUndefined();
  });
});
