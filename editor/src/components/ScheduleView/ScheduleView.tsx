// A trig block's schedule, in one of two ways the user picks: chain0
// written here (the blocks it steps, in order, entry by entry: add, move,
// remove, num_steps, every; or filled once from the dataflow order), or
// computed by a plugin from a `schedules` entry of the root (the plugin,
// the blocks to schedule, default every block of the trig's level, and the
// plugin's options, each editable), with the order compose() computed and
// its warnings. Every refusal shows under the control it answers.
import { canonicalJson, chainAdd, chainOf, parseValueInput, scheduleOf, type ChainItem, type Command, type ConfigMap } from '@usc/shared-schema';
import { useState } from 'react';
import type { DocumentStore } from '../../store/documentStore';
import type { DocumentState } from '../../store/state';
import { ChainEntries } from './ChainEntries';
import { ScheduleProblem, type Place, type PlacedProblem } from './ScheduleProblem';

export function ScheduleView({ trig, doc, store }: { trig: string; doc: DocumentState; store: DocumentStore }) {
  const [problem, setProblem] = useState<PlacedProblem | undefined>(undefined);
  // The way the user picked while nothing is written for it yet (a computed schedule whose blocks are still to list).
  const [picked, setPicked] = useState<'hand' | 'computed' | undefined>(undefined);
  const [adding, setAdding] = useState('');
  const [optionsDraft, setOptionsDraft] = useState<string | undefined>(undefined);
  const [pluginDraft, setPluginDraft] = useState<string | undefined>(undefined);
  if (doc.flat === undefined) return null;
  const flat = doc.flat;
  const editable = doc.document !== undefined;
  const entry = doc.document === undefined ? undefined : scheduleOf(doc.document.root, trig);
  const computed = entry !== undefined || picked === 'computed';
  const items = chainOf(flat, trig);

  /** Applies a command of this panel; its refusal shows at `at`, the panel's other reasons go. */
  const act = (at: Place, command: Command): boolean => {
    const refused = store.apply(command);
    setProblem(refused === undefined ? undefined : { at, reason: refused.reason });
    return refused === undefined;
  };
  const write = (next: ChainItem[]): void => void act('chain', { kind: 'setChain', trig, items: next });
  /** The schedules entry with `change` over what it says now (blocks undefined: every block of the level). */
  const schedule = (at: Place, change: { plugin?: string; blocks?: string[] | undefined; options?: ConfigMap | undefined }): boolean =>
    act(at, {
      kind: 'setSchedule',
      trig,
      plugin: change.plugin ?? entry?.plugin,
      blocks: 'blocks' in change ? change.blocks : entry?.blocks,
      options: 'options' in change ? change.options : (entry?.options as ConfigMap | undefined),
    });

  const pickHand = (): void => {
    setPicked('hand');
    if (entry !== undefined) act('mode', { kind: 'clearSchedule', trig });
    else setProblem(undefined);
  };
  const pickComputed = (): void => {
    setPicked('computed');
    // Over every block of the level; refused (a subsystem without a trig of its own), the reason shows at the blocks to list.
    act('blocks', { kind: 'setSchedule', trig });
  };
  const compute = (): void => {
    const r = store.dataflowChain(trig);
    if (r.ok) write(r.items);
    else setProblem({ at: 'compute', reason: r.refusal.reason });
  };
  const commitOptions = (): void => {
    if (optionsDraft === undefined) return;
    const parsed = optionsDraft.trim() === '' ? { ok: true as const, value: {} } : parseValueInput(optionsDraft);
    if (!parsed.ok) return setProblem({ at: 'options', reason: parsed.reason });
    const v = parsed.value;
    if (typeof v !== 'object' || v === null || Array.isArray(v))
      return setProblem({ at: 'options', reason: 'expected a table of named values, e.g. { chain = 0 }' });
    if (schedule('options', { options: v as ConfigMap })) setOptionsDraft(undefined);
  };
  const commitPlugin = (): void => {
    if (pluginDraft === undefined) return;
    // Back to the plugin written: nothing to change, the reason about the other one goes.
    if (pluginDraft === (entry?.plugin ?? 'dataflow')) {
      setPluginDraft(undefined);
      setProblem(undefined);
    } else if (schedule('plugin', { plugin: pluginDraft })) setPluginDraft(undefined);
  };

  const listed = entry?.blocks;
  const candidates = flat.blocks.map((b) => b.name).filter((n) => n !== trig && !(computed && (listed ?? []).includes(n)));
  const addBlock = (): void => {
    if (adding === '') return;
    const ok = computed
      ? schedule('blocks', { blocks: [...(listed ?? []), adding] })
      : act('chain', { kind: 'setChain', trig, items: chainAdd(items, adding) });
    if (ok) setAdding('');
  };
  // What compose() says about this schedule (a cycle broken, an edge ignored), shown with it.
  const warnings = doc.problems.filter((p) => p.text.includes(`schedule of '${trig}'`));
  const optionsText = entry?.options === undefined ? '' : canonicalJson(entry.options);

  return (
    <div className="schedule" data-testid="schedule" data-trig={trig} data-mode={computed ? 'computed' : 'hand'}>
      <h4>Schedule</h4>
      <div className="schedule-mode" role="radiogroup" aria-label={`how the schedule of ${trig} is made`}>
        <label>
          <input type="radio" name={`schedule-mode-${trig}`} checked={!computed} disabled={!editable} data-testid="schedule-hand" onChange={pickHand} /> chain0
          written here
        </label>
        <label>
          <input type="radio" name={`schedule-mode-${trig}`} checked={computed} disabled={!editable} data-testid="schedule-dataflow" onChange={pickComputed} />{' '}
          computed by a plugin (a <code>schedules</code> entry)
        </label>
      </div>
      <ScheduleProblem problem={problem} at="mode" />
      {computed ? (
        <div className="schedule-computed" data-testid="schedule-computed">
          <label>
            plugin{' '}
            <input
              className="value-input"
              value={pluginDraft ?? entry?.plugin ?? 'dataflow'}
              disabled={!editable}
              aria-label={`schedule plugin of ${trig}`}
              data-testid="schedule-plugin"
              onChange={(e) => setPluginDraft(e.target.value)}
              onBlur={commitPlugin}
              onKeyDown={(e) => e.key === 'Enter' && commitPlugin()}
            />
          </label>
          <ScheduleProblem problem={problem} at="plugin" />
          <div className="schedule-blocks">
            blocks to schedule:{' '}
            {listed === undefined ? (
              <span className="hint" data-testid="schedule-blocks-default">
                {entry === undefined ? 'none listed yet' : 'every block of its level (each subsystem by its trig)'}
              </span>
            ) : (
              <ul data-testid="schedule-blocks">
                {listed.map((b) => (
                  <li key={b} data-testid="schedule-block" data-block={b}>
                    <code>{b}</code>{' '}
                    {editable && (
                      <button
                        type="button"
                        className="link"
                        aria-label={`do not schedule ${b}`}
                        onClick={() => schedule('blocks', { blocks: listed.length === 1 ? undefined : listed.filter((x) => x !== b) })}
                      >
                        ×
                      </button>
                    )}
                  </li>
                ))}
              </ul>
            )}
          </div>
          {editable && <AddBlock candidates={candidates} adding={adding} setAdding={setAdding} onAdd={addBlock} label="list a block to schedule…" />}
          <ScheduleProblem problem={problem} at="blocks" />
          <label>
            options{' '}
            <input
              className="value-input"
              value={optionsDraft ?? optionsText}
              placeholder="{ name = value }"
              disabled={!editable || entry === undefined}
              aria-label={`schedule options of ${trig}`}
              data-testid="schedule-options"
              onChange={(e) => setOptionsDraft(e.target.value)}
              onBlur={commitOptions}
              onKeyDown={(e) => e.key === 'Enter' && commitOptions()}
            />
          </label>
          <ScheduleProblem problem={problem} at="options" />
          <p className="hint">order computed:</p>
          {items.length === 0 && <p className="hint">the chain is empty</p>}
          <ChainEntries items={items} editable={false} onWrite={write} />
        </div>
      ) : (
        <>
          {items.length === 0 && <p className="hint">the chain is empty</p>}
          <ChainEntries items={items} editable={editable} onWrite={write} />
          <ScheduleProblem problem={problem} at="chain" />
          {editable && (
            <>
              <AddBlock candidates={candidates} adding={adding} setAdding={setAdding} onAdd={addBlock} label="add a block…" />
              <button type="button" data-testid="chain-compute" title="fill the chain with the order the dataflow plugin computes" onClick={compute}>
                Compute from dataflow
              </button>
              <ScheduleProblem problem={problem} at="compute">
                <button
                  type="button"
                  className="link"
                  data-testid="schedule-list-blocks"
                  onClick={() => {
                    setPicked('computed');
                    setProblem(problem === undefined ? undefined : { at: 'blocks', reason: problem.reason });
                  }}
                >
                  list the blocks to schedule
                </button>
              </ScheduleProblem>
            </>
          )}
        </>
      )}
      {warnings.map((w) => (
        <div key={w.text} className={`field-problem ${w.severity}`} data-testid="schedule-warning">
          {w.text}
        </div>
      ))}
    </div>
  );
}

function AddBlock({
  candidates,
  adding,
  setAdding,
  onAdd,
  label,
}: {
  candidates: string[];
  adding: string;
  setAdding: (b: string) => void;
  onAdd: () => void;
  label: string;
}) {
  return (
    <div className="chain-add">
      <select value={adding} onChange={(e) => setAdding(e.target.value)} aria-label={label} data-testid="chain-add-block">
        <option value="">{label}</option>
        {candidates.map((n) => (
          <option key={n} value={n}>
            {n}
          </option>
        ))}
      </select>
      <button type="button" disabled={adding === ''} data-testid="chain-add" onClick={onAdd}>
        Add
      </button>
    </div>
  );
}
