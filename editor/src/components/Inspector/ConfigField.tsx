// One configuration value in the inspector, editable: typed as JSON or a
// Lua table (`{ min = 1, max = 9 }`; bare text for a string config), set
// on Enter or when the field is left. Input that is no value, or a value
// the catalog refuses (types, lengths, declared constraints), shows the
// reason and the field keeps what was typed; a value that stands but is
// wrong now (another value broke a constraint it is under) is flagged with
// the reason, before anything is exported.
// A value can use a node configuration of its type instead ("&name").
import { canonicalJson, parseValueInput, type Command, type ConfigValue, type Refusal } from '@usc/shared-schema';
import { useState, type KeyboardEvent } from 'react';

function valueText(v: ConfigValue | undefined, isString: boolean): string {
  if (v === undefined) return '';
  return isString && typeof v === 'string' ? v : canonicalJson(v);
}

export interface ConfigFieldProps {
  block: string;
  configKey: string;
  value: ConfigValue | undefined;
  /** The catalog's config type is char: bare text is a string. */
  isString: boolean;
  /** The catalog's type and lengths, as a hint. */
  typeHint: string | undefined;
  apply: (c: Command) => Refusal | undefined;
  /** The document cannot be edited (a -c merge). */
  readOnly: boolean;
  /** Names of the node configurations this value can use (of its type), offered as "use node configuration". */
  nodeConfigs?: readonly string[] | undefined;
  /** Why the value as it stands is refused (check() of the document: a declared constraint another value broke, as SCHED_FIFO makes priority 0 wrong), shown while nothing is typed. */
  flagged?: string | undefined;
  /** The catalog's declared default (what init takes while unset), shown as the placeholder. */
  defaultValue?: number | string | undefined;
}

export function ConfigField({ block, configKey, value, isString, typeHint, apply, readOnly, nodeConfigs = [], flagged, defaultValue }: ConfigFieldProps) {
  const shown = valueText(value, isString);
  const [draft, setDraft] = useState<string | undefined>(undefined);
  const [problem, setProblem] = useState<string | undefined>(undefined);
  const text = draft ?? shown;

  const commit = (): void => {
    if (draft === undefined || draft === shown) return;
    const parsed = parseValueInput(draft, isString);
    if (!parsed.ok) {
      setProblem(parsed.reason);
      return;
    }
    const refused = apply({ kind: 'setConfig', block, key: configKey, value: parsed.value });
    setProblem(refused?.reason);
    if (refused === undefined) setDraft(undefined);
  };
  const onKey = (e: KeyboardEvent<HTMLInputElement>): void => {
    if (e.key === 'Enter') commit();
    if (e.key === 'Escape') {
      setDraft(undefined);
      setProblem(undefined);
    }
  };
  const flag = problem === undefined && draft === undefined ? flagged : undefined;
  return (
    <div className="config-field">
      <input
        className={`value-input${problem === undefined && flag === undefined ? '' : ' invalid'}`}
        value={text}
        placeholder={defaultValue === undefined ? 'default' : `default ${String(defaultValue)}`}
        disabled={readOnly}
        title={typeHint}
        aria-label={`config ${configKey}`}
        aria-invalid={problem !== undefined || flag !== undefined}
        data-testid="config-input"
        onChange={(e) => setDraft(e.target.value)}
        onKeyDown={onKey}
        onBlur={commit}
      />
      {value !== undefined && !readOnly && (
        <button
          type="button"
          className="clear"
          title="clear this value (an inherited one is removed here)"
          aria-label={`clear ${configKey}`}
          data-testid="config-clear"
          onClick={() => apply({ kind: 'clearConfig', block, key: configKey })}
        >
          ×
        </button>
      )}
      {nodeConfigs.length > 0 && !readOnly && (
        <select
          value={typeof value === 'string' && value.startsWith('&') && nodeConfigs.includes(value.slice(1)) ? value.slice(1) : ''}
          aria-label={`use node configuration for ${configKey}`}
          title="use node configuration (&name)"
          data-testid="use-node-config"
          onChange={(e) => {
            if (e.target.value === '') return;
            const refused = apply({ kind: 'useNodeConfig', block, key: configKey, name: e.target.value });
            setProblem(refused?.reason);
            if (refused === undefined) setDraft(undefined);
          }}
        >
          <option value="">&amp;…</option>
          {nodeConfigs.map((n) => (
            <option key={n} value={n}>
              &amp;{n}
            </option>
          ))}
        </select>
      )}
      {problem !== undefined && (
        <div className="field-problem" data-testid="config-problem">
          {problem}
        </div>
      )}
      {flag !== undefined && (
        <div className="field-problem" data-testid="config-flag">
          {flag}
        </div>
      )}
    </div>
  );
}
