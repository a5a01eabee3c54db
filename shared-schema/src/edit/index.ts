// The editor's document commands: pure functions over the user's root system.
export * from './result.js';
export * from './context.js';
export * from './document.js';
export * from './composeCache.js';
export * from './exportRoot.js';
export * from './references.js';
export * from './blocks.js';
export * from './mounts.js';
export * from './configs.js';
export * from './connections.js';
export * from './restore.js';
export * from './chains.js';
export * from './stepOrder.js';
export * from './nodeConfigs.js';
export * from './commands.js';
export * from './valueInput.js';
