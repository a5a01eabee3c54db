// @vitest-environment jsdom
// The deploy view over a real store: binding a ptrig to the system's trig
// through the form writes it into the deploy document (its values, its
// chain stepping the trig); a value the deploy commands refuse shows the
// store's refusal under its field and the deploy document stays as it was;
// unbinding takes the binding away; the served deploy.usc opens beside.
import { act, cleanup, fireEvent, screen, waitFor, within } from '@testing-library/react';
import { afterEach, describe, expect, it } from 'vitest';
import { exampleStore, renderWithStore, type TestStore } from '../../test-support/storeHarness';
import { DeployView } from './DeployView';

afterEach(cleanup);

/** How long a wait for the store may take (it ends at the event; this bounds it). */
const WAIT = { timeout: 30_000 };

async function deployView(): Promise<TestStore> {
  const store = await exampleStore('flat/pid/system.usc');
  renderWithStore(store, (doc) => <DeployView doc={doc} store={store} />);
  return store;
}

/** Opens the form for `trig` and fills it: struct fields as `key.field`, others by key. */
function bind(trig: string, values: Record<string, string>): void {
  const candidate = screen.getAllByTestId('trigger-candidate').find((c) => c.getAttribute('data-name') === trig) as HTMLElement;
  fireEvent.click(within(candidate).getByTestId('bind-trigger'));
  const form = screen.getByTestId('binding-form');
  for (const [label, text] of Object.entries(values)) fireEvent.change(within(form).getByLabelText(label), { target: { value: text } });
  fireEvent.click(within(form).getByTestId('binding-submit'));
}

const deployBlocks = (store: TestStore) => store.getState().deploy?.system.blocks ?? [];
const deployConfig = (store: TestStore, block: string) => store.getState().deploy?.system.configurations?.find((c) => c.name === block)?.config;

// Generous bounds: each test reads documents with the Lua VM, on a loaded machine.
describe('DeployView', { timeout: 60_000 }, () => {
  it('offers the top trig and binds a ptrig to it with the values typed', async () => {
    const store = await deployView();
    expect(screen.getAllByTestId('trigger-candidate').map((c) => c.getAttribute('data-name'))).toEqual(['trig']);
    bind('trig', { 'period.sec': '0', 'period.usec': '1000', sched_policy: 'SCHED_FIFO', sched_priority: '50' });
    expect(store.getState().refusal).toBeUndefined();
    const [ptrig] = deployBlocks(store);
    expect(ptrig?.type).toBe('ubx/ptrig');
    const config = deployConfig(store, ptrig?.name ?? '');
    expect(config).toMatchObject({ period: { sec: 0, usec: 1000 }, sched_policy: 'SCHED_FIFO', sched_priority: 50 });
    expect(JSON.stringify(config?.['chain0'])).toContain('"#trig"');
    expect(screen.getByTestId('trigger-candidate').getAttribute('data-bound')).toBe('true');
    expect(screen.getAllByTestId('deploy-binding').map((b) => b.getAttribute('data-block'))).toEqual([ptrig?.name]);
  });

  it('shows the refusal of a priority out of range under its field and keeps the deploy document', async () => {
    const store = await deployView();
    const before = store.getState().deploy;
    bind('trig', { 'period.sec': '0', 'period.usec': '1000', sched_policy: 'SCHED_FIFO', sched_priority: '150' });
    const reason = store.getState().refusal?.reason;
    expect(reason).toMatch(/config 'sched_priority': 150, expected 1\.\.99 \(when sched_policy is "SCHED_FIFO"\)$/);
    const problem = screen.getAllByTestId('deploy-field-problem').find((p) => p.getAttribute('data-key') === 'sched_priority');
    expect(problem?.textContent).toContain(reason);
    expect(store.getState().deploy).toBe(before);
    expect((within(screen.getByTestId('binding-form')).getByLabelText('sched_priority') as HTMLInputElement).value).toBe('150');
  });

  it('unbinds a binding', async () => {
    const store = await deployView();
    bind('trig', { 'period.sec': '1', 'period.usec': '0' });
    expect(deployBlocks(store)).toHaveLength(1);
    fireEvent.click(screen.getByTestId('binding-unbind'));
    expect(deployBlocks(store)).toEqual([]);
    expect(screen.queryAllByTestId('deploy-binding')).toEqual([]);
    expect(screen.getByTestId('trigger-candidate').getAttribute('data-bound')).toBe('false');
  });

  it('opens the served deploy.usc beside the system and lists its binding', async () => {
    const store = await deployView();
    await act(async () => fireEvent.click(screen.getByTestId('deploy-open-beside')));
    await waitFor(() => expect(deployBlocks(store).map((b) => b.type)).toEqual(['ubx/ptrig']), WAIT);
    expect(deployConfig(store, 'ptrig')).toMatchObject({ period: { sec: 0, usec: 10000 }, sched_policy: 'SCHED_FIFO', sched_priority: 50 });
    expect(screen.getAllByTestId('deploy-binding').map((b) => b.getAttribute('data-block'))).toEqual(['ptrig']);
  });
});
