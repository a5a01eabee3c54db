// The usc reader: runs .usc files in a sandboxed Lua VM (wasmoon-lua5.1:
// the C Lua 5.1 compiled to WebAssembly, the same in the browser and in
// Node, with the runtime's LuaJIT's number semantics) and reads .json
// models, giving every file's system as data. See README.md for why this
// VM and what the sandbox allows.
import { LuaApi, LuaGlobal } from 'wasmoon-lua5.1';
import { diagnostic, formatDiagnostic, uscLine, type Diagnostic } from './diagnostics.js';
import { parseJsonText } from './json-text.js';
import { DEFAULT_MAX_MEMORY, DEFAULT_MAX_STEPS, DEFAULT_MAX_TIME, MAX_FILE_BYTES, TOO_LARGE, secondsText } from './limits.js';
import { normalizePath, resolveLoad, loadCandidates, type FileProvider } from './paths.js';
import { printable } from './printable.js';
import { systemMounts, type System } from './system.js';
import { USC_PRELUDE } from './usc-prelude.lua.js';
import { USC_UTILS } from './usc-utils.lua.js';
import { validateShape, type SourceContext } from './validate.js';

/** One file of a model as read: its text (for lines) and its system. */
export interface ModelFile {
  /** As given or as bd.load resolved it. */
  path: string;
  kind: 'usc' | 'json';
  text: string;
  system: System;
  /** For each `load` path written in this file: the file it resolved to. */
  loads: Record<string, string>;
}

/** Every file of a model, by path. */
export type ModelFiles = Record<string, ModelFile>;

export interface ReadOptions {
  /** UBX_USC_PATH entries, searched after the loading file's directory. */
  searchPath?: readonly string[] | undefined;
  /** Lua instructions a read may execute (all files together), a byte of library work counting as one. Default 20,000,000. */
  maxSteps?: number | undefined;
  /** Bytes the Lua VM may allocate. Default 64 MiB. */
  maxMemory?: number | undefined;
  /** Milliseconds the read may take, checked between Lua instructions. Default 10,000 (the worker's watchdog also stops C work). */
  maxTime?: number | undefined;
  /** Called with each file as its reading begins, and with the loading file again when a load returns (the worker's watchdog names it). */
  onFile?: ((path: string) => void) | undefined;
  /** Where `print` in a usc file goes (the runtime writes to stderr). Default: dropped. */
  print?: ((line: string) => void) | undefined;
  /** URL or path of the Lua VM's wasm file; a bundler gives it (`wasmoon-lua5.1/dist/liblua5.1.wasm?url`). */
  wasmUri?: string | undefined;
}

export interface ReadResult {
  /** The root files, normalized, in the order given. */
  roots: string[];
  files: ModelFiles;
  /** The first error (reading stops there); empty when every file was read. */
  diagnostics: Diagnostic[];
}

const HOOK_EVERY = 1000;
const LUA_MASKCOUNT = 8;
const LUA_ERRMEM = 4;
const LUA_TNUMBER = 3;
const LUA_TSTRING = 4;

/** The wasm module, instantiated once per URL; every read makes its own Lua state in it. */
let wasm: { uri: string | undefined; api: Promise<LuaApi> } | undefined;

function luaApi(wasmUri: string | undefined): Promise<LuaApi> {
  if (wasm === undefined || wasm.uri !== wasmUri) {
    const api = LuaApi.initialize(wasmUri);
    wasm = { uri: wasmUri, api };
    // A module that failed to load is tried again by the next read.
    api.catch(() => {
      if (wasm?.api === api) wasm = undefined;
    });
  }
  return wasm.api;
}

function kindOf(path: string): 'usc' | 'json' {
  return path.endsWith('.json') ? 'json' : 'usc';
}

/** Splits Lua's `FILE:LINE: message` (or the JSON form `FILE: JPATH: message`). */
function parseErrorLine(text: string): { file?: string; line?: number; jsonPath?: string; message: string } {
  const lua = /^([^\n]*?):(\d+): ([\s\S]*)$/.exec(text);
  if (lua) return { file: lua[1] as string, line: Number(lua[2]), message: lua[3] as string };
  const json = /^([^\n]*?): (\$[^\n:]*): ([\s\S]*)$/.exec(text);
  if (json) return { file: json[1] as string, jsonPath: json[2] as string, message: json[3] as string };
  return { message: text };
}

