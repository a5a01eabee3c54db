// The node configurations of the flat model (global, the one closest to
// the root wins): each with its type, its value (an input field: the
// root's own one is changed in place, an inherited one gets an override of
// the same name in the root) and where it was declared; the root's own
// ones can be removed; a form adds a new one to the root.
import { canonicalJson, parseValueInput, type Catalog, type Command, type FlatModel, type Refusal, type System } from '@usc/shared-schema';
import { useState } from 'react';
import { systemLabel } from './systemLabel';

function NodeConfigValue({
  name,
  value,
  isString,
  apply,
  readOnly,
}: {
  name: string;
  value: string;
  isString: boolean;
  apply: (c: Command) => Refusal | undefined;
  readOnly: boolean;
}) {
  const [draft, setDraft] = useState<string | undefined>(undefined);
  const [problem, setProblem] = useState<string | undefined>(undefined);
  const commit = (): void => {
    if (draft === undefined || draft === value) return;
    const parsed = parseValueInput(draft, isString);
    if (!parsed.ok) return setProblem(parsed.reason);
    const refused = apply({ kind: 'setNodeConfig', name, config: parsed.value });
    setProblem(refused?.reason);
    if (refused === undefined) setDraft(undefined);
  };
  return (
    <div className="config-field">
      <input
        className={`value-input${problem === undefined ? '' : ' invalid'}`}
        value={draft ?? value}
        disabled={readOnly}
        aria-label={`node configuration ${name}`}
        data-testid="node-config-value"
        onChange={(e) => setDraft(e.target.value)}
        onBlur={commit}
        onKeyDown={(e) => {
          if (e.key === 'Enter') commit();
          if (e.key === 'Escape') {
            setDraft(undefined);
            setProblem(undefined);
          }
        }}
      />
      {problem !== undefined && (
        <div className="field-problem" data-testid="node-config-problem">
          {problem}
        </div>
      )}
    </div>
  );
}

function AddNodeConfig({ catalog, apply }: { catalog: Catalog | undefined; apply: (c: Command) => Refusal | undefined }) {
  const [name, setName] = useState('');
  const [type, setType] = useState('');
  const [value, setValue] = useState('');
  const [problem, setProblem] = useState<string | undefined>(undefined);
  const add = (): void => {
    const parsed = parseValueInput(value, type === 'char');
    if (!parsed.ok) return setProblem(parsed.reason);
    const refused = apply({ kind: 'addNodeConfig', name, type, config: parsed.value });
    setProblem(refused?.reason);
    if (refused === undefined) {
      setName('');
      setValue('');
    }
  };
  return (
    <div className="config-field" data-testid="node-config-add-form">
      <input
        className="value-input"
        value={name}
        placeholder="name"
        aria-label="new node configuration name"
        data-testid="node-config-new-name"
        onChange={(e) => setName(e.target.value)}
      />
      <select value={type} aria-label="new node configuration type" data-testid="node-config-new-type" onChange={(e) => setType(e.target.value)}>
        <option value="">type…</option>
        {(catalog?.types ?? []).map((t) => (
          <option key={t.name} value={t.name}>
            {t.name}
          </option>
        ))}
      </select>
      <input
        className="value-input"
        value={value}
        placeholder="{ min = 0, max = 1 }"
        aria-label="new node configuration value"
        data-testid="node-config-new-value"
        onChange={(e) => setValue(e.target.value)}
        onKeyDown={(e) => e.key === 'Enter' && add()}
      />
      <button type="button" data-testid="node-config-add" onClick={add}>
        Add
      </button>
      {problem !== undefined && (
        <div className="field-problem" data-testid="node-config-problem">
          {problem}
        </div>
      )}
    </div>
  );
}

export function NodeConfigurations({
  flat,
  root,
  catalog,
  apply,
}: {
  flat: FlatModel;
  root: System | undefined;
  catalog: Catalog | undefined;
  apply: (c: Command) => Refusal | undefined;
}) {
  const names = Object.keys(flat.node_configurations).sort();
  return (
    <div className="node-configs" data-testid="node-configs">
      <h4>Node configurations</h4>
      {names.length === 0 && <p className="hint">none (a value set to &amp;name uses one)</p>}
      <table className="configs">
        <tbody>
          {names.map((name) => {
            const n = flat.node_configurations[name];
            if (n === undefined) return null;
            const own = root?.node_configurations?.[name] !== undefined;
            const text = n.type === 'char' && typeof n.config === 'string' ? n.config : canonicalJson(n.config);
            return (
              <tr key={name} data-testid="node-config-row" data-name={name}>
                <th>&amp;{name}</th>
                <td>
                  <NodeConfigValue key={`${name}:${text}`} name={name} value={text} isString={n.type === 'char'} apply={apply} readOnly={root === undefined} />
                  <div className="provenance" data-testid="node-config-from">
                    {n.type}, declared in {systemLabel(n.from)}
                    {!own && root !== undefined && ' (a value set here overrides it)'}
                    {own && (
                      <>
                        {' '}
                        <button type="button" className="link" data-testid="node-config-remove" onClick={() => apply({ kind: 'removeNodeConfig', name })}>
                          remove
                        </button>
                      </>
                    )}
                  </div>
                </td>
              </tr>
            );
          })}
        </tbody>
      </table>
      {root !== undefined && <AddNodeConfig catalog={catalog} apply={apply} />}
    </div>
  );
}
