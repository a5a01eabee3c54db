// The document store's state in a component: re-renders on every change.
import { useSyncExternalStore } from 'react';
import type { DocumentStore } from '../store/documentStore';
import type { DocumentState } from '../store/state';

export function useDocument(store: DocumentStore): DocumentState {
  return useSyncExternalStore(store.subscribe, store.getState);
}
