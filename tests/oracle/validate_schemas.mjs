// Checks schemas/*.schema.json with a real JSON Schema validator (ajv, draft 2020-12, strict mode)
// against the repository's samples, the JSON examples of docs/formats.md and the fixtures.
//
// usage: node validate_schemas.mjs REPO_ROOT
//
//   samples/**/*.skeleton.json, samples/**/*.pose.json,
//   samples/**/*.ik.json                                 must be accepted (at least one of each)
//   docs/formats.md, ```json blocks with a posec format   must be accepted
//   tests/fixtures/{skeleton,pose}/valid/                  must be accepted
//   tests/fixtures/pose/skeleton.json                      must be accepted (skeleton schema)
//   tests/fixtures/{skeleton,pose}/invalid/structural/     must be rejected, and one of the schema's
//                                                          errors must be at the JSON pointer that
//                                                          expected.tsv gives for the file
//   tests/fixtures/{skeleton,pose}/invalid/semantic/       errors the schema cannot see: a file that
//                                                          is valid JSON must be accepted (else it
//                                                          belongs in structural/) and its pointer in
//                                                          expected.tsv must exist in it; a file that
//                                                          is not JSON is skipped by the schema, and
//                                                          its LINE:COL in expected.tsv must be where
//                                                          a strict JSON parser stops
//
// Prints one line per check, then "N passed, N failed"; exits 1 on any failure, 77 (skipped) when
// ajv is not installed (run `npm ci` in tests/oracle), 2 on bad usage.

import { existsSync, readdirSync, readFileSync } from "node:fs";
import { dirname, join, relative, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));

if (process.argv.length !== 3) {
  console.error("usage: node validate_schemas.mjs REPO_ROOT");
  process.exit(2);
}
const root = resolve(process.argv[2]);

if (!existsSync(join(here, "node_modules", "ajv", "package.json"))) {
  console.log(`ajv is not installed: run \`npm ci\` in ${here} (tests/oracle) first; schema test skipped`);
  process.exit(77);
}
const { default: Ajv2020 } = await import("ajv/dist/2020.js");

let passed = 0;
let failed = 0;
const rel = (path) => relative(root, path);
function ok(what, detail = "") {
  passed++;
  console.log(`ok   ${what}${detail ? `: ${detail}` : ""}`);
}
function fail(what, reason) {
  failed++;
  console.log(`FAIL ${what}: ${reason}`);
}

// ---- JSON pointers -------------------------------------------------------------------------

const escapeToken = (token) => String(token).replaceAll("~", "~0").replaceAll("/", "~1");

function resolvePointer(doc, pointer) {
  if (pointer === "") return { found: true, value: doc };
  if (!pointer.startsWith("/")) return { found: false };
  let value = doc;
  for (const raw of pointer.slice(1).split("/")) {
    const token = raw.replaceAll("~1", "/").replaceAll("~0", "~");
    if (Array.isArray(value)) {
      if (!/^(0|[1-9][0-9]*)$/.test(token) || Number(token) >= value.length) return { found: false };
      value = value[Number(token)];
    } else if (value !== null && typeof value === "object" && Object.hasOwn(value, token)) {
      value = value[token];
    } else {
      return { found: false };
    }
  }
  return { found: true, value };
}

// The places an ajv error points at: the value it is about, and for errors about a key or an
// item (unknown key, bad key name, duplicate item) that key or item too.
function errorPointers(error) {
  const at = error.instancePath;
  const pointers = [at];
  const p = error.params ?? {};
  if (error.keyword === "additionalProperties") pointers.push(`${at}/${escapeToken(p.additionalProperty)}`);
  if (error.keyword === "unevaluatedProperties") pointers.push(`${at}/${escapeToken(p.unevaluatedProperty)}`);
  if (error.keyword === "propertyNames") pointers.push(`${at}/${escapeToken(p.propertyName)}`);
  if (error.propertyName !== undefined) pointers.push(`${at}/${escapeToken(error.propertyName)}`);
  if (error.keyword === "uniqueItems") pointers.push(`${at}/${p.i}`, `${at}/${p.j}`);
  return pointers;
}

