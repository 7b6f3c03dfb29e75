// The rerun recording check's browser half: Debian's Chromium (headless, software WebGL through
// SwiftShader), driven by playwright-core, opens rerun's own web viewer (served by the
// rerun-sdk wheel's `rerun --serve-web`) on a recording and screenshots the window every few
// seconds while the recording streams in. Each screenshot's path is printed on its own line
// as soon as it is written; the caller (python/tests/test_rerun_view.py) reads the pixels and
// stops this script once the default view shows what it must.
//
//   node rerun-view.mjs VIEWER_URL OUT_PREFIX [SECONDS]
import { chromium } from "playwright-core";

const [url, prefix, seconds = "120"] = process.argv.slice(2);
if (!url || !prefix) {
  console.error("usage: node rerun-view.mjs VIEWER_URL OUT_PREFIX [SECONDS]");
  process.exit(2);
}
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: [
    "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    "--ignore-gpu-blocklist", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync",
  ],
});
const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
page.on("pageerror", (e) => console.error(`page error: ${e.message}`));
const start = Date.now();
await page.goto(url, { waitUntil: "commit", timeout: 60000 });
for (let i = 1; (Date.now() - start) / 1000 < Number(seconds); i += 1) {
  await page.waitForTimeout(5000);
  const file = `${prefix}-${String(i).padStart(2, "0")}.png`;
  await page.screenshot({ path: file });
  console.log(file);
}
await browser.close();