function codeOf(message: string): Diagnostic['code'] {
  if (message.startsWith('cannot find usc file')) return 'file-not-found';
  if (message.startsWith('include cycle')) return 'include-cycle';
  if (message.startsWith('module ')) return 'unknown-module';
  if (message.startsWith('step limit exceeded') || message.startsWith('memory limit exceeded') || message.startsWith('took longer than')) return 'lua-limit';
  if (message.startsWith('the file does not return a system')) return 'not-a-system';
  return 'lua-error';
}

/** The diagnostic of a formatted error line, with the code a validation diagnostic had. */
function lineDiagnostic(text: string, known: Diagnostic | undefined): Diagnostic {
  if (known !== undefined && formatDiagnostic(known) === text) return known;
  const p = parseErrorLine(text);
  return diagnostic(codeOf(p.message), '', p.message, p);
}

/** The message of a read that ran out of time (in the VM, or stopped by the worker's watchdog). */
export function timeLimitMessage(maxTime: number): string {
  return `took longer than ${secondsText(maxTime)} (the usc reader's time limit)`;
}

/** UTF-8 bytes of a string (a file's size, when the provider gave text). */
function utf8Bytes(text: string): number {
  let n = text.length;
  for (let i = 0; i < text.length; i++) {
    const c = text.charCodeAt(i);
    if (c >= 0xd800 && c <= 0xdbff) {
      // a surrogate pair: two units, four bytes
      n += 2;
      i++;
    } else if (c >= 0x800) n += 2;
    else if (c >= 0x80) n += 1;
  }
  return n;
}

/** Everything one read shares: the provider, the files read so far, the VM. */
class Reading {
  readonly files: ModelFiles = {};
  readonly texts = new Map<string, string>();
  lastProblem: Diagnostic | undefined;
  steps = 0;
  /** Set once the step or time limit is hit: the sandbox's pcall then passes every error on. */
  limited = false;
  /** The arguments of a print(...) call so far. */
  readonly printing: string[] = [];
  /** performance.now() past which the read stops. */
  readonly deadline: number;
  /** Why files that exist could not be read (the provider's error, or their size). */
  private readonly refused = new Map<string, string>();

  constructor(
    readonly provider: FileProvider,
    readonly options: ReadOptions,
  ) {
    this.deadline = performance.now() + (options.maxTime ?? DEFAULT_MAX_TIME);
  }

  /** A file's text from the provider; undefined when it does not exist or is refused (see refused). */
  private fetch(path: string): string | undefined {
    const known = this.texts.get(path);
    if (known !== undefined) return known;
    let text: string | undefined;
    try {
      text = this.provider.read(path);
    } catch (e) {
      this.refused.set(path, e instanceof Error ? e.message : String(e));
      return undefined;
    }
    if (text !== undefined && text.length > MAX_FILE_BYTES / 3 && utf8Bytes(text) > MAX_FILE_BYTES) {
      this.refused.set(path, TOO_LARGE);
      return undefined;
    }
    return text;
  }

  text(path: string): string {
    const t = this.fetch(path);
    if (t === undefined) throw new Error(`usc reader: ${path} vanished while reading`);
    this.texts.set(path, t);
    return t;
  }

  /** A root file: its path, or the diagnostic of why it cannot be read. */
  root(given: string): { path: string } | { diagnostic: Diagnostic } {
    const p = normalizePath(given);
    if (this.fetch(p) !== undefined) return { path: p };
    const why = this.refused.get(p);
    if (why !== undefined) return { diagnostic: diagnostic('file-not-found', '', why, { file: p }) };
    return { diagnostic: diagnostic('file-not-found', '', `cannot find usc file '${given}' (tried: ${p})`) };
  }

  /** Where `bd.load(path)` in fromFile finds its file (the first candidate that exists), or why it does not. */
  resolve(path: string, fromFile: string): { path: string } | { message: string } {
    const tried = loadCandidates(path, fromFile, this.options.searchPath ?? []);
    for (const candidate of tried) {
      const text = this.fetch(candidate);
      const why = this.refused.get(candidate);
      if (why !== undefined) return { message: `${candidate}: ${why}` };
      if (text === undefined) continue;
      this.texts.set(candidate, text);
      this.pendingLoads(fromFile)[path] = candidate;
      return { path: candidate };
    }
    return { message: `cannot find usc file '${path}' (tried: ${tried.join(', ')})` };
  }

  private readonly loadsOf = new Map<string, Record<string, string>>();
  pendingLoads(file: string): Record<string, string> {
    let l = this.loadsOf.get(file);
    if (l === undefined) this.loadsOf.set(file, (l = {}));
    return l;
  }

