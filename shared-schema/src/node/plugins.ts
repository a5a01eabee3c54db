// Executable schedule plugins for Node (the CLI): found on the plugin path
// and run as the runtime runs them (rule book section 5): `timeout -k 1
// SECS D/NAME`, the request and the flat model as one line of canonical
// JSON on stdin, the answer on stdout, stderr discarded.
import { spawnSync } from 'node:child_process';
import { accessSync, constants, statSync } from 'node:fs';
import { join } from 'node:path';
import { canonicalJson } from '../canonical.js';
import { jsonSyntaxMessage } from '../json-text.js';
import { SchedulePluginError, type SchedulePlugin } from '../plugin.js';

function executable(path: string): boolean {
  try {
    accessSync(path, constants.X_OK);
    return statSync(path).isFile();
  } catch {
    return false;
  }
}

/**
 * The executable plugins of `dirs` by name, resolved when a schedule asks
 * for one (the first `D/NAME` that is an executable regular file). Lua
 * module plugins (`D/NAME.lua`) run in the runtime only.
 */
export function executablePlugins(dirs: readonly string[], timeoutSeconds = 10): Record<string, SchedulePlugin> {
  const find = (name: string): string | undefined => {
    if (name.includes('/')) return undefined;
    for (const d of dirs) if (d !== '' && executable(join(d, name))) return join(d, name);
    return undefined;
  };
  return new Proxy({} as Record<string, SchedulePlugin>, {
    get(_target, name) {
      if (typeof name !== 'string') return undefined;
      const path = find(name);
      if (path === undefined) return undefined;
      return (input: Parameters<SchedulePlugin>[0]): unknown => {
        const r = spawnSync('timeout', ['-k', '1', String(timeoutSeconds), path], {
          input: `${canonicalJson({ request: input.request, system: input.system })}\n`,
          encoding: 'utf8',
          stdio: ['pipe', 'pipe', 'ignore'],
        });
        if (r.status === 124) throw new SchedulePluginError(`timed out after ${timeoutSeconds} s`);
        if (r.status !== 0) throw new SchedulePluginError(`failed (exit status ${r.status ?? 'killed'})`);
        try {
          return JSON.parse(r.stdout);
        } catch {
          throw new SchedulePluginError(`answered ${jsonSyntaxMessage(r.stdout)}`);
        }
      };
    },
  });
}
