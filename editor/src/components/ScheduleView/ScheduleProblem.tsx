// A refusal of the schedule panel, shown under the control it answers
// (`at`), with what the user can do about it (`children`) beside it.
import type { ReactNode } from 'react';

/** The schedule panel's controls a refusal can answer. */
export type Place = 'mode' | 'chain' | 'compute' | 'plugin' | 'blocks' | 'options';

export interface PlacedProblem {
  at: Place;
  reason: string;
}

export function ScheduleProblem({ problem, at, children }: { problem: PlacedProblem | undefined; at: Place; children?: ReactNode }) {
  if (problem === undefined || problem.at !== at) return null;
  return (
    <div className="field-problem" data-testid="schedule-problem" data-at={at}>
      {problem.reason} {children}
    </div>
  );
}
