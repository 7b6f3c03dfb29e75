// The site's browser test: Debian's Chromium (headless), driven by playwright-core, opens a
// site written by `spp-bench site` from disk and checks what a reader does with it: the
// leaderboard opens on a current paper task (SPP) with tutorial and superseded tables folded
// until asked for, sorts a column when its header is clicked and filters by regime; a
// comparison chart draws one series per entry and its legend hides and shows one; a run page
// draws its curves and shows a point's numbers on hover; a task page's pictures load; every
// local link of the pages opened resolves; and no page prints a console error. A screenshot of
// each page is written and its size checked.
//
//   node check.mjs SITE_DIR SCREENSHOT_DIR
import { chromium } from "playwright-core";
import { existsSync, mkdirSync, statSync } from "node:fs";
import { join, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

const [siteDir, shotDir] = process.argv.slice(2).map((p) => resolve(p));
if (!siteDir || !shotDir) {
  console.error("usage: node check.mjs SITE_DIR SCREENSHOT_DIR");
  process.exit(2);
}
mkdirSync(shotDir, { recursive: true });
const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
const browser = await chromium.launch({
  executablePath,
  args: [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
  ],
});
const failures = [];
const fail = (what) => failures.push(what);
const consoleErrors = [];
const report = { pages: {} };

async function open(rel) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(`${rel}: ${m.text()}`); });
  page.on("pageerror", (e) => consoleErrors.push(`${rel}: ${e.message}`));
  page.on("requestfailed", (r) => consoleErrors.push(`${rel}: failed to load ${r.url()}`));
  await page.goto(pathToFileURL(join(siteDir, rel)).href, { waitUntil: "load" });
  return page;
}

// Every local link of the page points at a file of the site.
const linksChecked = new Set();
async function checkLinks(page, rel) {
  const hrefs = await page.$$eval("a[href]", (as) => as.map((a) => a.href));
  for (const href of hrefs) {
    if (!href.startsWith("file:")) continue;
    const file = fileURLToPath(href.split("#")[0]);
    if (linksChecked.has(file)) continue;
    linksChecked.add(file);
    if (!existsSync(file)) fail(`${rel}: link to a missing file ${file}`);
  }
}

async function shot(page, name) {
  const file = join(shotDir, `${name}.png`);
  await page.screenshot({ path: file, fullPage: true });
  const size = statSync(file).size;
  report.pages[name] = { screenshot: file, bytes: size };
  if (size < 10_000) fail(`${name}: screenshot is only ${size} bytes`);
}

// Values of column `col` of the first table with at least three rows, as the DOM holds them.
async function column(page, col) {
  return page.$$eval("table.sortable", (tables, c) => {
    const t = tables.find((x) => x.tBodies[0].rows.length >= 3);
    return Array.from(t.tBodies[0].rows).map((r) => parseFloat(r.cells[c].dataset.v));
  }, col);
}

// The leaderboard opens on the current SPP results; tutorial and superseded tables are folded
// (hidden) until their summary is clicked.
{
  const page = await open("index.html");
  const first = await page.$$eval("section.board", (s) => {
    const shown = s.filter((x) => x.offsetParent !== null);
    return shown.length ? { task: shown[0].dataset.task, title: shown[0].querySelector("h2").textContent } : null;
  });
  if (!first || first.task !== "spp-v2" || /semantics v/.test(first.title)) {
    fail(`index.html: the first visible table is ${JSON.stringify(first)}, not a current spp-v2 one`);
  }
  report.first_table = first;
  for (const group of ["tutorial", "superseded"]) {
    const fold = page.locator(`details.fold[data-group=${group}]`);
    if ((await fold.count()) !== 1) { fail(`index.html: no folded ${group} group`); continue; }
    const table = fold.locator("section.board").first();
    if (await table.isVisible()) fail(`index.html: a ${group} table is visible before it is asked for`);
    await fold.locator("summary").click();
    if (!(await table.isVisible())) fail(`index.html: the ${group} tables stay hidden when opened`);
    await fold.locator("summary").click();
    report[`${group}_tables`] = await fold.locator("section.board").count();
  }
  await checkLinks(page, "index.html");
  await page.close();
}

// A comparison chart: one series per entry of its table; a legend click hides that series in
// both charts and a second click shows it again.
{
  const board = await open("index.html");
  const href = await board.$eval("section.board p.compare a", (a) => a.getAttribute("href"));
  await board.close();
  const page = await open(href);
  const entries = await page.$$eval("table.sortable tbody tr", (rows) => rows.length);
  const series = await page.$$eval("figure.chart", (figs) => figs.map((f) => f.querySelectorAll("g.series").length));
  if (series.length === 0 || series[0] !== entries) fail(`${href}: ${series} series for ${entries} entries`);
  const button = page.locator("figure.chart button.toggle").first();
  const label = await button.getAttribute("data-series");
  const shownCount = async () => page.$$eval("figure.chart g.series", (gs, l) =>
    gs.filter((g) => g.dataset.label === l && getComputedStyle(g).display !== "none").length, label);
  const before = await shownCount();
  await button.click();
  const hidden = await shownCount();
  await button.click();
  const again = await shownCount();
  if (before === 0 || hidden !== 0 || again !== before) {
    fail(`${href}: toggling ${label} showed ${before}, then ${hidden}, then ${again} series`);
  }
  report.compare = { page: href, entries, series, toggled: label, shown: [before, hidden, again] };
  await checkLinks(page, href);
  await shot(page, "compare");
  await page.close();
}

