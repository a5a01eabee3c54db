// Public surface of @usc/shared-schema: one export line per concept module.
export * from './names.js';
