// A block in the inspector: its type, where it was declared, its
// configuration values (editable) with the system each value was set in
// (inherited or overridden), the catalog's configs left at their defaults,
// its ports, and for a trig its schedule. Mounted once per block (the
// inspector keys it by the block's name): nothing typed for one block shows
// for another.
import {
  configFor,
  configNames,
  findBlockType,
  isTrig,
  nodeConfigChoices,
  shapingConfig,
  type Command,
  type ConfigValue,
  type FlatBlock,
  type Refusal,
} from '@usc/shared-schema';
import { catalogPorts } from '../../canvas/layout';
import { configFlag } from '../../store/composedView';
import type { DocumentStore } from '../../store/documentStore';
import type { DocumentState, SourceLine } from '../../store/state';
import { ScheduleView } from '../ScheduleView/ScheduleView';
import { BlockActions } from './BlockActions';
import { ConfigField } from './ConfigField';
import { DeclaredAt } from './DeclaredAt';
import { systemLabel } from './systemLabel';

export function BlockInspector({
  block,
  doc,
  store,
  onShow,
  apply,
}: {
  block: FlatBlock;
  doc: DocumentState;
  store: DocumentStore;
  onShow: (at: SourceLine) => void;
  apply: (c: Command) => Refusal | undefined;
}) {
  const configuration = doc.flat?.configurations.find((c) => c.name === block.name);
  const config = configuration?.config ?? {};
  const cat = doc.catalog && findBlockType(doc.catalog, block.type);
  const declared = doc.positions?.block(block.name);
  // The shapes (counted configs, port lengths and types) follow the values the runtime sets: `&name` resolved.
  const shaping = cat === undefined || doc.flat === undefined ? config : shapingConfig(doc.flat, cat, config).config;
  const defaults = cat === undefined ? [] : [...configNames(cat, shaping)].filter((k) => !(k in config)).sort();
  const ports = (['in', 'out'] as const).flatMap((dir) => catalogPorts(cat, shaping, dir).map((port) => ({ dir, port })));
  const proto = (key: string) => (cat === undefined ? undefined : configFor(cat, key, shaping));
  const field = (key: string) => {
    const c = proto(key);
    const hint =
      c === undefined ? undefined : `${c.type ?? '?'}${c.max === 0 ? '[]' : c.max === 1 ? '' : `[${c.max ?? ''}]`}${(c.min ?? 0) >= 1 ? ', required' : ''}`;
    const choices = doc.flat === undefined ? [] : nodeConfigChoices(doc.flat, doc.catalog, block.name, key);
    return (
      <ConfigField
        key={key}
        block={block.name}
        configKey={key}
        value={config[key] as ConfigValue | undefined}
        isString={c?.type === 'char'}
        typeHint={hint}
        apply={apply}
        readOnly={doc.document === undefined}
        nodeConfigs={choices}
        flagged={configFlag(doc.problems, block.name, key)}
        defaultValue={c?.default}
      />
    );
  };
  // Keys of this block the root's remove entries take away (a remove without keys takes them all).
  const removes = (doc.document?.root.remove?.configurations ?? []).filter((r) => r.name === block.name);
  const removedKeys = new Set(removes.some((r) => r.keys === undefined) ? defaults : removes.flatMap((r) => r.keys ?? []));
  const trig = doc.flat !== undefined && isTrig({ flat: doc.flat, catalog: doc.catalog }, block.name);
  return (
    <>
      <h3 data-testid="inspector-name">{block.name}</h3>
      <dl>
        <dt>type</dt>
        <dd data-testid="inspector-type">
          {block.type}
          {cat ? ` (${cat.kind})` : ' (not in the catalog)'}
        </dd>
        <dt>declared in</dt>
        <dd data-testid="inspector-from">
          {block.from === '' ? 'root' : `subsystem ${block.from} (inherited)`}
          <DeclaredAt where={declared} onShow={onShow} />
        </dd>
      </dl>
      {cat?.doc && <p className="doc">{cat.doc}</p>}
      {doc.document !== undefined && <BlockActions name={block.name} own={(doc.document.root.blocks ?? []).some((b) => b.name === block.name)} apply={apply} />}
      <h4>Configuration</h4>
      {Object.keys(config).length === 0 && defaults.length === 0 && <p className="hint">no configuration</p>}
      <table className="configs">
        <tbody>
          {Object.keys(config)
            .sort()
            .map((key) => {
              const from = configuration?.from[key] ?? '';
              const override = from !== block.from;
              return (
                <tr key={key} data-testid="config-row" data-key={key}>
                  <th>{key}</th>
                  <td>
                    {field(key)}
                    <div className={`provenance${override ? ' override' : ''}`} data-testid="config-from">
                      set in {systemLabel(from)}
                      {override ? ' (override)' : ''}
                    </div>
                  </td>
                </tr>
              );
            })}
          {defaults.map((key) => (
            <tr key={key} className="default" data-testid="config-row" data-key={key}>
              <th>{key}</th>
              <td>
                {field(key)}
                {removedKeys.has(key) ? (
                  <div className="provenance override" data-testid="config-from">
                    removed here{' '}
                    <button type="button" className="link" onClick={() => apply({ kind: 'restore', what: { kind: 'configuration', name: block.name, key } })}>
                      restore
                    </button>
                  </div>
                ) : (
                  <div className="provenance">not set</div>
                )}
              </td>
            </tr>
          ))}
        </tbody>
      </table>
      {trig && doc.flat !== undefined && <ScheduleView trig={block.name} doc={doc} store={store} />}
      <h4>Ports</h4>
      {ports.length === 0 && <p className="hint">{cat ? 'no ports' : 'unknown to the catalog'}</p>}
      <table className="ports">
        <tbody>
          {ports.map(({ dir, port }) => (
            <tr key={`${dir}:${port.name}`} data-testid="port-row" data-port={`${dir}:${port.name}`}>
              <th>{port.name}</th>
              <td>{dir === 'in' ? 'input' : 'output'}</td>
              <td>{port.type ?? '?'}</td>
              <td>len {port.len}</td>
              <td>
                {dir === 'out' && doc.document !== undefined && (
                  <button
                    type="button"
                    className="link"
                    title="export this port to a POSIX message queue (read it with ubx-mq)"
                    data-testid="export-port"
                    onClick={() => apply({ kind: 'exportPort', src: `${block.name}.${port.name}` })}
                  >
                    → mqueue
                  </button>
                )}
              </td>
            </tr>
          ))}
        </tbody>
      </table>
    </>
  );
}