  addFile(path: string, kind: 'usc' | 'json', system: System): void {
    if (this.files[path] !== undefined) return;
    this.files[path] = { path, kind, text: this.text(path), system, loads: this.pendingLoads(path) };
  }

  /** The sandboxed VM, made by readModel() before anything is read. */
  vm: Vm | undefined;

  /** Reads any model file; `chain` is the loading stack above it (outermost first). */
  read(path: string, chain: readonly string[]): Diagnostic | undefined {
    return kindOf(path) === 'json' ? this.readJson(path, chain) : this.readUsc(path, chain);
  }

  /**
   * Reads a .json model as the runtime does: each system's mounts first, each
   * `load` loaded when it comes (through loadFrom), then the other keys.
   */
  readJson(path: string, chain: readonly string[]): Diagnostic | undefined {
    const text = this.text(path);
    this.options.onFile?.(path);
    const parsed = parseJsonText(text);
    if (!('value' in parsed)) return diagnostic('json-syntax', '', parsed.message, { file: path, jsonPath: parsed.jsonPath });
    const raw = parsed.value;
    const onLoad = (load: string, jsonPath: string): Diagnostic | undefined => this.loadFrom(path, load, jsonPath, [...chain, path]);
    const shape = validateShape(raw, { mode: 'json', file: path, text, onLoad });
    if (shape.system === undefined) return shape.diagnostics[0];
    this.addFile(path, 'json', shape.system);
    const loader = chain[chain.length - 1];
    if (loader !== undefined) this.options.onFile?.(loader);
    return undefined;
  }

  /** A `load` of a .json model: found, not on the loading stack, then read. */
  private loadFrom(from: string, load: string, jsonPath: string, chain: readonly string[]): Diagnostic | undefined {
    const found = this.resolve(load, from);
    if ('message' in found) return diagnostic('file-not-found', '', found.message, { file: from, jsonPath });
    if (chain.includes(found.path)) {
      return diagnostic('include-cycle', '', `include cycle: ${[...chain, found.path].join(' -> ')}`, { file: from, jsonPath });
    }
    return this.read(found.path, chain);
  }

  /** Runs a .usc file (and what it loads) in the VM; the files land in this.files. */
  readUsc(path: string, chain: readonly string[]): Diagnostic | undefined {
    const outer = this.lastProblem;
    this.lastProblem = undefined;
    const answer = (this.vm as Vm).read(path, chain.join('\n'));
    if (answer.startsWith('M')) {
      const limit = this.options.maxMemory ?? DEFAULT_MAX_MEMORY;
      return diagnostic('lua-limit', '', `memory limit exceeded (${limit} bytes)`, { file: answer.slice(1), line: 1 });
    }
    if (answer.startsWith('E')) return lineDiagnostic(answer.slice(1), this.lastProblem ?? outer);
    const results = JSON.parse(answer.slice(1)) as Record<string, unknown>;
    for (const [file, raw] of Object.entries(results)) {
      if (this.files[file] !== undefined) continue;
      const shape = validateShape(raw, { mode: 'lua', file, text: this.text(file) });
      if (shape.system === undefined) return shape.diagnostics[0];
      this.addFile(file, 'usc', shape.system);
    }
    return undefined;
  }
}

/** A host function of the prelude: string (or nil) arguments, one result. */
type HostFunction = (a: string | null, b: string | null) => string | boolean | undefined;

/**
 * Sets the global NAME of the state L to FN as a C function. Not through
 * wasmoon-lua5.1's own function values (class Lua): their wrapper catches
 * everything thrown through it, also the VM's longjmp of an allocation
 * refused while the result is pushed, which would turn the memory limit
 * into an error a pcall could catch. A JavaScript Error in FN becomes a Lua
 * error.
 */
function hostFunction(api: LuaApi, L: number, name: string, fn: HostFunction): number {
  const pointer = api.module.addFunction((state: number) => {
    const arg = (i: number): string | null => {
      const t = api.lua_type(state, i);
      return t === LUA_TSTRING || t === LUA_TNUMBER ? api.lua_tolstring(state, i, null) : null;
    };
    let result: ReturnType<HostFunction>;
    try {
      result = fn(arg(1), arg(2));
    } catch (e) {
      api.lua_pushstring(state, e instanceof Error ? e.message : String(e));
      return api.lua_error(state);
    }
    if (typeof result === 'string') api.lua_pushstring(state, result);
    else if (typeof result === 'boolean') api.lua_pushboolean(state, result ? 1 : 0);
    else api.lua_pushnil(state);
    return 1;
  }, 'ii');
  api.lua_pushcclosure(L, pointer, 0);
  api.lua_setglobal(L, name);
  return pointer;
}

