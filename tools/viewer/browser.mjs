// Headless Chromium for the viewer's picture renderer and tests: playwright-core driving Debian's
// chromium package (tools/packages.txt; never a downloaded browser). WebGL2 runs on SwiftShader.
import { mkdtempSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';

export const CHROMIUM = process.env.MORPHKIT_CHROMIUM || '/usr/lib/chromium/chromium';
export const CHROMIUM_ARGS = [
  '--no-sandbox', // needed as root; the pages are our own, served on 127.0.0.1
  '--disable-gpu', // WebGL then runs on SwiftShader, the same on every machine
  '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
];

// Returns { context, page, close() }. Fails with a clear message when Chromium is missing.
export async function launch({ width = 1100, height = 800 } = {}) {
  if (!existsSync(CHROMIUM)) {
    throw new Error(`Chromium not found at ${CHROMIUM}: run tools/setup.sh (installs Debian's chromium) or set MORPHKIT_CHROMIUM`);
  }
  const profile = mkdtempSync(path.join(tmpdir(), 'morphkit-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS, viewport: { width, height },
  });
  const page = context.pages()[0] ?? await context.newPage();
  return {
    context, page,
    async close() {
      await context.close().catch(() => {});
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

// Waits until the viewer has finished `count` loads (ok or failed) and returns its status.
export async function waitLoaded(page, count = 1, timeout = 60000) {
  await page.waitForFunction((n) => window.morphkitViewer && window.morphkitViewer.loadCount >= n, count, { timeout });
  return page.evaluate(() => ({ status: window.morphkitViewer.status, error: window.morphkitViewer.lastError }));
}
