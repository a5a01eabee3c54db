// The palette: the catalog's block types by module, with a search, and the
// example systems as subsystems; each is dragged onto the canvas (the
// canvas's drop adds the block or mounts the file where it is dropped), or
// added by a double click or Enter (placed by the layout).
import type { Catalog } from '@usc/shared-schema';
import { useEffect, useState, type DragEvent, type KeyboardEvent } from 'react';
import { DRAG_BLOCK_TYPE, DRAG_MOUNT_FILE } from '../../canvas/dragData';
import { fetchExampleList } from '../../exampleList';
import { mountableExamples, paletteGroups } from './paletteGroups';

function dragging(kind: string, value: string) {
  return (e: DragEvent<HTMLElement>): void => {
    e.dataTransfer.setData(kind, value);
    e.dataTransfer.effectAllowed = 'copy';
  };
}

/** `onAdd`: adds a block type or mounts a file without a drop (no position given). */
export function Palette({ catalog, onAdd }: { catalog: Catalog | undefined; onAdd: (item: { type: string } | { file: string }) => void }) {
  const onEnter =
    (item: { type: string } | { file: string }) =>
    (e: KeyboardEvent<HTMLElement>): void => {
      if (e.key === 'Enter') onAdd(item);
    };
  const [query, setQuery] = useState('');
  const [systems, setSystems] = useState<string[]>([]);
  useEffect(() => {
    fetchExampleList().then(
      (names) => setSystems(mountableExamples(names)),
      () => setSystems([]),
    );
  }, []);
  const groups = paletteGroups(catalog, query);
  const q = query.trim().toLowerCase();
  const shownSystems = systems.filter((s) => q === '' || s.toLowerCase().includes(q));
  return (
    <section className="palette" data-testid="palette">
      <h2>Palette</h2>
      <input
        type="search"
        placeholder="search blocks and systems"
        value={query}
        onChange={(e) => setQuery(e.target.value)}
        data-testid="palette-search"
        aria-label="search the palette"
      />
      {catalog === undefined && <p className="hint">no block catalog: open one</p>}
      {groups.map(([module, blocks]) => (
        <div key={module} className="palette-group">
          <div className="folder-name">{module === '' ? '(no module)' : module}</div>
          <ul>
            {blocks.map((b) => (
              <li
                key={b.type}
                className="palette-item"
                draggable
                tabIndex={0}
                onDragStart={dragging(DRAG_BLOCK_TYPE, b.type)}
                onDoubleClick={() => onAdd({ type: b.type })}
                onKeyDown={onEnter({ type: b.type })}
                title={b.doc ?? b.type}
                data-testid="palette-block"
                data-type={b.type}
              >
                {b.type} <span className="kind">{b.kind}</span>
              </li>
            ))}
          </ul>
        </div>
      ))}
      {shownSystems.length > 0 && <div className="folder-name">subsystems</div>}
      <ul>
        {shownSystems.map((s) => (
          <li
            key={s}
            className="palette-item subsystem"
            draggable
            tabIndex={0}
            onDragStart={dragging(DRAG_MOUNT_FILE, s)}
            onDoubleClick={() => onAdd({ file: s })}
            onKeyDown={onEnter({ file: s })}
            title={`mount ${s} as a subsystem`}
            data-testid="palette-system"
            data-file={s}
          >
            {s}
          </li>
        ))}
      </ul>
    </section>
  );
}
