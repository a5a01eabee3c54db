// The opened files in the page's address (`#flat/pid/system.usc`, or a `-c`
// list `#flat/pid/system.usc,flat/pid/deploy.usc`): a link or a reload opens
// them again, and the browser's back button goes to what was opened before.
import { useCallback, useEffect } from 'react';
import type { DocumentStore } from '../store/documentStore';

function pathInHash(): string {
  return decodeURIComponent(window.location.hash.slice(1));
}

/**
 * Opens the files the address names, on every change and at first unless
 * `restored` resolves to true (an autosaved document was opened instead);
 * returns the function that opens files through the address.
 */
export function useHashLocation(store: DocumentStore, restored: Promise<boolean> = Promise.resolve(false)): (roots: readonly string[]) => void {
  useEffect(() => {
    const follow = (): void => {
      const list = pathInHash();
      if (list !== '' && list !== store.getState().root) void store.open(list.split(','));
    };
    void restored.then((was) => {
      if (!was) follow();
    });
    window.addEventListener('hashchange', follow);
    return () => window.removeEventListener('hashchange', follow);
  }, [store, restored]);
  return useCallback(
    (roots: readonly string[]) => {
      const list = roots.join(',');
      if (pathInHash() === list) void store.open(roots);
      else window.location.hash = encodeURI(list);
    },
    [store],
  );
}
