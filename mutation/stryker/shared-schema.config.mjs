// Stryker over shared-schema/src (make mutation; paths from the repository root).
import { strykerConfig } from './shared.mjs';

export default strykerConfig('shared-schema', {
  vitestConfig: 'shared-schema/vitest.mutation.config.ts',
  mutate: ['shared-schema/src/**/*.ts', '!shared-schema/src/**/*.test.ts'],
});
