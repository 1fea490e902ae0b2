// What an operator's editor makes of the mission schema: yaml-language-server, driven over
// stdio the way an editor drives it, on the files as they are written (the modeline each
// mission starts with selects the schema).
//
//   node tools/editor_check.mjs SERVER SEAHELM MISSION CORPUS_DIR [CLEAN_DIR...]
//
// SERVER: the yaml-language-server executable script; SEAHELM: the seahelm binary; MISSION: a
// mission file with the schema modeline; CORPUS_DIR: broken variants of missions, each stating
// where its diagnostic must be (see tests/editor-corpus/README.md); CLEAN_DIR: folders of
// files that must get no diagnostic at all (the shipped missions and vehicles).
//
// Checks:
// 1. completion under `tree:` offers every node kind the binary knows (`seahelm schema
//    mission`, the kinds of its `Node` definition), and completion at the top level offers
//    every top-level key;
// 2. every corpus file marked `# editor: line N` gets a diagnostic on line N (and, with
//    `# editor-message: TEXT`, one whose message contains TEXT), and every file marked
//    `# editor: none` (what the schema cannot express) gets none on the file's own content:
//    the schema must not reject a mission for a reason the binary does not have;
// 3. the mission itself, and every `.yaml` under each CLEAN_DIR, gets no diagnostic.
// Exits 0 when every check passes, 1 with one line per failure otherwise.

import { spawn, execFileSync } from "node:child_process";
import { readFileSync, readdirSync, writeFileSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve, dirname, basename } from "node:path";
import { pathToFileURL } from "node:url";

const [serverPath, seahelm, missionArg, corpusArg, ...cleanDirs] = process.argv.slice(2);
if (!serverPath || !seahelm || !missionArg || !corpusArg) {
  console.error("usage: node tools/editor_check.mjs SERVER SEAHELM MISSION CORPUS_DIR");
  process.exit(2);
}
const mission = resolve(missionArg);
const corpus = resolve(corpusArg);

// ---- a minimal LSP client over stdio ----
class Client {
  constructor(path) {
    this.proc = spawn(process.execPath, [path, "--stdio"], { stdio: ["pipe", "pipe", "inherit"] });
    this.buf = Buffer.alloc(0);
    this.nextId = 1;
    this.pending = new Map();
    this.diagnostics = new Map(); // uri -> [{ version, items }]
    this.waiters = [];
    this.proc.stdout.on("data", (d) => this.onData(d));
    this.proc.on("exit", (code) => {
      for (const { reject } of this.pending.values()) reject(new Error(`server exited (${code})`));
    });
  }
  onData(d) {
    this.buf = Buffer.concat([this.buf, d]);
    for (;;) {
      const head = this.buf.indexOf("\r\n\r\n");
      if (head < 0) return;
      const m = /Content-Length: (\d+)/i.exec(this.buf.subarray(0, head).toString());
      if (!m) throw new Error("LSP frame without Content-Length");
      const len = Number(m[1]);
      if (this.buf.length < head + 4 + len) return;
      const msg = JSON.parse(this.buf.subarray(head + 4, head + 4 + len).toString());
      this.buf = this.buf.subarray(head + 4 + len);
      this.onMessage(msg);
    }
  }
  send(msg) {
    const body = Buffer.from(JSON.stringify({ jsonrpc: "2.0", ...msg }));
    this.proc.stdin.write(`Content-Length: ${body.length}\r\n\r\n`);
    this.proc.stdin.write(body);
  }
  request(method, params) {
    const id = this.nextId++;
    this.send({ id, method, params });
    return new Promise((resolve, reject) => this.pending.set(id, { resolve, reject }));
  }
  notify(method, params) {
    this.send({ method, params });
  }
  onMessage(msg) {
    if (msg.id !== undefined && msg.method === undefined) {
      const p = this.pending.get(msg.id);
      this.pending.delete(msg.id);
      if (msg.error) p?.reject(new Error(`${msg.error.code}: ${msg.error.message}`));
      else p?.resolve(msg.result);
      return;
    }
    if (msg.method === "workspace/configuration") {
      // One answer per item asked for: the yaml section, else nothing.
      this.send({ id: msg.id, result: msg.params.items.map((i) => (i.section === "yaml" ? settings.yaml : null)) });
      return;
    }
    if (msg.id !== undefined) {
      // client/registerCapability and the like: accept.
      this.send({ id: msg.id, result: null });
      return;
    }
    if (msg.method === "textDocument/publishDiagnostics") {
      const list = this.diagnostics.get(msg.params.uri) ?? [];
      list.push(msg.params);
      this.diagnostics.set(msg.params.uri, list);
      this.waiters = this.waiters.filter((w) => !w(msg.params));
    }
  }
  // Resolves with the diagnostics of `uri` at `version` (the server publishes once per change).
  diagnosticsOf(uri, version) {
    const have = (this.diagnostics.get(uri) ?? []).find((p) => p.version === version || p.version === undefined);
    if (have) return Promise.resolve(have.diagnostics);
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => reject(new Error(`no diagnostics for ${uri} within 60 s`)), 60000);
      this.waiters.push((p) => {
        if (p.uri !== uri || (p.version !== undefined && p.version !== version)) return false;
        clearTimeout(timer);
        resolve(p.diagnostics);
        return true;
      });
    });
  }
}