/** One read's Lua state: `read` runs usc_read (the prelude's) on it. */
interface Vm {
  /** usc_read(path, chain)'s answer ("J", "E" or "M" and the rest); never throws. */
  read: (path: string, chain: string) => string;
  close: () => void;
}

/** Creates the sandboxed VM for one read: host functions, prelude, limits. */
async function createVm(reading: Reading): Promise<Vm> {
  const api = await luaApi(reading.options.wasmUri);
  // A bare state (no JavaScript value bindings: nothing but strings crosses),
  // its allocations counted so that setMemoryMax can refuse them.
  const g = new LuaGlobal(api, true);
  api.luaL_openlibs(g.address);
  const L = g.address;
  api.lua_pushstring(L, USC_UTILS);
  api.lua_setglobal(L, 'HOST_UTILS');
  const host: Record<string, HostFunction> = {
    HOST_TEXT: (path) => reading.text(path ?? ''),
    HOST_LIMITED: () => reading.limited,
    // print(...) of a usc file: each argument (made printable), then the line when `more` is nil.
    HOST_PRINT: (part, more) => {
      reading.printing.push(printable(part ?? ''));
      if (more === null) reading.options.print?.(reading.printing.splice(0).join('\t'));
      return undefined;
    },
    HOST_RESOLVE: (path, from) => {
      const r = reading.resolve(path ?? '', from ?? '');
      return 'path' in r ? `P${r.path}` : `E${r.message}`;
    },
    HOST_RUNNING: (file) => {
      reading.options.onFile?.(file ?? '');
      return undefined;
    },
    HOST_SYSTEM: (json, file) => {
      const text = reading.text(file ?? '');
      if (json === null) {
        const d = diagnostic('not-a-system', '', 'the file does not return a system (return bd.system { ... })', {
          file: file ?? '',
          line: uscLine(text, undefined),
        });
        reading.lastProblem = d;
        return formatDiagnostic(d);
      }
      const ctx: SourceContext = { mode: 'lua', file: file ?? '', text };
      // The serializer's JSON nests at most MAX_NESTING levels (deeper tables are tagged), which JSON.parse and validateShape handle.
      const shape = validateShape(JSON.parse(json), ctx);
      const first = shape.diagnostics[0];
      if (first === undefined) return undefined;
      reading.lastProblem = first;
      return formatDiagnostic(first);
    },
    HOST_JSON: (path, chain) => {
      const d = reading.readJson(path ?? '', chain === '' || chain === null ? [] : chain.split('\n'));
      if (d === undefined) return undefined;
      reading.lastProblem = d;
      return formatDiagnostic(d);
    },
  };
  const pointers = Object.entries(host).map(([name, fn]) => hostFunction(api, L, name, fn));
  const maxSteps = reading.options.maxSteps ?? DEFAULT_MAX_STEPS;
  const maxTime = reading.options.maxTime ?? DEFAULT_MAX_TIME;
  // Ends the read with MESSAGE at the innermost usc line: the prelude's
  // usc_step_limit puts it in front (the hook may fire in the prelude's
  // functions or in utils). Does not return (lua_error unwinds).
  const stop = (L: number, message: string): void => {
    reading.limited = true;
    api.lua_getglobal(L, 'usc_step_limit');
    api.lua_pushstring(L, message);
    api.lua_call(L, 1, 1);
    api.lua_error(L);
  };
  const spend = (L: number, steps: number): void => {
    reading.steps += steps;
    if (reading.steps > maxSteps) stop(L, `step limit exceeded (${maxSteps} instructions)`);
    else if (performance.now() > reading.deadline) stop(L, timeLimitMessage(maxTime));
  };
  const hook = api.module.addFunction((L: number) => spend(L, HOOK_EVERY), 'vii');
  // HOST_CHARGE(n): the prelude's cost guard pays for library work in C (usc-guard.lua.ts).
  const charge = api.module.addFunction((L: number) => {
    spend(L, api.lua_tonumber(L, 1));
    return 0;
  }, 'ii');
  api.lua_pushcclosure(L, charge, 0);
  api.lua_setglobal(L, 'HOST_CHARGE');
  pointers.push(charge);
  // The prelude (trusted, a fixed cost) runs before the limits are set.
  g.loadString(USC_PRELUDE, '=usc-prelude');
  g.runSync();
  g.setMemoryMax(reading.options.maxMemory ?? DEFAULT_MAX_MEMORY);
  api.lua_sethook(g.address, hook, LUA_MASKCOUNT, HOOK_EVERY);
  return {
    // Called on the main state, also from within a host function (a .usc
    // mount of a .json model): the count hook is the main state's, and the
    // stack is left as it was found.
    read: (path, chain) => {
      const top = api.lua_gettop(L);
      try {
        api.lua_getglobal(L, 'usc_read');
        api.lua_pushstring(L, path);
        api.lua_pushstring(L, chain);
        const status = api.lua_pcall(L, 2, 1, 0);
        // usc_read catches every error of the file; what gets here is the
        // VM running out of memory, or a limit hit outside that (an error line).
        if (status === LUA_ERRMEM) return `M${path}`;
        const text = api.lua_tolstring(L, -1, null);
        return status === 0 ? text : `E${text}`;
      } catch {
        // Only the wasm module itself failing (a trap) gets here.
        return `M${path}`;
      } finally {
        api.lua_settop(L, top);
      }
    },
    close: () => {
      api.lua_sethook(g.address, null, 0, 0);
      api.module.removeFunction(hook);
      g.close();
      for (const pointer of pointers) api.module.removeFunction(pointer);
    },
  };
}