// The leaderboard: click "final resets" (column 6) twice, check the order each time.
{
  const page = await open("index.html");
  const tables = await page.$$eval("table.sortable", (t) => t.length);
  if (tables === 0) fail("index.html: no leaderboard table");
  const header = page.locator("table.sortable", { has: page.locator("tbody tr:nth-child(3)") })
    .first().locator("thead th").nth(6);
  await header.click();
  const up = await column(page, 6);
  if (up.some((v, i) => i > 0 && v < up[i - 1])) fail(`ascending sort gave ${up}`);
  if ((await header.getAttribute("aria-sort")) !== "ascending") fail("aria-sort not ascending");
  await header.click();
  const down = await column(page, 6);
  if (down.some((v, i) => i > 0 && v > down[i - 1])) fail(`descending sort gave ${down}`);
  report.sorted = { ascending: up, descending: down };
  // The regime filter: only rows of the chosen regime stay visible.
  const regimes = await page.$$eval("select[data-filter=regime] option", (o) => o.map((x) => x.value).filter(Boolean));
  if (regimes.length > 0) {
    await page.selectOption("select[data-filter=regime]", regimes[0]);
    const shown = await page.$$eval("section.board:not([hidden]) tbody tr:not([hidden])", (rows) => rows.map((r) => r.dataset.regime));
    if (shown.length === 0 || shown.some((r) => r !== regimes[0])) fail(`filter ${regimes[0]} shows ${shown}`);
    report.filtered = { regime: regimes[0], rows: shown.length };
    await page.selectOption("select[data-filter=regime]", "");
  }
  await shot(page, "leaderboard");
  await page.close();
}

// A run page draws its curves and shows a point's numbers on hover.
{
  const runs = await open("runs.html");
  // The first run with evaluations (the last column holds its final success per split).
  const href = await runs.$$eval("table.sortable tbody tr", (rows) => {
    const row = rows.find((r) => r.cells[r.cells.length - 1].textContent.trim() !== "");
    return row && row.querySelector("a").getAttribute("href");
  });
  if (!href) throw new Error("runs.html lists no run with evaluations");
  await shot(runs, "runs");
  await runs.close();
  const page = await open(href);
  const svg = await page.$$eval("figure.chart svg", (s) => s.length);
  const dots = await page.$$eval("figure.chart circle", (c) => c.length);
  const lines = await page.$$eval("figure.chart polyline", (c) => c.length);
  if (svg === 0 || dots === 0) fail(`${href}: ${svg} charts with ${dots} points`);
  await page.locator("figure.chart circle.point").last().hover();
  const tip = await page.$eval("div.tip", (t) => (t.hidden ? "" : t.textContent));
  if (!/success \d\.\d{3}/.test(tip)) fail(`${href}: hover text is "${tip}"`);
  report.run = { page: href, charts: svg, points: dots, lines, hover: tip };
  await checkLinks(page, href);
  await shot(page, "run");
  await page.close();
}

// An entry page, and a task page whose pictures load.
{
  const board = await open("index.html");
  const entry = await board.$eval("section.board tbody tr a", (a) => a.getAttribute("href"));
  await board.close();
  const page = await open(entry);
  await checkLinks(page, entry);
  await shot(page, "entry");
  await page.close();
  // Every task page: its pictures load (the site under test has at least one task's).
  const tasks = await open("tasks.html");
  const pages = await tasks.$$eval("table.sortable tbody tr a", (as) => as.map((a) => a.getAttribute("href")));
  await tasks.close();
  report.task = { pages: pages.length, images: 0 };
  for (const task of pages) {
    const tp = await open(task);
    const images = await tp.$$eval("img", (imgs) => imgs.map((i) => [i.getAttribute("src"), i.naturalWidth]));
    const broken = images.filter(([, w]) => w === 0).map(([s]) => s);
    if (broken.length > 0) fail(`${task}: pictures that did not load: ${broken}`);
    report.task.images += images.length;
    if (images.length > 0 && !report.pages.task) await shot(tp, "task");
    await tp.close();
  }
  if (report.task.images === 0) fail("no task page shows a picture");
}

report.links_checked = linksChecked.size;
await browser.close();
for (const e of consoleErrors) fail(`console: ${e}`);
report.failures = failures;
console.log(JSON.stringify(report, null, 1));
if (failures.length > 0) {
  console.error(`site check FAILED:\n  ${failures.join("\n  ")}`);
  process.exit(1);
}
console.error("site check passed");