const settings = {
  yaml: {
    validate: true,
    completion: true,
    hover: true,
    schemaStore: { enable: false },
    schemas: {},
    format: { enable: false },
  },
};

const failures = [];
const fail = (msg) => failures.push(msg);

const client = new Client(serverPath);
await client.request("initialize", {
  processId: process.pid,
  rootUri: pathToFileURL(dirname(mission)).href,
  capabilities: {
    workspace: { configuration: true, didChangeConfiguration: { dynamicRegistration: true } },
    textDocument: {
      completion: { completionItem: { snippetSupport: true, documentationFormat: ["markdown", "plaintext"] } },
      hover: { contentFormat: ["markdown", "plaintext"] },
      publishDiagnostics: { versionSupport: true },
    },
  },
  initializationOptions: {},
});
client.notify("initialized", {});
client.notify("workspace/didChangeConfiguration", { settings });

let version = 0;
function open(uri, text) {
  version += 1;
  client.notify("textDocument/didOpen", { textDocument: { uri, languageId: "yaml", version, text } });
  return version;
}
function close(uri) {
  client.notify("textDocument/didClose", { textDocument: { uri } });
}
const labels = (r) => (Array.isArray(r) ? r : r?.items ?? []).map((i) => i.label);

// ---- 1. completion ----
const schema = JSON.parse(execFileSync(seahelm, ["schema", "mission"], { encoding: "utf8" }));
const kinds = (schema.definitions?.Node?.oneOf ?? []).flatMap((v) => Object.keys(v.properties ?? {}));
const topKeys = Object.keys(schema.properties ?? {});
if (kinds.length < 10) fail(`seahelm schema mission lists only ${kinds.length} node kinds`);

const missionText = readFileSync(mission, "utf8");
// Completion is asked in a copy beside the mission (the modeline is relative to it) where
// `tree:` is emptied: the editor's state while a node is typed.
const scratch = join(dirname(mission), `.editor-check-${process.pid}.yaml`);
const lines = missionText.split("\n");
const treeAt = lines.findIndex((l) => /^tree:\s*$/.test(l));
if (treeAt < 0) fail(`${missionArg}: no \`tree:\` line to complete under`);
try {
  if (treeAt >= 0) {
    let end = treeAt + 1;
    while (end < lines.length && (/^\s/.test(lines[end]) || lines[end] === "")) end += 1;
    const edited = [...lines.slice(0, treeAt + 1), "  ", ...lines.slice(end)].join("\n");
    writeFileSync(scratch, edited);
    const uri = pathToFileURL(scratch).href;
    open(uri, edited);
    const got = new Set(
      labels(await client.request("textDocument/completion", { textDocument: { uri }, position: { line: treeAt + 1, character: 2 } }))
    );
    const missing = kinds.filter((k) => !got.has(k));
    if (missing.length) fail(`completion under \`tree:\` lacks ${missing.length} of ${kinds.length} node kinds: ${missing.join(", ")}`);
    else console.log(`completion under tree: offers all ${kinds.length} node kinds`);
    close(uri);

    // The top level: a blank line at the end of the file.
    const top = `${lines.slice(0, 1).join("\n")}\n\n`;
    writeFileSync(scratch, top);
    open(uri, top);
    const gotTop = new Set(
      labels(await client.request("textDocument/completion", { textDocument: { uri }, position: { line: 1, character: 0 } }))
    );
    const missingTop = topKeys.filter((k) => !gotTop.has(k));
    if (missingTop.length) fail(`completion at the top level lacks ${missingTop.join(", ")} (of ${topKeys.length})`);
    else console.log(`completion at the top level offers all ${topKeys.length} keys`);
    close(uri);

    // Hover on a node kind names the node, not the file's type.
    const hoverLine = lines.findIndex((l, i) => i > treeAt && /^\s+\w+:\s*$/.test(l));
    if (hoverLine >= 0) {
      writeFileSync(scratch, missionText);
      open(uri, missionText);
      const col = lines[hoverLine].search(/\S/);
      const h = await client.request("textDocument/hover", { textDocument: { uri }, position: { line: hoverLine, character: col + 1 } });
      const text = typeof h?.contents === "string" ? h.contents : h?.contents?.value ?? "";
      const kind = lines[hoverLine].trim().replace(/:$/, "");
      if (!text || /MissionFile/.test(text)) fail(`hover on \`${kind}\` (line ${hoverLine + 1}) reads ${JSON.stringify(text.slice(0, 80))}`);
      else console.log(`hover on \`${kind}\`: ${JSON.stringify(text.split("\n")[0])}`);
      close(uri);
    }
  }
} finally {
  rmSync(scratch, { force: true });
}

