// The form that binds an active trigger to a candidate, or changes a
// binding: one field per config of the trigger type (typed per the
// catalog). Text that is no value, or a binding the deploy commands refuse
// (catalog types, the design's rules, compose()), shows the reason under
// its field (or under the form) and the form keeps what was typed.
// Enter applies, Escape cancels.
import type { Catalog, CatalogBlock, ConfigMap, Refusal } from '@usc/shared-schema';
import { useMemo, useState } from 'react';
import { ProblemNote } from './ProblemNote';
import { bindingFields, fieldTexts, fieldValues, refusedKey, type BindingField } from './bindingFields';

export interface BindingFormProps {
  /** The candidate trig it binds (shown). */
  trig: string;
  /** The active trigger types the catalog has (a choice when binding anew). */
  types: readonly CatalogBlock[];
  catalog: Catalog | undefined;
  /** Set when changing a binding: its block, type and values. */
  binding?: { block: string; type: string; config: ConfigMap } | undefined;
  /** Applies the binding; the refusal, if refused. */
  onSubmit: (b: { type: string; name: string | undefined; config: ConfigMap }) => Refusal | undefined;
  onCancel: () => void;
}

function FieldInput({ field, texts, setText }: { field: BindingField; texts: Record<string, string>; setText: (k: string, v: string) => void }) {
  const common = { 'data-testid': 'deploy-field', 'data-key': field.key, 'aria-label': field.key, title: `${field.type}${field.doc ? `: ${field.doc}` : ''}` };
  if (field.input === 'struct') {
    return (
      <span className="struct-fields">
        {(field.fields ?? []).map((name) => (
          <label key={name}>
            {name}{' '}
            <input
              {...common}
              data-field={name}
              aria-label={`${field.key}.${name}`}
              inputMode="numeric"
              value={texts[`${field.key}.${name}`] ?? ''}
              onChange={(e) => setText(`${field.key}.${name}`, e.target.value)}
            />
          </label>
        ))}
      </span>
    );
  }
  if (field.input === 'choice') {
    return (
      <select {...common} value={texts[field.key] ?? ''} onChange={(e) => setText(field.key, e.target.value)}>
        <option value="">(default)</option>
        {(field.choices ?? []).map((c) => (
          <option key={c} value={c}>
            {c}
          </option>
        ))}
      </select>
    );
  }
  return (
    <input
      {...common}
      placeholder="default"
      inputMode={field.input === 'text' ? 'text' : 'numeric'}
      value={texts[field.key] ?? ''}
      onChange={(e) => setText(field.key, e.target.value)}
    />
  );
}

export function BindingForm({ trig, types, catalog, binding, onSubmit, onCancel }: BindingFormProps) {
  const [type, setType] = useState(binding?.type ?? types[0]?.type ?? 'ubx/ptrig');
  const [name, setName] = useState('');
  const proto = types.find((t) => t.type === type) ?? catalog?.blocks.find((b) => b.type === type);
  const fields = useMemo(() => (proto === undefined ? [] : bindingFields(proto, catalog)), [proto, catalog]);
  const [texts, setTexts] = useState<Record<string, string>>(() => fieldTexts(fields, binding?.config ?? {}));
  const [problems, setProblems] = useState<Record<string, string>>({});
  const [formProblem, setFormProblem] = useState<string | undefined>(undefined);
  const setText = (k: string, v: string): void => setTexts((t) => ({ ...t, [k]: v }));

  const submit = (): void => {
    const values = fieldValues(fields, texts);
    if (!values.ok) {
      setProblems(values.problems);
      setFormProblem(undefined);
      return;
    }
    // Keys the form does not show (a hand-written file's) are kept.
    const shown = new Set(fields.map((f) => f.key));
    const kept = Object.fromEntries(Object.entries(binding?.config ?? {}).filter(([k]) => !shown.has(k)));
    const refused = onSubmit({ type, name: name.trim() === '' ? undefined : name.trim(), config: { ...kept, ...values.config } });
    const key = refused === undefined ? undefined : refusedKey(refused.path);
    setProblems(refused !== undefined && key !== undefined && shown.has(key) ? { [key]: refused.reason } : {});
    setFormProblem(refused !== undefined && (key === undefined || !shown.has(key)) ? refused.reason : undefined);
  };

  return (
    <form
      className="binding-form"
      data-testid="binding-form"
      data-trig={trig}
      onSubmit={(e) => {
        e.preventDefault();
        submit();
      }}
      onKeyDown={(e) => {
        if (e.key === 'Escape') onCancel();
      }}
    >
      <h4>{binding === undefined ? `Bind an active trigger to ${trig}` : `Change ${binding.block}`}</h4>
      {binding === undefined && (
        <div className="binding-row">
          <label>
            type{' '}
            <select data-testid="binding-type" value={type} onChange={(e) => setType(e.target.value)}>
              {types.map((t) => (
                <option key={t.type} value={t.type}>
                  {t.type}
                </option>
              ))}
            </select>
          </label>
          <label>
            name <input data-testid="binding-name" placeholder="from the type" value={name} onChange={(e) => setName(e.target.value)} />
          </label>
        </div>
      )}
      <table className="binding-fields">
        <tbody>
          {fields.map((f) => (
            <tr key={f.key} data-testid="deploy-field-row" data-key={f.key}>
              <th title={f.doc}>
                {f.key}
                <div className="type">{f.type}</div>
              </th>
              <td>
                <FieldInput field={f} texts={texts} setText={setText} />
                <ProblemNote text={problems[f.key]} testId="deploy-field-problem" dataKey={f.key} />
              </td>
            </tr>
          ))}
        </tbody>
      </table>
      <ProblemNote text={formProblem} testId="deploy-form-problem" />
      <div className="binding-row">
        <button type="submit" data-testid="binding-submit">
          {binding === undefined ? 'Bind' : 'Apply'}
        </button>
        <button type="button" onClick={onCancel} data-testid="binding-cancel">
          Cancel
        </button>
      </div>
    </form>
  );
}
