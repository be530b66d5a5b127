// The 422 problem's issues ({path, value, reason}) shown next to the fields they name.
// An issue goes to the element whose data-path is its path, else to the nearest ancestor
// path that has one; whatever has no place on the page is returned for a general list.

import { parsePath } from "./mission_store.js";

function ancestors(path) {
  const keys = parsePath(path);
  const out = [];
  for (let n = keys.length; n > 0; n--) {
    out.push(keys.slice(0, n).reduce((acc, k) => (typeof k === "number" ? `${acc}[${k}]` : acc ? `${acc}.${k}` : k), ""));
  }
  return out;
}

function clearIssues(root) {
  for (const node of root.querySelectorAll(".has-error")) node.classList.remove("has-error");
  for (const node of root.querySelectorAll(".field-error")) node.textContent = "";
  for (const node of root.querySelectorAll(".has-issue")) node.classList.remove("has-issue");
}

function describe(issue) {
  const v = issue.value;
  const shown = v === null || v === undefined ? "" : ` (got ${typeof v === "object" ? JSON.stringify(v) : v})`;
  return `${issue.reason}${shown}`;
}

/** Place the issues; returns those that found no field. */
export function showIssues(root, issues) {
  clearIssues(root);
  const unplaced = [];
  for (const issue of issues) {
    let placed = false;
    for (const p of ancestors(issue.path || "")) {
      const node = root.querySelector(`[data-path="${CSS.escape(p)}"]`);
      if (!node) continue;
      node.classList.add("has-error");
      const slot = node.querySelector(":scope > .field-error") || node.querySelector(".field-error");
      if (slot) {
        slot.textContent = slot.textContent ? `${slot.textContent}; ${describe(issue)}` : describe(issue);
      }
      placed = true;
      break;
    }
    // behaviour chips show that something inside them is wrong
    const top = (issue.path || "").match(/^behaviours\[\d+\]/);
    if (top) root.querySelector(`[data-chip="${CSS.escape(top[0])}"]`)?.classList.add("has-issue");
    if (!placed) unplaced.push(issue);
  }
  return unplaced;
}