/**
 * Reads the model rooted at `paths` (the `-c a.usc,b.usc` list): every .usc
 * file runs in one sandboxed VM with the step and memory limits, .json
 * files are parsed; `bd.load` and JSON `load` mounts are resolved through
 * `provider` (relative to the loading file, then `searchPath`). Stops at the
 * first error, which is the one diagnostic returned. Never throws for bad
 * input.
 */
export async function readModel(paths: readonly string[], provider: FileProvider, options: ReadOptions = {}): Promise<ReadResult> {
  const reading = new Reading(provider, options);
  const vm = await createVm(reading);
  reading.vm = vm;
  const roots: string[] = [];
  const failed = (d: Diagnostic): ReadResult => ({ roots, files: reading.files, diagnostics: [printableDiagnostic(d)] });
  try {
    for (const given of paths) {
      const r = reading.root(given);
      if ('diagnostic' in r) return failed(r.diagnostic);
      roots.push(r.path);
      reading.text(r.path);
      const d = reading.read(r.path, []);
      if (d !== undefined) return failed(d);
    }
    return { roots, files: reading.files, diagnostics: [] };
  } finally {
    vm.close();
  }
}

/** D with its texts printable (a usc file's bytes reach messages, keys and paths). */
function printableDiagnostic(d: Diagnostic): Diagnostic {
  const out: Diagnostic = { ...d, message: printable(d.message), path: printable(d.path) };
  if (d.file !== undefined) out.file = printable(d.file);
  if (d.luaPath !== undefined) out.luaPath = printable(d.luaPath);
  if (d.jsonPath !== undefined) out.jsonPath = printable(d.jsonPath);
  return out;
}

/** `load` paths a system and its inline subsystems name, in order. */
function loadPaths(system: System): string[] {
  return systemMounts(system).flatMap((m) => (m.load !== undefined ? [m.load] : m.system !== undefined ? loadPaths(m.system) : []));
}

/**
 * ModelFiles from systems held in memory (the editor's document) instead
 * of files read: each entry's `load` paths are resolved among the given
 * paths as bd.load would (relative to the file, then `searchPath`). `text`
 * gives lines for diagnostics (else the JSON of the system is used, and
 * positions are JSON paths).
 */
export function modelFilesFrom(
  entries: Readonly<Record<string, { system: System; text?: string | undefined; kind?: 'usc' | 'json' | undefined }>>,
  searchPath: readonly string[] = [],
): ModelFiles {
  const paths = new Set(Object.keys(entries).map(normalizePath));
  const exists: FileProvider = { read: (p) => (paths.has(p) ? '' : undefined) };
  const out: ModelFiles = {};
  for (const [given, e] of Object.entries(entries)) {
    const path = normalizePath(given);
    const loads: Record<string, string> = {};
    for (const l of loadPaths(e.system)) {
      const found = resolveLoad(l, path, exists, searchPath);
      if (found !== undefined) loads[l] = found.path;
    }
    const kind = e.kind ?? (e.text !== undefined ? kindOf(path) : 'json');
    out[path] = { path, kind, text: e.text ?? JSON.stringify(e.system, null, 2), system: e.system, loads };
  }
  return out;
}
