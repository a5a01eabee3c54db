// The rules an active trigger's values must keep beyond their catalog
// types (std-blocks.md, ubx/ptrig): a known scheduling policy, a priority
// in the policy's range (0 for SCHED_OTHER, 1..99 for SCHED_FIFO and
// SCHED_RR, as Linux has them), a positive period, and the bounds the
// block itself checks in init (thread name, stack size, autostop, tstats).
// Values of another type than the key's are left to the catalog check.
import type { JsonValue } from '../canonical.js';
import type { ConfigMap } from '../system.js';

export const SCHED_POLICIES = ['SCHED_OTHER', 'SCHED_FIFO', 'SCHED_RR'] as const;
export type SchedPolicy = (typeof SCHED_POLICIES)[number];

/** The priorities a policy takes (Linux's sched_get_priority_min/max). */
export function priorityRange(policy: SchedPolicy): { min: number; max: number } {
  return policy === 'SCHED_OTHER' ? { min: 0, max: 0 } : { min: 1, max: 99 };
}

/** The kernel keeps at most this many characters of a thread's name. */
export const THREAD_NAME_MAX = 15;
/** The smallest stack a thread may be given (glibc's PTHREAD_STACK_MIN); 0 is the default. */
export const STACK_MIN = 16384;

/** A scalar as the runtime reads it: `5` or `{ 5 }`. */
function scalar(v: JsonValue | undefined): JsonValue | undefined {
  return Array.isArray(v) && v.length === 1 ? v[0] : v;
}

const isInt = (v: JsonValue | undefined): v is number => typeof v === 'number' && Number.isInteger(v);

/** Why a binding's values break a rule: the reason and the key it concerns; undefined when they keep them all. */
export function bindingRuleProblem(config: ConfigMap): { reason: string; key: string } | undefined {
  const policyValue = scalar(config['sched_policy']);
  if (policyValue !== undefined && typeof policyValue === 'string' && !(SCHED_POLICIES as readonly string[]).includes(policyValue)) {
    return { key: 'sched_policy', reason: `sched_policy '${policyValue}': ${SCHED_POLICIES.join(', ')} expected` };
  }
  const policy: SchedPolicy = typeof policyValue === 'string' ? (policyValue as SchedPolicy) : 'SCHED_OTHER';
  const range = priorityRange(policy);
  const priority = scalar(config['sched_priority']);
  if (priority === undefined && range.min > 0) {
    return { key: 'sched_priority', reason: `sched_priority must be set for ${policy} (${range.min}..${range.max})` };
  }
  if (isInt(priority) && (priority < range.min || priority > range.max)) {
    const expected = range.min === range.max ? `${range.min} expected` : `${range.min}..${range.max} expected`;
    return { key: 'sched_priority', reason: `sched_priority ${priority} out of range for ${policy} (${expected})` };
  }
  const period = scalar(config['period']);
  if (typeof period === 'object' && period !== null && !Array.isArray(period)) {
    const sec = scalar(period['sec']) ?? 0;
    const usec = scalar(period['usec']) ?? 0;
    if (typeof sec === 'number' && typeof usec === 'number' && (sec < 0 || usec < 0 || (sec === 0 && usec === 0))) {
      return { key: 'period', reason: `period { sec = ${sec}, usec = ${usec} }: a positive duration expected` };
    }
  }
  const name = scalar(config['thread_name']);
  if (typeof name === 'string' && new TextEncoder().encode(name).length > THREAD_NAME_MAX) {
    return { key: 'thread_name', reason: `thread_name '${name}': the kernel keeps at most ${THREAD_NAME_MAX} characters` };
  }
  const stack = scalar(config['stacksize']);
  if (isInt(stack) && stack !== 0 && stack < STACK_MIN)
    return { key: 'stacksize', reason: `stacksize ${stack}: 0 (the default) or at least ${STACK_MIN} bytes expected` };
  const autostop = scalar(config['autostop_steps']);
  if (isInt(autostop) && autostop < 0) return { key: 'autostop_steps', reason: `autostop_steps ${autostop}: 0 (never) or a number of cycles expected` };
  const affinity = config['affinity'];
  const cpus = Array.isArray(affinity) ? affinity : affinity === undefined ? [] : [affinity];
  const bad = cpus.find((c) => isInt(c) && c < 0);
  if (bad !== undefined) return { key: 'affinity', reason: `affinity: CPU ${String(bad)}: a CPU id (0, 1, ...) expected` };
  const mode = scalar(config['tstats_mode']);
  if (isInt(mode) && (mode < 0 || mode > 2)) return { key: 'tstats_mode', reason: `tstats_mode ${mode}: 0 (off), 1 (whole cycle) or 2 (per block) expected` };
  const rate = scalar(config['tstats_output_rate']);
  if (typeof rate === 'number' && rate < 0) return { key: 'tstats_output_rate', reason: `tstats_output_rate ${rate}: seconds >= 0 expected` };
  return undefined;
}
