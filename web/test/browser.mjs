// Launch the system Chromium through playwright-core (never a downloaded browser) with a fresh
// profile in a temporary folder, and serve web/dist on 127.0.0.1.

import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";
import { startServer } from "../scripts/static-server.mjs";

/** The system Chromium (CHROMIUM_PATH overrides). */
export const CHROMIUM = process.env.CHROMIUM_PATH ?? "/usr/bin/chromium";

const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync"];

/** Start the server and the browser; resolves to { url, context, close }. */
export async function openBrowser() {
  const server = await startServer(fileURLToPath(new URL("../dist", import.meta.url)));
  const profile = mkdtempSync(join(tmpdir(), "reachplan-explorer-"));
  let context;
  try {
    context = await chromium.launchPersistentContext(profile, {
      executablePath: CHROMIUM, headless: true, args: FLAGS, acceptDownloads: true,
      viewport: { width: 1400, height: 1000 },
    });
  } catch (error) {
    await server.close();
    rmSync(profile, { recursive: true, force: true });
    throw error;
  }
  return {
    url: server.url,
    context,
    close: async () => {
      await context.close();
      await server.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** Open the page; collects console errors and page errors into `problems`. */
export async function openPage(browser, problems) {
  const page = await browser.context.newPage();
  page.on("console", (message) => {
    if (message.type() === "error" || message.type() === "warning") problems.push(`console ${message.type()}: ${message.text()}`);
  });
  page.on("pageerror", (error) => problems.push(`page error: ${error.message}`));
  page.on("requestfailed", (request) => problems.push(`request failed: ${request.url()}`));
  await page.goto(browser.url);
  await page.waitForSelector("body[data-ready=true]", { timeout: 30000 });
  return page;
}
