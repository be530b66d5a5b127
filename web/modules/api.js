// The API over fetch: the token, JSON bodies and RFC 9457 problem details as ApiError.

export const API = "/api/v1";
const TOKEN_KEY = "glidestation.token";
const MAX_TOKEN_PROMPTS = 3;

/** Takes a token handed over in the URL fragment (#token=…), keeps it, strips it from the URL. */
export function adoptFragmentToken() {
  const params = new URLSearchParams(location.hash.slice(1));
  const token = params.get("token");
  if (!token) return false;
  setToken(token);
  params.delete("token");
  const rest = params.toString();
  history.replaceState(null, "", location.pathname + location.search + (rest ? `#${rest}` : ""));
  return true;
}

export function getToken() {
  return localStorage.getItem(TOKEN_KEY) || "";
}

export function setToken(token) {
  if (token) localStorage.setItem(TOKEN_KEY, token.trim());
  else localStorage.removeItem(TOKEN_KEY);
  window.dispatchEvent(new Event("tokenchange"));
}

/** An error answer: `problem` is the problem document (type, title, detail, issues…). */
export class ApiError extends Error {
  constructor(status, problem) {
    super(problem.detail || problem.title || `HTTP ${status}`);
    this.status = status;
    this.problem = problem;
    this.issues = Array.isArray(problem.issues) ? problem.issues : [];
  }
}

// called on a 401 so the page can ask for the token and retry once
let onUnauthorized = null;
export function setUnauthorizedHandler(fn) {
  onUnauthorized = fn;
}

async function answer(response) {
  const type = response.headers.get("content-type") || "";
  if (response.ok) {
    if (response.status === 204) return null;
    return type.includes("json") ? response.json() : response.text();
  }
  let problem;
  try {
    problem = type.includes("json") ? await response.json() : { detail: await response.text() };
  } catch {
    problem = {};
  }
  if (!problem.detail) problem.detail = `${response.status} ${response.statusText}`;
  // FastAPI's own request errors list {loc, msg}; present them as issues too
  if (!problem.issues && Array.isArray(problem.detail)) {
    problem.issues = problem.detail.map((d) => ({
      path: (d.loc || []).join("."), value: d.input, reason: d.msg,
    }));
    problem.detail = problem.issues.map((i) => `${i.path}: ${i.reason}`).join("; ");
  }
  throw new ApiError(response.status, problem);
}

/**
 * One API call. `json` is sent as the JSON body, `text` as a text/plain body; `query` is added
 * to the URL; `signal` aborts it. The token goes with every call when the page has one.
 */
export async function request(method, path, { json, text, query, signal, attempt = 0 } = {}) {
  const url = new URL(API + path, location.origin);
  for (const [k, v] of Object.entries(query || {})) {
    if (v !== undefined && v !== null && v !== "") url.searchParams.set(k, v);
  }
  const headers = {};
  const token = getToken();
  if (token) headers.Authorization = `Bearer ${token}`;
  let body;
  if (json !== undefined) {
    headers["Content-Type"] = "application/json";
    body = JSON.stringify(json);
  } else if (text !== undefined) {
    headers["Content-Type"] = "text/plain; charset=utf-8";
    body = text;
  }
  const response = await fetch(url, { method, headers, body, signal });
  // ask for the token (again, if it was refused) a few times before giving the 401 back
  if (response.status === 401 && onUnauthorized && attempt < MAX_TOKEN_PROMPTS) {
    if (await onUnauthorized()) {
      return request(method, path, { json, text, query, signal, attempt: attempt + 1 });
    }
  }
  return answer(response);
}

export const get = (path, opts) => request("GET", path, opts);
export const post = (path, json, opts = {}) => request("POST", path, { ...opts, json });
export const put = (path, json, opts = {}) => request("PUT", path, { ...opts, json });
export const del = (path, opts) => request("DELETE", path, opts);

/** A GET endpoint's file, fetched with the token; an error answer as ApiError. */
async function fetchFile(path, query) {
  const response = await fetch(fileUrl(path, query), {
    headers: getToken() ? { Authorization: `Bearer ${getToken()}` } : {},
  });
  if (!response.ok) await answer(response);
  return response;
}

/** A GET endpoint's file as an object URL (an image the page shows); revoke it when done. */
export async function objectUrl(path, query = {}) {
  return URL.createObjectURL(await (await fetchFile(path, query)).blob());
}

/** Fetch a file from a GET endpoint (with the token) and hand it to the browser to save. */
export async function downloadFile(path, query = {}) {
  const response = await fetchFile(path, query);
  const disposition = response.headers.get("content-disposition") || "";
  const name = disposition.match(/filename="([^"]+)"/)?.[1] || path.split("/").pop();
  const url = URL.createObjectURL(await response.blob());
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
  return name;
}

/** A download link for a GET endpoint (reads are open unless the server says otherwise). */
export function fileUrl(path, query = {}) {
  const url = new URL(API + path, location.origin);
  for (const [k, v] of Object.entries(query)) url.searchParams.set(k, v);
  return url.pathname + url.search;
}

/** The WebSocket URL of a run's live frames (browsers cannot set headers: ?token=). */
export function streamUrl(runId, rateHz = 10) {
  const url = new URL(`${API}/runs/${runId}/stream`, location.origin);
  url.protocol = location.protocol === "https:" ? "wss:" : "ws:";
  url.searchParams.set("token", getToken());
  url.searchParams.set("rate_hz", rateHz);
  return url.toString();
}