const describeError = (e) =>
  `${e.instancePath || "(root)"} ${e.message}` +
  (e.params?.additionalProperty !== undefined ? ` "${e.params.additionalProperty}"` : "") +
  (e.params?.unevaluatedProperty !== undefined ? ` "${e.params.unevaluatedProperty}"` : "") +
  (e.params?.allowedValues ? ` (${e.params.allowedValues.join(", ")})` : "") +
  (e.propertyName !== undefined ? ` (key "${e.propertyName}")` : "");

function describeErrors(errors, max = 4) {
  const lines = errors.map(describeError);
  return lines.slice(0, max).join("; ") + (lines.length > max ? `; … (${lines.length} errors)` : "");
}

// ---- strict JSON syntax: where a parser following RFC 8259 stops ---------------------------

// Returns null for valid JSON, else the offset of the first character that cannot continue a JSON
// text (the length of the text when it ends too early).
function syntaxErrorOffset(text) {
  let i = 0;
  class Stop { constructor(at) { this.at = at; } }
  const stop = (at = i) => { throw new Stop(at); };
  const ws = () => { while (i < text.length && " \t\n\r".includes(text[i])) i++; };
  const digits = () => { const start = i; while (i < text.length && text[i] >= "0" && text[i] <= "9") i++; if (i === start) stop(); };
  function string() {
    i++; // opening quote
    for (;;) {
      if (i >= text.length) stop();
      const c = text[i];
      if (c === "\"") { i++; return; }
      if (c.charCodeAt(0) < 0x20) stop();
      if (c === "\\") {
        i++;
        if (i >= text.length) stop();
        if ("\"\\/bfnrt".includes(text[i])) { i++; continue; }
        if (text[i] !== "u") stop();
        i++;
        for (let k = 0; k < 4; k++, i++) if (i >= text.length || !/[0-9a-fA-F]/.test(text[i])) stop();
        continue;
      }
      i++;
    }
  }
  function number() {
    if (text[i] === "-") i++;
    if (text[i] === "0") i++; else digits();
    if (text[i] === ".") { i++; digits(); }
    if (text[i] === "e" || text[i] === "E") { i++; if (text[i] === "+" || text[i] === "-") i++; digits(); }
  }
  function literal(word) {
    for (const c of word) { if (text[i] !== c) stop(); i++; }
  }
  function value() {
    ws();
    const c = text[i];
    if (c === "{") {
      i++; ws();
      if (text[i] === "}") { i++; return; }
      for (;;) {
        if (text[i] !== "\"") stop();
        string(); ws();
        if (text[i] !== ":") stop();
        i++; value(); ws();
        if (text[i] === ",") { i++; ws(); continue; }
        if (text[i] === "}") { i++; return; }
        stop();
      }
    }
    if (c === "[") {
      i++; ws();
      if (text[i] === "]") { i++; return; }
      for (;;) {
        value(); ws();
        if (text[i] === ",") { i++; continue; }
        if (text[i] === "]") { i++; return; }
        stop();
      }
    }
    if (c === "\"") return string();
    if (c === "-" || (c >= "0" && c <= "9")) return number();
    if (c === "t") return literal("true");
    if (c === "f") return literal("false");
    if (c === "n") return literal("null");
    stop();
  }
  try {
    value(); ws();
    if (i !== text.length) stop();
    return null;
  } catch (e) {
    if (e instanceof Stop) return Math.min(e.at, text.length);
    throw e;
  }
}

function lineColumn(text, offset) {
  const before = text.slice(0, offset);
  const line = before.split("\n").length;
  const column = offset - (before.lastIndexOf("\n") + 1) + 1;
  return `${line}:${column}`;
}

