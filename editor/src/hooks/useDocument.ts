// The document store's state in a component: re-renders on every change.
import { useSyncExternalStore } from 'react';
import type { DocumentState, DocumentStore } from '../store/documentStore';

export function useDocument(store: DocumentStore): DocumentState {
  return useSyncExternalStore(store.subscribe, store.getState);
}
