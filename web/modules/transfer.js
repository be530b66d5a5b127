// Import and export: QGC .plan, QGC WPL 110 and the canonical mission JSON, through the
// server's converters (GET /missions/{id}/export, POST /missions/import).

import { downloadFile, request } from "./api.js";

export const FORMATS = {
  "qgc-plan": { label: "QGC .plan", accept: ".plan,application/json" },
  wpl: { label: "WPL (QGC WPL 110)", accept: ".waypoints,.txt,text/plain" },
  json: { label: "Mission JSON", accept: ".json,application/json" },
};

/** Download a stored mission in a format; resolves to the file's name. */
export function exportMission(missionId, format) {
  return downloadFile(`/missions/${missionId}/export`, { format });
}

/** Guess the format of a file from its name and first bytes. */
export function guessFormat(name, text) {
  if (/^\s*QGC WPL/.test(text)) return "wpl";
  if (/\.plan$/i.test(name) || /"fileType"\s*:\s*"Plan"/.test(text)) return "qgc-plan";
  return "json";
}

/** Store a file as a new mission; formats without a vehicle take `vehicle`. */
export function importFile(text, format, vehicle) {
  const query = { format, vehicle: format === "json" ? undefined : vehicle };
  return request("POST", "/missions/import", { text, query });
}
