// What the ensemble and sweep views share: following a job on the server (its status polled
// until it ends, its results reloaded now and then while it runs), the bar with its status,
// progress, cancel and downloads, and the dates of the job lists.

import { downloadFile, fileUrl, get } from "./api.js";
import { el, percent, toast } from "./ui.js";

export const FINISHED = new Set(["completed", "cancelled", "failed", "interrupted"]);
const POLL_MS = 700;
const RESULTS_EVERY_MS = 2500; // while it runs, the results at most this often

/** Polls `GET statusPath` until the job ends. `status(job)` gets every answer; `results(job)`
 * is awaited when tasks have finished since it last ran (at most every RESULTS_EVERY_MS) and
 * once more when the job has ended; `ended(job)` then. */
export class JobFollower {
  constructor(statusPath, label, { status, results, ended = () => {} }) {
    Object.assign(this, { statusPath, label, hooks: { status, results, ended } });
    this.stopped = false;
    this.timer = null;
    this.resultsDone = undefined;
    this.loadedAt = 0;
    this.finalShown = false;
  }

  start() {
    return this.tick();
  }

  stop() {
    this.stopped = true;
    clearTimeout(this.timer);
  }

  async tick() {
    try {
      const job = await get(this.statusPath);
      if (this.stopped) return;
      const ended = FINISHED.has(job.status);
      this.hooks.status(job);
      const stale = job.done !== this.resultsDone && Date.now() - this.loadedAt > RESULTS_EVERY_MS;
      if (ended ? !this.finalShown : this.resultsDone === undefined || stale) {
        this.finalShown = ended;
        this.resultsDone = job.done;
        this.loadedAt = Date.now();
        await this.hooks.results(job);
      }
      if (this.stopped) return;
      if (ended) {
        this.hooks.ended(job);
        return;
      }
    } catch (e) {
      toast(`${this.label}: ${e.message}`, "error");
    }
    if (!this.stopped) this.timer = setTimeout(() => this.tick(), POLL_MS);
  }
}

/** A link that downloads a GET endpoint's file through fetch, so the token goes too when
 * reads need it. */
export function downloadLink(path, label, file) {
  return el("a", {
    class: "button", href: fileUrl(path), download: "", dataset: { file },
    onclick: (ev) => {
      ev.preventDefault();
      downloadFile(path).catch((err) => toast(`${label}: ${err.message}`, "error"));
    },
  }, label);
}

/** The job's bar: title, status badge, progress bar, cancel, downloads. Its parts have the ids
 * `<prefix>-status`, `-progress` (data-done: tasks finished), `-progress-text`, `-cancel`. */
export function jobBar(prefix, title, onCancel, downloads) {
  return el("div", { class: "run-bar job-bar" },
    el("div", { class: "run-title" }, title),
    el("span", { class: "badge", id: `${prefix}-status` }, "–"),
    el("div", { class: "run-progress" },
      el("progress", { id: `${prefix}-progress`, max: "1", value: "0" }),
      el("span", { class: "muted", id: `${prefix}-progress-text` })),
    el("button", { class: "danger", id: `${prefix}-cancel`, onclick: onCancel }, "Cancel"),
    el("div", { class: "downloads" }, downloads));
}

/** The bar of `jobBar(prefix, …)` under `root` showing a job's status answer. */
export function showProgress(root, prefix, job) {
  const bar = root.querySelector(`#${prefix}-progress`);
  bar.value = job.progress;
  bar.dataset.done = job.done;
  root.querySelector(`#${prefix}-progress-text`).textContent =
    `${job.done} / ${job.total} done${job.failed ? ` · ${job.failed} failed` : ""} · ${percent(job.progress)}`;
  const badge = root.querySelector(`#${prefix}-status`);
  badge.textContent = job.status;
  badge.className = `badge status-${job.status}`;
  badge.title = job.reason || "";
  root.querySelector(`#${prefix}-cancel`).disabled = FINISHED.has(job.status);
}

/** A timestamp as "12-13 14:05" in the browser's time zone. */
export function when(iso) {
  const d = new Date(iso);
  const two = (n) => String(n).padStart(2, "0");
  return `${two(d.getMonth() + 1)}-${two(d.getDate())} ${two(d.getHours())}:${two(d.getMinutes())}`;
}
