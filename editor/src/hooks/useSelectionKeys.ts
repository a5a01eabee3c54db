// The selection's keys, anywhere but in a text field: Ctrl/Meta+A selects
// everything the canvas draws, Escape clears the selection, Delete and
// Backspace delete it (one command or one batch; a refusal deletes nothing).
import { useEffect } from 'react';
import type { DocumentStore } from '../store/documentStore';
import { inTextField } from './textField';

export function useSelectionKeys(store: DocumentStore): void {
  useEffect(() => {
    const onKey = (e: KeyboardEvent): void => {
      if (e.altKey || inTextField(e)) return;
      const modified = e.ctrlKey || e.metaKey;
      if (modified && !e.shiftKey && e.key.toLowerCase() === 'a') store.selectAll();
      else if (!modified && e.key === 'Escape') store.select(undefined);
      // A read-only model has nothing to delete (no refusal for a key pressed while looking).
      else if (!modified && (e.key === 'Delete' || e.key === 'Backspace') && store.getState().document !== undefined) store.deleteSelection();
      else return;
      e.preventDefault();
    };
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  }, [store]);
}
