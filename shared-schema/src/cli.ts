// The `usc` command line: validate, flatten, convert and schedule usc
// systems with the same rules as the runtime (Node only).
import { CatalogSchema, type Catalog } from './catalog.js';
import type { JsonValue } from './canonical.js';
import { compose } from './compose.js';
import { formatDiagnostic, hasErrors, type Diagnostic } from './diagnostics.js';
import { flatToJson } from './flat.js';
import { flattenRead } from './flatten.js';
import { isAbsolute, join } from 'node:path';
import { nodeFiles, nodeReadable } from './node/files.js';
import { nodeReader } from './node/isolated.js';
import { executablePlugins } from './node/plugins.js';
import { printable } from './printable.js';
import type { ReadResult } from './usc-reader.js';
import { writeJsonModel, writeUsc } from './usc-writer.js';

export interface CliIo {
  out(text: string): void;
  err(text: string): void;
  cwd: string;
  env: Record<string, string | undefined>;
}

const USAGE = `usage: usc COMMAND [OPTIONS] FILE...
  usc validate [--catalog FILE] [--werror] FILE...   check each file (and what it loads)
  usc flatten  [--catalog FILE] [--werror] FILE...   the flat model of FILE... merged as ubx-launch -c a,b
  usc convert  FILE --to usc|json                     write FILE's system in the other format
  usc schedule [--catalog FILE] FILE...               print the computed trigger chains
options: --usc-path DIR (repeatable; then UBX_USC_PATH),
         --plugin-path DIR (repeatable; then UBX_PLUGIN_PATH): executable schedule plugins`;

interface Args {
  files: string[];
  catalog: string | undefined;
  werror: boolean;
  to: string | undefined;
  uscPath: string[];
  pluginPath: string[];
}

function parseArgs(argv: readonly string[]): Args | string {
  const a: Args = { files: [], catalog: undefined, werror: false, to: undefined, uscPath: [], pluginPath: [] };
  for (let i = 0; i < argv.length; i++) {
    const x = argv[i] as string;
    const next = (): string | undefined => argv[++i];
    if (x === '--catalog') a.catalog = next();
    else if (x === '--werror' || x === '-werror') a.werror = true;
    else if (x === '--to') a.to = next();
    else if (x === '--usc-path' || x === '--plugin-path') {
      const d = next();
      if (d !== undefined) (x === '--usc-path' ? a.uscPath : a.pluginPath).push(d);
    } else if (x.startsWith('-')) return `unknown option '${x}'`;
    else a.files.push(...x.split(',').filter((f) => f !== ''));
  }
  if (argv.includes('--catalog') && a.catalog === undefined) return '--catalog needs a file';
  return a;
}

function loadCatalog(path: string, io: CliIo): Catalog | string {
  let text: string | undefined;
  try {
    text = nodeFiles(io.cwd).read(path);
  } catch (e) {
    return `${path}: ${e instanceof Error ? e.message : String(e)}`;
  }
  if (text === undefined) return `cannot read catalog '${path}'`;
  try {
    const r = CatalogSchema.safeParse(JSON.parse(text));
    return r.success ? r.data : `${path}: not a block catalog: ${r.error.issues[0]?.message ?? ''}`;
  } catch (e) {
    return `${path}: invalid JSON: ${e instanceof Error ? e.message : String(e)}`;
  }
}

function report(ds: readonly Diagnostic[], io: CliIo, werror: boolean): boolean {
  // Names and keys from a usc file reach compose's and check's messages too: no raw control bytes on a terminal.
  for (const d of ds) io.err(`${printable(formatDiagnostic(d, werror))}\n`);
  return hasErrors(ds);
}

