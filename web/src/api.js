// The server's REST API and event stream as the page uses them. The token lives in the tab's
// session storage and goes in the Authorization header, never in a URL: the event stream is read
// with fetch (EventSource cannot send headers) and resumes with Last-Event-ID after a drop.

const TOKEN_KEY = "waverley.token";

export function savedToken() {
  return sessionStorage.getItem(TOKEN_KEY);
}
export function saveToken(token) {
  sessionStorage.setItem(TOKEN_KEY, token);
}
export function forgetToken() {
  sessionStorage.removeItem(TOKEN_KEY);
}

// An answer that is not 2xx: the server's error document ({error: {code, message, field}}).
export class ApiError extends Error {
  constructor(status, error) {
    super(error?.message ?? `HTTP ${status}`);
    this.status = status;
    this.code = error?.code ?? "http_error";
    this.field = error?.field ?? "";
  }
}

async function request(method, path, { body, raw = false, signal } = {}) {
  const headers = { Authorization: `Bearer ${savedToken()}` };
  if (body !== undefined) headers["Content-Type"] = "application/json";
  const response = await fetch(path, {
    method,
    headers,
    body: body === undefined ? undefined : typeof body === "string" ? body : JSON.stringify(body),
    signal,
  });
  if (!response.ok) {
    let error;
    try {
      error = (await response.json()).error;
    } catch {
      error = undefined;
    }
    throw new ApiError(response.status, error);
  }
  return raw ? response : response.json();
}

export const api = {
  session: () => request("GET", "/v1/session"),
  missions: () => request("GET", "/v1/missions"),
  mission: (id) => request("GET", `/v1/missions/${id}`),
  createMission: (text) => request("POST", "/v1/missions", { body: text }),
  plan: (id) => request("GET", `/v1/missions/${id}/plan`),
  planGeojson: (id) => request("GET", `/v1/missions/${id}/plan.geojson`),
  vehiclePlan: (id, vehicle) => request("GET", `/v1/missions/${id}/vehicles/${vehicle}/plan`),
  telemetry: (id, vehicle, since = null) =>
    request("GET", `/v1/missions/${id}/vehicles/${vehicle}/telemetry?limit=10000` + (since === null ? "" : `&since=${since}`)),
  command: (id, vehicle, command) =>
    request("POST", `/v1/missions/${id}/vehicles/${vehicle}/commands`, { body: command }),
  download: (path) => request("GET", path, { raw: true }),
};

// Reads the mission's event stream, calling onEvent(type, data, id) per event, and reconnects
// (after `retryMs`, or the server's `retry:`) with Last-Event-ID set to the last id seen, so
// that nothing is missed or repeated. onState("open" | "reconnecting" | "closed") reports the
// link. Returns {close(), drop()}: drop() cuts the connection as a Wi-Fi dropout would, and the
// stream reconnects as after any drop.
export function openEventStream(path, onEvent, onState = () => {}, retryMs = 3000) {
  let lastId = null;
  let stopped = false;
  let controller = null;

  async function readOnce() {
    controller = new AbortController();
    const headers = { Authorization: `Bearer ${savedToken()}`, Accept: "text/event-stream" };
    if (lastId !== null) headers["Last-Event-ID"] = lastId;
    const response = await fetch(path, { headers, signal: controller.signal });
    if (!response.ok) throw new ApiError(response.status, undefined);
    onState("open");
    const reader = response.body.getReader();
    const decoder = new TextDecoder();
    let buffer = "";
    let event = { type: "message", data: [], id: null };
    for (;;) {
      const { value, done } = await reader.read();
      if (done) return;
      buffer += decoder.decode(value, { stream: true });
      let newline;
      while ((newline = buffer.indexOf("\n")) >= 0) {
        const line = buffer.slice(0, newline).replace(/\r$/, "");
        buffer = buffer.slice(newline + 1);
        if (line === "") {  // the end of an event
          if (event.data.length > 0) {
            if (event.id !== null) lastId = event.id;
            let data;
            try {
              data = JSON.parse(event.data.join("\n"));
            } catch {
              data = event.data.join("\n");
            }
            onEvent(event.type, data, event.id);
          }
          event = { type: "message", data: [], id: null };
        } else if (line.startsWith(":")) {
          // a heartbeat
        } else {
          const colon = line.indexOf(":");
          const field = colon < 0 ? line : line.slice(0, colon);
          const text = colon < 0 ? "" : line.slice(colon + 1).replace(/^ /, "");
          if (field === "event") event.type = text;
          else if (field === "data") event.data.push(text);
          else if (field === "id") event.id = text;
          else if (field === "retry" && /^\d+$/.test(text)) retryMs = Number(text);
        }
      }
    }
  }

  (async () => {
    while (!stopped) {
      try {
        await readOnce();
      } catch (e) {
        if (stopped) break;
        if (e instanceof ApiError && (e.status === 401 || e.status === 403 || e.status === 404)) {
          onState("closed");
          return;
        }
      }
      if (stopped) break;
      onState("reconnecting");
      await new Promise((resolve) => setTimeout(resolve, retryMs));
    }
    onState("closed");
  })();

  return {
    close() {
      stopped = true;
      controller?.abort();
    },
    drop() {
      controller?.abort();
    },
  };
}
