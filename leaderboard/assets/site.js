// spp-bench site: sortable tables, the leaderboard's filters, the curves' hover text and
// legend toggles.
// No library and no network: the page works opened from disk.
"use strict";

function sortBy(table, th, col) {
  const dir = th.getAttribute("aria-sort") === "ascending" ? "descending" : "ascending";
  table.querySelectorAll("thead th").forEach((h) => h.removeAttribute("aria-sort"));
  th.setAttribute("aria-sort", dir);
  const body = table.tBodies[0];
  const rows = Array.from(body.rows);
  rows.sort((a, b) => {
    const x = a.cells[col];
    const y = b.cells[col];
    const c = x.dataset.num && y.dataset.num
      ? parseFloat(x.dataset.v) - parseFloat(y.dataset.v)
      : (x.dataset.v || "").localeCompare(y.dataset.v || "");
    return dir === "ascending" ? c : -c;
  });
  rows.forEach((r) => body.appendChild(r));
}

document.querySelectorAll("table.sortable").forEach((table) => {
  table.querySelectorAll("thead th").forEach((th, col) => {
    th.addEventListener("click", () => sortBy(table, th, col));
    th.addEventListener("keydown", (e) => {
      if (e.key === "Enter" || e.key === " ") {
        e.preventDefault();
        sortBy(table, th, col);
      }
    });
  });
});

const filters = Array.from(document.querySelectorAll("select[data-filter]"));
function applyFilters() {
  const want = {};
  filters.forEach((f) => { want[f.dataset.filter] = f.value; });
  document.querySelectorAll("section.board").forEach((section) => {
    const shown = (!want.task || section.dataset.task === want.task)
      && (!want.track || section.dataset.track === want.track);
    let rows = 0;
    section.querySelectorAll("tbody tr").forEach((tr) => {
      tr.hidden = Boolean(want.regime) && tr.dataset.regime !== want.regime;
      if (!tr.hidden) rows += 1;
    });
    section.hidden = !shown || rows === 0;
  });
  // A filter that matches folded tables (tutorials, superseded) opens their fold.
  const any = Object.values(want).some(Boolean);
  document.querySelectorAll("details.fold").forEach((fold) => {
    if (any) fold.open = fold.querySelector("section.board:not([hidden])") !== null;
  });
}
filters.forEach((f) => f.addEventListener("change", applyFilters));

// The SVG <title> of a dot is the browser's own tooltip; this shows it at once, beside the dot.
const tip = document.createElement("div");
tip.className = "tip";
tip.hidden = true;
document.body.appendChild(tip);
document.querySelectorAll("figure.chart circle").forEach((dot) => {
  const title = dot.querySelector("title");
  if (!title) return;
  dot.addEventListener("mouseenter", (e) => {
    tip.textContent = title.textContent;
    tip.hidden = false;
    // Beside the dot, flipped to its left near the window's right edge.
    const right = e.pageX + 12 + tip.offsetWidth > window.scrollX + document.documentElement.clientWidth;
    tip.style.left = `${right ? e.pageX - 12 - tip.offsetWidth : e.pageX + 12}px`;
    tip.style.top = `${e.pageY + 12}px`;
  });
  dot.addEventListener("mouseleave", () => { tip.hidden = true; });
});

// A legend button hides (or shows again) its line in every chart of the page.
document.querySelectorAll("button.toggle[data-series]").forEach((button) => {
  button.addEventListener("click", () => {
    const label = button.dataset.series;
    const shown = button.getAttribute("aria-pressed") !== "true";
    document.querySelectorAll("button.toggle[data-series]").forEach((b) => {
      if (b.dataset.series === label) b.setAttribute("aria-pressed", String(shown));
    });
    document.querySelectorAll("figure.chart g.series").forEach((g) => {
      if (g.dataset.label === label) g.classList.toggle("off", !shown);
    });
  });
});
