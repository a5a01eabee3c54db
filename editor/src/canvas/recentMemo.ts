// A memo of the last few results by their inputs' identities: an undo
// brings back the store's earlier flat model (the same object, from the
// store's composition cache), and its graph is the one built for it then,
// not built again. useMemo keeps only the last one.

/** A function answering `make()`'s result for the same inputs (compared by identity) as one of the last `size` calls. */
export function recentMemo<T>(size = 4): (inputs: readonly unknown[], make: () => T) => T {
  const kept: { inputs: readonly unknown[]; value: T }[] = [];
  return (inputs, make) => {
    const i = kept.findIndex((k) => k.inputs.length === inputs.length && k.inputs.every((x, j) => x === inputs[j]));
    if (i !== -1) {
      const [hit] = kept.splice(i, 1);
      if (hit !== undefined) {
        kept.push(hit);
        return hit.value;
      }
    }
    const value = make();
    kept.push({ inputs, value });
    if (kept.length > size) kept.shift();
    return value;
  };
}
