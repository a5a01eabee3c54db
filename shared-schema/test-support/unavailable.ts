// A test that cannot run on this machine (a tool it compares against is
// missing) is reported as skipped with the reason, so a developer sees it;
// under CI (CI set, and not "false" or "0") it is a failure instead, so
// coverage never vanishes silently there (make setup installs every tool).
import { it } from 'vitest';

/** Is this a CI run, where a skip counts as a failure? */
export function underCi(env: NodeJS.ProcessEnv = process.env): boolean {
  const ci = env.CI;
  return ci !== undefined && ci !== '' && ci !== 'false' && ci !== '0';
}

/** Registers the place of tests that cannot run: skipped with `reason`, or failing with it under CI. */
export function unavailable(reason: string): void {
  if (underCi()) {
    it(reason, () => {
      throw new Error(`${reason}: under CI a skipped test is a failure (make setup installs what it needs)`);
    });
  } else {
    it.skip(reason, () => {});
  }
}