// Reads a file as JSON: {doc} or {syntax: "LINE:COL", detail}. Cross-checks the offset with
// V8's own parser where V8 names one.
function readJson(path) {
  const text = readFileSync(path, "utf8");
  let doc;
  let v8Message = null;
  try {
    doc = JSON.parse(text);
  } catch (e) {
    v8Message = e.message;
  }
  const offset = syntaxErrorOffset(text);
  if (v8Message === null && offset === null) return { doc };
  if (v8Message === null || offset === null) {
    return { disagreement: `JSON.parse ${v8Message === null ? "accepts" : `rejects (${v8Message})`} but the strict scanner ${offset === null ? "accepts" : `stops at ${lineColumn(text, offset)}`}` };
  }
  const v8Offset = /at position (\d+)/.exec(v8Message);
  if (v8Offset && Number(v8Offset[1]) !== offset) {
    return { disagreement: `JSON.parse stops at ${lineColumn(text, Number(v8Offset[1]))} (${v8Message}), the strict scanner at ${lineColumn(text, offset)}` };
  }
  return { syntax: lineColumn(text, offset), detail: v8Message };
}

// ---- the schemas -----------------------------------------------------------------------------

const ajv = new Ajv2020({ strict: true, allErrors: true });
const validators = {};
for (const kind of ["skeleton", "pose", "ik-targets"]) {
  const path = join(root, "schemas", `${kind}.schema.json`);
  const what = rel(path);
  try {
    const schema = JSON.parse(readFileSync(path, "utf8"));
    const expectedId = `https://posec.dev/schemas/${kind}.schema.json`;
    if (schema.$schema !== "https://json-schema.org/draft/2020-12/schema") throw new Error(`$schema is not draft 2020-12`);
    if (schema.$id !== expectedId) throw new Error(`$id is not ${expectedId}`);
    validators[kind] = ajv.compile(schema);
    ok(what, "compiles in strict mode");
  } catch (e) {
    fail(what, e.message);
  }
}

function mustAccept(kind, path, what = rel(path)) {
  const validate = validators[kind];
  if (!validate) return fail(what, `the ${kind} schema did not compile`);
  if (!existsSync(path)) return fail(what, "missing");
  const read = readJson(path);
  if (read.doc === undefined) return fail(what, `not valid JSON: ${read.disagreement ?? `${read.syntax}: ${read.detail}`}`);
  if (validate(read.doc)) ok(what);
  else fail(what, `rejected by the ${kind} schema: ${describeErrors(validate.errors)}`);
}

function listFiles(dir, accept) {
  const out = [];
  if (!existsSync(dir)) return out;
  for (const entry of readdirSync(dir, { withFileTypes: true })) {
    const path = join(dir, entry.name);
    if (entry.isDirectory()) out.push(...listFiles(path, accept));
    else if (entry.isFile() && accept(entry.name)) out.push(path);
  }
  return out.sort();
}

// ---- samples ---------------------------------------------------------------------------------

const samples = join(root, "samples");
for (const [kind, suffix] of [["skeleton", ".skeleton.json"], ["pose", ".pose.json"], ["ik-targets", ".ik.json"]]) {
  const files = listFiles(samples, (name) => name.endsWith(suffix));
  if (files.length === 0) fail(`samples/**/*${suffix}`, "no sample found");
  for (const path of files) mustAccept(kind, path);
}

// ---- docs/formats.md -------------------------------------------------------------------------

{
  const path = join(root, "docs", "formats.md");
  if (!existsSync(path)) {
    fail(rel(path), "missing");
  } else {
    const text = readFileSync(path, "utf8");
    const fence = /^```json[ \t]*\n([\s\S]*?)^```/gm;
    let m;
    while ((m = fence.exec(text)) !== null) {
      const line = text.slice(0, m.index).split("\n").length;
      const what = `${rel(path)}:${line}`;
      let doc;
      try { doc = JSON.parse(m[1]); } catch (e) { fail(what, `example is not valid JSON: ${e.message}`); continue; }
      const kind = { "posec-skeleton": "skeleton", "posec-pose": "pose", "posec-ik-targets": "ik-targets" }[doc?.format];
      if (!kind) { ok(what, "not a posec file (no check)"); continue; }
      const validate = validators[kind];
      if (!validate) fail(what, `the ${kind} schema did not compile`);
      else if (validate(doc)) ok(what, `${kind} example`);
      else fail(what, `${kind} example rejected: ${describeErrors(validate.errors)}`);
    }
  }
}

