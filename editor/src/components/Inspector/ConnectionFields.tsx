// The iblock type and config of one of the root's own connections, as
// fields: the type from the catalog's iblocks (or the default), the config
// typed as JSON or a Lua table of named values; refused input keeps what
// was typed and shows why.
import { canonicalJson, parseValueInput, type Catalog, type Command, type ConfigMap, type FlatConnection, type Refusal } from '@usc/shared-schema';
import { useState } from 'react';

/** `declaredType`: the type the root writes (undefined: the default, which a change of the config leaves unwritten). */
export function ConnectionFields({
  connection,
  declaredType,
  catalog,
  apply,
}: {
  connection: FlatConnection;
  declaredType: string | undefined;
  catalog: Catalog | undefined;
  apply: (c: Command) => Refusal | undefined;
}) {
  const shown = Object.keys(connection.config).length === 0 ? '' : canonicalJson(connection.config);
  const [draft, setDraft] = useState<string | undefined>(undefined);
  const [problem, setProblem] = useState<string | undefined>(undefined);
  const iblocks = (catalog?.blocks ?? []).filter((b) => b.kind === 'iblock').map((b) => b.type);
  const set = (type: string | undefined, config: ConfigMap | undefined): void => {
    const refused = apply({ kind: 'setConnection', src: connection.src, tgt: connection.tgt, type, config });
    setProblem(refused?.reason);
    if (refused === undefined) setDraft(undefined);
  };
  const commitConfig = (): void => {
    if (draft === undefined || draft === shown) return;
    const parsed = draft.trim() === '' ? { ok: true as const, value: {} as ConfigMap } : parseValueInput(draft);
    if (!parsed.ok) return setProblem(parsed.reason);
    const v = parsed.value;
    if (typeof v !== 'object' || Array.isArray(v)) return setProblem('expected a table of named values, e.g. { buffer_len = 4 }');
    set(declaredType, v);
  };
  return (
    <div className="connection-fields">
      <label>
        iblock type{' '}
        <select
          value={connection.type ?? ''}
          data-testid="connection-type"
          onChange={(e) => set(e.target.value === '' ? undefined : e.target.value, connection.config)}
        >
          {connection.type === undefined && <option value="">(the iblock end itself)</option>}
          {[...new Set([...(connection.type === undefined ? [] : [connection.type]), ...iblocks])].map((t) => (
            <option key={t} value={t}>
              {t}
            </option>
          ))}
        </select>
      </label>
      <label>
        config{' '}
        <input
          className={`value-input${problem === undefined ? '' : ' invalid'}`}
          value={draft ?? shown}
          placeholder="{ buffer_len = 4 }"
          data-testid="connection-config"
          onChange={(e) => setDraft(e.target.value)}
          onBlur={commitConfig}
          onKeyDown={(e) => e.key === 'Enter' && commitConfig()}
        />
      </label>
      {problem !== undefined && (
        <div className="field-problem" data-testid="connection-problem">
          {problem}
        </div>
      )}
    </div>
  );
}
