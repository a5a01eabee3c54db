// Types of gen-usc-utils.mjs, for its test (src/usc-utils.test.ts).
export function uscUtilsModule(luaText: string): string;
