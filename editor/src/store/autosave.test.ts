// The autosave's reading back: what it takes from a save, what it refuses
// (an older format, a hand edit), and a storage that cannot be used.
import { describe, expect, it } from 'vitest';
import { AUTOSAVE_KEY, clearSaved, loadDocument, saveDocument, savedDeploy, type SaveStorage, type SavedDocument } from './autosave';

function memoryStorage(): SaveStorage & { map: Map<string, string> } {
  const map = new Map<string, string>();
  return { map, getItem: (k) => map.get(k) ?? null, setItem: (k, v) => void map.set(k, v), removeItem: (k) => void map.delete(k) };
}

const broken: SaveStorage = {
  getItem: () => {
    throw new Error('disabled');
  },
  setItem: () => {
    throw new Error('full');
  },
  removeItem: () => {
    throw new Error('disabled');
  },
};

const doc: SavedDocument = {
  version: 1,
  path: 'robot/system.usc',
  origin: 'robot/system.usc',
  root: { blocks: [{ name: 'a', type: 't' }] },
  originRoot: { blocks: [] },
  layout: { 'block:a': { x: 1, y: 2 } },
  deploy: { path: 'robot/deploy.usc', system: { blocks: [{ name: 'p', type: 'ubx/ptrig' }] }, from: 'robot/deploy.usc' },
};

describe('autosave', () => {
  it('reads back what it saved, and nothing after clearSaved', () => {
    const s = memoryStorage();
    expect(loadDocument(s)).toBeUndefined();
    saveDocument(s, doc);
    expect(loadDocument(s)).toEqual(doc);
    clearSaved(s);
    expect(s.map.has(AUTOSAVE_KEY)).toBe(false);
    expect(loadDocument(s)).toBeUndefined();
  });

  it('refuses a save of another version or without its path, origin or root', () => {
    const s = memoryStorage();
    const put = (v: unknown): SavedDocument | undefined => {
      s.map.set(AUTOSAVE_KEY, JSON.stringify(v));
      return loadDocument(s);
    };
    expect(put({ ...doc, version: 2 })).toBeUndefined();
    expect(put({ ...doc, path: 3 })).toBeUndefined();
    expect(put({ ...doc, origin: undefined })).toBeUndefined();
    expect(put({ ...doc, root: null })).toBeUndefined();
    expect(put({ ...doc, root: 'x' })).toBeUndefined();
    s.map.set(AUTOSAVE_KEY, '{not json');
    expect(loadDocument(s)).toBeUndefined();
    // what a save may lack: originRoot, layout and deploy get their empty values
    expect(put({ ...doc, originRoot: null, layout: 'x', deploy: undefined })).toEqual({ ...doc, originRoot: {}, layout: {}, deploy: undefined });
  });

  it('takes a saved deploy document only with its path and system; from defaults to none', () => {
    expect(savedDeploy(undefined)).toBeUndefined();
    expect(savedDeploy(null)).toBeUndefined();
    expect(savedDeploy('deploy.usc')).toBeUndefined();
    expect(savedDeploy({ system: {} })).toBeUndefined();
    expect(savedDeploy({ path: 'd.usc', system: null })).toBeUndefined();
    expect(savedDeploy({ path: 'd.usc', system: 'x' })).toBeUndefined();
    expect(savedDeploy({ path: 'd.usc', system: { blocks: [] } })).toEqual({ path: 'd.usc', system: { blocks: [] }, from: '' });
    expect(savedDeploy({ path: 'd.usc', system: {}, from: 4 })).toEqual({ path: 'd.usc', system: {}, from: '' });
    expect(savedDeploy({ path: 'd.usc', system: {}, from: 'x/d.usc' })).toEqual({ path: 'd.usc', system: {}, from: 'x/d.usc' });
  });

  it('keeps going when the storage cannot be used', () => {
    expect(() => saveDocument(broken, doc)).not.toThrow();
    expect(loadDocument(broken)).toBeUndefined();
    expect(() => clearSaved(broken)).not.toThrow();
  });
});
