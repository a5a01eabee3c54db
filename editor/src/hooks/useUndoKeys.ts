// Ctrl+Z undoes, Ctrl+Shift+Z (and Ctrl+Y) redoes, anywhere but in a text
// field (where the browser's own undo of the typing is meant).
import { useEffect } from 'react';
import type { DocumentStore } from '../store/documentStore';
import { inTextField } from './textField';

export function useUndoKeys(store: DocumentStore): void {
  useEffect(() => {
    const onKey = (e: KeyboardEvent): void => {
      if (!(e.ctrlKey || e.metaKey) || e.altKey) return;
      if (inTextField(e)) return;
      const key = e.key.toLowerCase();
      if (key === 'z' && !e.shiftKey) store.undo();
      else if ((key === 'z' && e.shiftKey) || key === 'y') store.redo();
      else return;
      e.preventDefault();
    };
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  }, [store]);
}
