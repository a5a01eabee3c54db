// The opened file in the page's address (`#flat/pid/system.usc`): a link or
// a reload opens it again, and the browser's back button goes to the file
// opened before.
import { useCallback, useEffect } from 'react';
import type { DocumentStore } from '../store/documentStore';

function pathInHash(): string {
  return decodeURIComponent(window.location.hash.slice(1));
}

/** Opens the file the address names, now and on every change; returns the function that opens a file through the address. */
export function useHashLocation(store: DocumentStore): (path: string) => void {
  useEffect(() => {
    const follow = (): void => {
      const path = pathInHash();
      if (path !== '' && path !== store.getState().root) void store.open(path);
    };
    follow();
    window.addEventListener('hashchange', follow);
    return () => window.removeEventListener('hashchange', follow);
  }, [store]);
  return useCallback(
    (path: string) => {
      if (pathInHash() === path) void store.open(path);
      else window.location.hash = encodeURI(path);
    },
    [store],
  );
}
