// One opened file's text with line numbers, the line a problem or a
// declaration names marked and scrolled into view.
import { useEffect, useRef } from 'react';
import type { SourceLine } from '../../store/state';

export function SourceView({ at, text, onClose }: { at: SourceLine; text: string; onClose: () => void }) {
  const current = useRef<HTMLLIElement>(null);
  // A block, not an expression: Chromium's scrollIntoView returns a promise, which React would take for a cleanup function.
  useEffect(() => {
    current.current?.scrollIntoView({ block: 'center' });
  }, [at]);
  return (
    <section className="source-view" data-testid="source-view" data-file={at.file}>
      <h2>
        {at.file}:{at.line}
        <button type="button" className="close" aria-label="close the source view" onClick={onClose}>
          ×
        </button>
      </h2>
      <ol>
        {text.split('\n').map((line, i) => (
          <li
            key={i}
            ref={i + 1 === at.line ? current : undefined}
            className={i + 1 === at.line ? 'current' : undefined}
            data-testid={i + 1 === at.line ? 'source-line-current' : undefined}
          >
            <code>{line === '' ? ' ' : line}</code>
          </li>
        ))}
      </ol>
    </section>
  );
}
