#!/usr/bin/env node
// The usc command (validate, flatten, convert, schedule); the code is in
// src/cli.ts, built to dist/ by `npm run build -w @usc/shared-schema`.
import { run } from '../dist/cli.js';

await run();