/** Runs the CLI; returns the exit status (0 ok, 1 bad input, 2 bad usage). */
export async function main(argv: readonly string[], io: CliIo): Promise<number> {
  const [command, ...rest] = argv;
  const args = parseArgs(rest);
  if (command === undefined || command === '--help' || command === '-h') {
    io.out(`${USAGE}\n`);
    return command === undefined ? 2 : 0;
  }
  if (typeof args === 'string') {
    io.err(`usc: ${args}\n${USAGE}\n`);
    return 2;
  }
  if (args.files.length === 0) {
    io.err(`usc: no FILE given\n${USAGE}\n`);
    return 2;
  }
  let catalog: Catalog | undefined;
  if (args.catalog !== undefined) {
    const c = loadCatalog(args.catalog, io);
    if (typeof c === 'string') {
      io.err(`usc: ${c}\n`);
      return 1;
    }
    catalog = c;
  }
  const searchPath = [...args.uscPath, ...(io.env['UBX_USC_PATH'] ?? '').split(':').filter((d) => d !== '')];
  // The usc files run in a worker thread that the reader's watchdog can stop (time and memory limits).
  const reader = nodeReader({ cwd: io.cwd });
  const readFiles = async (files: readonly string[]): Promise<ReadResult> =>
    (await reader.read(files, undefined, { searchPath, print: (l) => io.err(`${l}\n`) })).result;
  try {
    return await runCommand(command, args, io, readFiles, { catalog, searchPath });
  } finally {
    reader.close();
  }
}

async function runCommand(
  command: string,
  args: Args,
  io: CliIo,
  readFiles: (files: readonly string[]) => Promise<ReadResult>,
  { catalog, searchPath }: { catalog: Catalog | undefined; searchPath: string[] },
): Promise<number> {
  const pluginPath = [...args.pluginPath, ...(io.env['UBX_PLUGIN_PATH'] ?? '').split(':').filter((d) => d !== '')].map((d) =>
    isAbsolute(d) ? d : join(io.cwd, d),
  );
  const options = {
    catalog,
    readable: nodeReadable(io.cwd),
    werror: args.werror,
    searchPath,
    plugins: executablePlugins(pluginPath),
    pluginPath: [...args.pluginPath, ...(io.env['UBX_PLUGIN_PATH'] ?? '').split(':').filter((d) => d !== '')],
  };
  switch (command) {
    case 'validate': {
      let bad = false;
      for (const file of args.files) {
        const r = flattenRead(await readFiles([file]), options);
        if (report(r.diagnostics, io, args.werror)) bad = true;
        else io.out(`${file}: ok\n`);
      }
      return bad ? 1 : 0;
    }
    case 'flatten': {
      const r = flattenRead(await readFiles(args.files), options);
      const bad = report(r.diagnostics, io, args.werror);
      if (bad || r.flat === undefined) return 1;
      io.out(flatToJson(r.flat));
      return 0;
    }
    case 'convert': {
      if (args.to !== 'usc' && args.to !== 'json') {
        io.err('usc: convert needs --to usc or --to json\n');
        return 2;
      }
      if (args.files.length !== 1) {
        io.err('usc: convert takes one FILE\n');
        return 2;
      }
      const r = await readFiles(args.files);
      if (report(r.diagnostics, io, false)) return 1;
      const system = r.files[r.roots[0] as string]?.system ?? {};
      io.out(args.to === 'usc' ? writeUsc(system) : writeJsonModel(system));
      return 0;
    }
    case 'schedule': {
      const read = await readFiles(args.files);
      if (report(read.diagnostics, io, false)) return 1;
      const r = compose(read.roots, read.files, options);
      if (report(r.diagnostics, io, args.werror)) return 1;
      if (r.schedules.length === 0) io.out('no schedules\n');
      for (const s of r.schedules) {
        for (const key of Object.keys(s.chains).sort()) {
          const entries = s.chains[key] as JsonValue;
          const list = Array.isArray(entries) ? entries : [];
          const names = list.map((e) => (typeof e === 'object' && e !== null && !Array.isArray(e) ? String(e['b']) : String(e)));
          io.out(`${s.trig}.${key} (${s.plugin}, from '${s.from}'): ${names.join(' ')}\n`);
        }
      }
      return 0;
    }
    default:
      io.err(`usc: unknown command '${command}'\n${USAGE}\n`);
      return 2;
  }
}

/** The usc CLI on the real process. */
export async function run(): Promise<void> {
  const code = await main(process.argv.slice(2), {
    out: (t) => process.stdout.write(t),
    err: (t) => process.stderr.write(t),
    // npx runs bins from the package directory; INIT_CWD is where the user ran it.
    cwd: process.env['INIT_CWD'] ?? process.cwd(),
    env: process.env,
  });
  process.exitCode = code;
}
