// The stored missions, a page at a time (GET /missions?limit&offset): open or delete one.

import { del, get } from "./api.js";
import { el, fill, toast } from "./ui.js";

const PAGE = 15;

export class MissionList {
  constructor(container, { onOpen, isOpen }) {
    this.container = container;
    this.onOpen = onOpen;
    this.isOpen = isOpen;
    this.offset = 0;
  }

  async refresh() {
    const body = this.container.querySelector(".body");
    body.classList.add("busy");
    let page;
    try {
      page = await get("/missions", { query: { limit: PAGE, offset: this.offset } });
    } catch (e) {
      body.classList.remove("busy");
      fill(body, el("p", { class: "problem-detail" }, e.message));
      return;
    }
    if (page.items.length === 0 && this.offset > 0 && page.total > 0) {
      this.offset = Math.max(0, this.offset - PAGE);
      return this.refresh();
    }
    body.classList.remove("busy");
    const rows = page.items.map((m) => el("tr", { class: this.isOpen(m.id) ? "selected" : "" },
      el("td", { class: "num" }, m.id),
      el("td", {}, el("button", { class: "link", onclick: () => this.onOpen(m.id) }, m.name)),
      el("td", { class: "muted" }, m.vehicle),
      el("td", { class: "muted num" }, `r${m.revision}`),
      el("td", { class: "muted" }, new Date(m.updated_at).toLocaleString([], { dateStyle: "short", timeStyle: "short" })),
      el("td", {}, el("button", { class: "icon danger", title: `delete mission ${m.id}`, onclick: () => this.remove(m) }, "✕"))));
    const last = Math.min(page.total, this.offset + page.items.length);
    fill(
      body,
      page.total ? el("table", { class: "missions" },
        el("thead", {}, el("tr", {}, ["id", "name", "vehicle", "rev", "updated", ""].map((h) => el("th", {}, h)))),
        el("tbody", {}, rows)) : el("p", { class: "hint" }, "No missions stored yet. Plan one and save it."),
      el("div", { class: "pager" },
        el("button", { disabled: this.offset === 0, onclick: () => this.go(-PAGE) }, "‹ Previous"),
        el("span", { class: "muted" }, page.total ? `${this.offset + 1}–${last} of ${page.total}` : ""),
        el("button", { disabled: last >= page.total, onclick: () => this.go(PAGE) }, "Next ›")));
  }

  go(delta) {
    this.offset = Math.max(0, this.offset + delta);
    this.refresh();
  }

  async remove(m) {
    if (!confirm(`Delete mission ${m.id} “${m.name}”? Its runs go with it.`)) return;
    try {
      await del(`/missions/${m.id}`);
      toast(`Mission ${m.id} deleted`);
    } catch (e) {
      toast(e.message, "error");
    }
    this.refresh();
  }
}