// ---- 2. the mission is clean, the corpus is caught ----
async function diagnose(path) {
  const uri = pathToFileURL(path).href;
  const v = open(uri, readFileSync(path, "utf8"));
  const d = await client.diagnosticsOf(uri, v);
  close(uri);
  return d;
}
const show = (d) => d.map((x) => `${x.range.start.line + 1}: ${x.message}`).join("; ");

const clean = await diagnose(mission);
if (clean.length) fail(`${missionArg}: the mission itself gets diagnostics: ${show(clean)}`);
const walk = (dir) =>
  readdirSync(dir, { withFileTypes: true }).flatMap((e) =>
    e.isDirectory() ? walk(join(dir, e.name)) : e.name.endsWith(".yaml") ? [join(dir, e.name)] : []
  );
let cleanCount = 0;
for (const dir of cleanDirs) {
  for (const path of walk(resolve(dir)).sort()) {
    const d = await diagnose(path);
    cleanCount += 1;
    if (d.length) fail(`${path}: a shipped file gets diagnostics: ${show(d)}`);
  }
}
if (cleanDirs.length) console.log(`${cleanCount} shipped files under ${cleanDirs.join(", ")}: no diagnostics`);

let caught = 0;
let expressible = 0;
const cannot = [];
for (const name of readdirSync(corpus).filter((f) => f.endsWith(".yaml")).sort()) {
  const path = join(corpus, name);
  const text = readFileSync(path, "utf8");
  const line = /^# editor: line (\d+)\s*$/m.exec(text);
  const none = /^# editor: none\b(.*)$/m.exec(text);
  const message = /^# editor-message: (.+)$/m.exec(text);
  if (!line && !none) {
    fail(`${name}: states neither \`# editor: line N\` nor \`# editor: none\``);
    continue;
  }
  const d = await diagnose(path);
  if (none) {
    cannot.push(`${name}:${none[1]}`);
    if (d.length) fail(`${name}: marked as beyond the schema but gets ${show(d)}`);
    continue;
  }
  expressible += 1;
  const want = Number(line[1]);
  const on = d.filter((x) => x.range.start.line + 1 === want);
  if (!on.length) {
    fail(`${name}: no diagnostic on line ${want} (got ${d.length ? show(d) : "none"})`);
  } else if (message && !on.some((x) => x.message.includes(message[1].trim()))) {
    fail(`${name}: line ${want} reads ${show(on)}, not \`${message[1].trim()}\``);
  } else {
    caught += 1;
    console.log(`${name}: line ${want}: ${on[0].message.split("\n")[0]}`);
  }
}
console.log(`corpus: the schema catches ${caught} of ${expressible} it can express; ${cannot.length} it cannot:`);
for (const c of cannot) console.log(`  ${c}`);

await client.request("shutdown", null).catch(() => {});
client.notify("exit", null);
setTimeout(() => client.proc.kill(), 2000).unref();

if (failures.length) {
  for (const f of failures) console.error(`editor check: ${f}`);
  process.exit(1);
}
console.log("editor check: ok");