// ---- fixtures --------------------------------------------------------------------------------

const fixtures = join(root, "tests", "fixtures");
const isFixture = (name) => name.endsWith(".json");

mustAccept("skeleton", join(fixtures, "pose", "skeleton.json"));

for (const kind of ["skeleton", "pose"]) {
  const validDir = join(fixtures, kind, "valid");
  const valid = listFiles(validDir, isFixture);
  if (valid.length === 0) fail(rel(validDir), "no fixture found");
  for (const path of valid) mustAccept(kind, path);

  for (const category of ["structural", "semantic"]) {
    const dir = join(fixtures, kind, "invalid", category);
    const files = existsSync(dir)
      ? readdirSync(dir, { withFileTypes: true }).filter((e) => e.isFile() && isFixture(e.name)).map((e) => e.name).sort()
      : [];
    if (files.length === 0) fail(rel(dir), "no fixture found");

    // expected.tsv: FILENAME<TAB>LOCATION (a JSON pointer, empty for the root, or LINE:COL).
    const tsvPath = join(dir, "expected.tsv");
    const expected = new Map();
    if (!existsSync(tsvPath)) {
      fail(rel(tsvPath), "missing");
    } else {
      readFileSync(tsvPath, "utf8").split("\n").forEach((line, index) => {
        line = line.replace(/\r$/, "");
        if (line === "" || line.startsWith("#")) return;
        const where = `${rel(tsvPath)}:${index + 1}`;
        const fields = line.split("\t");
        if (fields.length !== 2) return fail(where, `expected FILENAME<TAB>LOCATION, got ${JSON.stringify(line)}`);
        const [name, location] = fields;
        if (expected.has(name)) return fail(where, `${name} listed twice`);
        if (location !== "" && !location.startsWith("/") && !/^[1-9][0-9]*:[1-9][0-9]*$/.test(location)) {
          return fail(where, `location ${JSON.stringify(location)} is neither a JSON pointer nor LINE:COL`);
        }
        expected.set(name, location);
        if (!files.includes(name)) fail(where, `${name} is not a fixture in ${rel(dir)}`);
      });
    }

    for (const name of files) {
      const path = join(dir, name);
      const what = rel(path);
      if (!expected.has(name)) { fail(what, `not listed in ${rel(tsvPath)}`); continue; }
      const location = expected.get(name);
      const validate = validators[kind];
      if (!validate) { fail(what, `the ${kind} schema did not compile`); continue; }
      const read = readJson(path);
      if (read.disagreement) { fail(what, read.disagreement); continue; }

      if (read.doc === undefined) {
        if (category === "structural") fail(what, `not valid JSON (${read.syntax}): syntax errors belong in semantic/`);
        else if (location !== read.syntax) fail(what, `expected.tsv says ${location || "(root)"}, the JSON syntax breaks at ${read.syntax}`);
        else ok(what, `syntax error at ${read.syntax} (not a schema check)`);
        continue;
      }
      if (/^\d+:\d+$/.test(location)) { fail(what, `valid JSON, but expected.tsv gives a line and column (${location})`); continue; }
      if (!resolvePointer(read.doc, location).found) {
        // Every location names something in the file: a bad value, an unknown key, or the object
        // that lacks a required key.
        fail(what, `expected pointer ${location} does not exist in the file`);
        continue;
      }
      const accepted = validate(read.doc);
      if (category === "structural") {
        if (accepted) { fail(what, `accepted by the ${kind} schema (expected a rejection at ${location || "(root)"})`); continue; }
        const matches = validate.errors.filter((e) => errorPointers(e).includes(location));
        if (matches.length > 0) ok(what, `rejected at ${location || "(root)"}: ${describeErrors(matches, 2)}`);
        else fail(what, `rejected, but not at ${location || "(root)"}: ${describeErrors(validate.errors)}`);
      } else if (accepted) {
        ok(what, `accepted by the schema; the parser must reject it at ${location || "(root)"}`);
      } else {
        fail(what, `rejected by the ${kind} schema, so it belongs in structural/: ${describeErrors(validate.errors)}`);
      }
    }
  }
}

console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
