// The limits of reading a model, in one place: the TS reader and the
// runtime's (docs/shared-schema.md, docs/launcher.md) state the same ones.

/** Levels of arrays and objects (Lua tables) a value may nest: Lua's and LuaJIT's own limit for nested table constructors. */
export const MAX_NESTING = 200;

/** Bytes a usc or JSON model file may have (a -c file, a bd.load, a JSON load). */
export const MAX_FILE_BYTES = 16 * 1024 * 1024;

/** Why a file past MAX_FILE_BYTES is not read (after `FILE: `). */
export const TOO_LARGE = `larger than ${MAX_FILE_BYTES} bytes (the limit for usc and JSON files)`;

/** Why a FIFO, a device or a socket is not read (a directory is no candidate at all). */
export const NOT_REGULAR = 'not a regular file';

/** Lua instructions (and bytes of library work, usc-guard.lua.ts) one read may execute. */
export const DEFAULT_MAX_STEPS = 20_000_000;

/** Bytes the Lua VM may allocate. */
export const DEFAULT_MAX_MEMORY = 64 * 1024 * 1024;

/** Milliseconds of wall-clock time one read may take (checked in the VM, and by the worker's watchdog). */
export const DEFAULT_MAX_TIME = 10_000;

/** Megabytes of JavaScript heap the reader's Node worker may use (the browser cannot cap a worker). */
export const DEFAULT_WORKER_MEMORY_MB = 512;

/** `10 s`, `0.5 s`: a time limit as the messages give it. */
export function secondsText(ms: number): string {
  return `${Number((ms / 1000).toFixed(3))} s`;
}
