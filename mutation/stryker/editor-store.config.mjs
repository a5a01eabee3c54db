// Stryker over editor/src/store (make mutation; paths from the repository root).
import { strykerConfig } from './shared.mjs';

export default strykerConfig('editor-store', {
  vitestConfig: 'editor/vitest.mutation.config.ts',
  mutate: ['editor/src/store/**/*.ts', '!editor/src/store/**/*.test.ts'],
});
