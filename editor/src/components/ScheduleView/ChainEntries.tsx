// A chain's entries in order: the stepped block, and when editable its
// num_steps and every fields (set when left, or on Enter), up/down and
// remove. A field's text follows the chain (an Undo shows the value it has
// again): each row is keyed by its position, block and values.
import { chainMove, chainRemove, chainUpdate, type ChainItem } from '@usc/shared-schema';

function intOf(text: string): number | undefined {
  const n = Number(text);
  return text.trim() !== '' && Number.isInteger(n) ? n : undefined;
}

export function ChainEntries({ items, editable, onWrite }: { items: readonly ChainItem[]; editable: boolean; onWrite: (next: ChainItem[]) => void }) {
  const setSteps = (i: number, text: string): void => {
    const n = intOf(text);
    if (n !== undefined && n !== items[i]?.num_steps) onWrite(chainUpdate(items, i, { num_steps: n }));
  };
  const setEvery = (i: number, text: string): void => {
    const n = intOf(text);
    if (n !== items[i]?.every) onWrite(chainUpdate(items, i, { every: n }));
  };
  return (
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
                onBlur={(e) => setSteps(i, e.target.value)}
                onKeyDown={(e) => e.key === 'Enter' && setSteps(i, e.currentTarget.value)}
              />
              every{' '}
              <input
                className="num"
                aria-label={`every of ${it.block}`}
                defaultValue={it.every ?? ''}
                placeholder="1"
                onBlur={(e) => setEvery(i, e.target.value)}
                onKeyDown={(e) => e.key === 'Enter' && setEvery(i, e.currentTarget.value)}
              />
              <button type="button" aria-label={`move ${it.block} up`} disabled={i === 0} onClick={() => onWrite(chainMove(items, i, i - 1))}>
                ↑
              </button>
              <button type="button" aria-label={`move ${it.block} down`} disabled={i === items.length - 1} onClick={() => onWrite(chainMove(items, i, i + 1))}>
                ↓
              </button>
              <button type="button" aria-label={`remove ${it.block} from the chain`} onClick={() => onWrite(chainRemove(items, i))}>
                ×
              </button>
            </span>
          ) : (
            <span className="hint"> ×{it.num_steps}</span>
          )}
        </li>
      ))}
    </ol>
  );
}
