// Public surface of @usc/shared-schema: one export line per concept module.
export * from './names.js';
export * from './canonical.js';
export * from './diagnostics.js';
export * from './paths.js';
export * from './system.js';
export * from './flat.js';
export * from './catalog.js';
export * from './plugin.js';
export * from './validate.js';
export * from './usc-reader.js';
export * from './schedule.js';
export * as schedule from './schedule.js';
export * from './compose.js';
export * from './check.js';
export * from './flatten.js';
export * from './usc-writer.js';
export * from './json-schema.js';
export * from './edit/index.js';
