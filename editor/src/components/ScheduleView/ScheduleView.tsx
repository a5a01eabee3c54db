// A trig block's schedule: its chain0 (the blocks it steps, in order),
// editable entry by entry (add, move, remove, num_steps, every), filled
// from the dataflow order on request; or computed by a `schedules` entry
// of the root (dataflow), whose computed order is shown.
import { chainAdd, chainMove, chainOf, chainRemove, chainUpdate, type ChainItem } from '@usc/shared-schema';
import { useState } from 'react';
import type { DocumentStore } from '../../store/documentStore';
import type { DocumentState } from '../../store/state';

function intOf(text: string): number | undefined {
  const n = Number(text);
  return text.trim() !== '' && Number.isInteger(n) ? n : undefined;
}

export function ScheduleView({ trig, doc, store }: { trig: string; doc: DocumentState; store: DocumentStore }) {
  const [adding, setAdding] = useState('');
  if (doc.flat === undefined) return null;
  const items = chainOf(doc.flat, trig);
  const scheduled = (doc.document?.root.schedules ?? []).some((s) => s.trig === trig);
  const editable = doc.document !== undefined && !scheduled;
  const write = (next: ChainItem[]): void => void store.apply({ kind: 'setChain', trig, items: next });
  const candidates = doc.flat.blocks.map((b) => b.name).filter((n) => n !== trig);
  return (
    <div className="schedule" data-testid="schedule" data-trig={trig}>
      <h4>Schedule (chain0)</h4>
      <label className="scheduled">
        <input
          type="checkbox"
          checked={scheduled}
          disabled={doc.document === undefined}
          data-testid="schedule-dataflow"
          onChange={() => store.apply(scheduled ? { kind: 'clearSchedule', trig } : { kind: 'setSchedule', trig })}
        />{' '}
        computed by the dataflow plugin (a <code>schedules</code> entry)
      </label>
      {items.length === 0 && <p className="hint">the chain is empty</p>}
      <ol className="chain">
        {items.map((it, i) => (
          <li key={`${i}:${it.block}:${it.num_steps}:${it.every ?? ''}`} data-testid="chain-entry" data-block={it.block}>
            <code>{it.block}</code>
            {editable ? (
              <span className="chain-edit">
                steps{' '}
                <input
                  className="num"
                  aria-label={`num_steps of ${it.block}`}
                  defaultValue={it.num_steps}
                  onBlur={(e) => {
                    const n = intOf(e.target.value);
                    if (n !== undefined && n !== it.num_steps) write(chainUpdate(items, i, { num_steps: n }));
                  }}
                />
                every{' '}
                <input
                  className="num"
                  aria-label={`every of ${it.block}`}
                  defaultValue={it.every ?? ''}
                  placeholder="1"
                  onBlur={(e) => {
                    const n = intOf(e.target.value);
                    if (n !== it.every) write(chainUpdate(items, i, { every: n }));
                  }}
                />
                <button type="button" aria-label={`move ${it.block} up`} disabled={i === 0} onClick={() => write(chainMove(items, i, i - 1))}>
                  ↑
                </button>
                <button type="button" aria-label={`move ${it.block} down`} disabled={i === items.length - 1} onClick={() => write(chainMove(items, i, i + 1))}>
                  ↓
                </button>
                <button type="button" aria-label={`remove ${it.block} from the chain`} onClick={() => write(chainRemove(items, i))}>
                  ×
                </button>
              </span>
            ) : (
              <span className="hint"> ×{it.num_steps}</span>
            )}
          </li>
        ))}
      </ol>
      {editable && (
        <div className="chain-add">
          <select value={adding} onChange={(e) => setAdding(e.target.value)} aria-label="block to add to the chain" data-testid="chain-add-block">
            <option value="">add a block…</option>
            {candidates.map((n) => (
              <option key={n} value={n}>
                {n}
              </option>
            ))}
          </select>
          <button
            type="button"
            disabled={adding === ''}
            data-testid="chain-add"
            onClick={() => {
              write(chainAdd(items, adding));
              setAdding('');
            }}
          >
            Add
          </button>
          <button
            type="button"
            data-testid="chain-compute"
            title="fill the chain with the order the dataflow plugin computes"
            onClick={() => {
              const chain = store.dataflowChain(trig);
              if (chain) write(chain);
            }}
          >
            Compute from dataflow
          </button>
        </div>
      )}
    </div>
  );
}
