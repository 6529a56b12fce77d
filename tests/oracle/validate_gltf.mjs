// Runs the Khronos glTF-Validator (npm package gltf-validator, pinned in package.json) over glTF
// and GLB files, as the test suite requires of every file posec writes: 0 errors and 0 warnings.
//
// usage: node validate_gltf.mjs [--max-messages N] FILE.glb|FILE.gltf …
//
// A .glb (or any file that does not start with "{") is validated with validateBytes; a .gltf with
// validateString, its external resources (buffers, images) read from the files its URIs name,
// relative to the .gltf's folder (data: URIs the validator decodes itself). Every issue is
// counted (maxIssues 0: no cap).
//
// Per file it prints one line
//
//   FILE: E errors, W warnings, I infos, H hints  ok|FAIL
//
// then every error and warning, one a line, as
//
//   error|warning CODE POINTER: MESSAGE
//
// (--max-messages N prints only the first N of them, with a count of the rest), then the infos and
// hints grouped by code (`info CODE xN: first message (POINTER)`), and a summary of what the
// validator saw (generator, nodes, skins, animations, meshes, resources).
//
// A file fails when it has an error or a warning, cannot be read, or the validator rejects it
// (unknown format, bad arguments). The last line is "N passed, N failed". Exit 0 when every file
// passed, 1 otherwise, 2 on bad usage or when the validator cannot be loaded.

import { readFile } from "node:fs/promises";
import path from "node:path";

let maxMessages = Infinity;
const files = [];
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; i++) {
  const a = argv[i];
  if (a === "--max-messages" || a.startsWith("--max-messages=")) {
    const v = a.includes("=") ? a.slice(a.indexOf("=") + 1) : argv[++i];
    maxMessages = Number(v);
    if (v === undefined || v === "" || !Number.isInteger(maxMessages) || maxMessages < 0) {
      usage(`bad --max-messages value "${v}"`);
    }
  } else if (a === "--help" || a === "-h") {
    process.stdout.write("usage: node validate_gltf.mjs [--max-messages N] FILE.glb|FILE.gltf ...\n");
    process.exit(0);
  } else if (a.startsWith("--") && a !== "--") {
    usage(`unknown option ${a}`);
  } else if (a !== "--") {
    files.push(a);
  }
}
if (files.length === 0) usage("no files given");

function usage(msg) {
  process.stderr.write(`validate_gltf: ${msg}\nusage: node validate_gltf.mjs [--max-messages N] FILE.glb|FILE.gltf ...\n`);
  process.exit(2);
}

let validator;
try {
  validator = await import("gltf-validator");
  validator = validator.default ?? validator;
} catch (e) {
  process.stderr.write(`validate_gltf: cannot load gltf-validator (run npm ci in tests/oracle): ${e.message}\n`);
  process.exit(2);
}

const SEVERITY = ["error", "warning", "info", "hint"];

// External resources of a .gltf: URIs relative to its folder, percent-decoded (glTF URIs are
// RFC 3986 references).
function resourceLoader(file) {
  const dir = path.dirname(path.resolve(file));
  return async (uri) => {
    let rel;
    try {
      rel = decodeURIComponent(uri);
    } catch {
      throw new Error(`bad URI "${uri}"`);
    }
    try {
      return new Uint8Array(await readFile(path.resolve(dir, rel)));
    } catch (e) {
      // The validator turns a rejection into an IO_ERROR issue (an error) that names the URI.
      throw `${e.code ?? e.name}: cannot read ${path.resolve(dir, rel)}`;
    }
  };
}

async function validate(file) {
  const bytes = await readFile(file);
  const options = {
    uri: path.basename(file),
    maxIssues: 0,
    writeTimestamp: false,
    externalResourceFunction: resourceLoader(file),
  };
  const isJson = /\.gltf$/i.test(file) || (!/\.glb$/i.test(file) && bytes.length > 0 && bytes[0] === 0x7b);
  if (isJson) return validator.validateString(bytes.toString("utf8"), options);
  options.format = "glb";
  return validator.validateBytes(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.length), options);
}

function summaryOf(report) {
  const info = report.info ?? {};
  const parts = [];
  if (info.generator) parts.push(`generator "${info.generator}"`);
  if (info.version) parts.push(`glTF ${info.version}`);
  for (const [k, label] of [["animationCount", "animations"], ["materialCount", "materials"],
                            ["drawCallCount", "draw calls"], ["totalVertexCount", "vertices"],
                            ["totalTriangleCount", "triangles"], ["maxInfluences", "max influences"]]) {
    if (typeof info[k] === "number") parts.push(`${info[k]} ${label}`);
  }
  if (typeof info.hasSkins === "boolean") parts.push(info.hasSkins ? "skinned" : "no skins");
  const res = (info.resources ?? []).map((r) => `${r.pointer} ${r.storage}${r.byteLength !== undefined ? " " + r.byteLength + " B" : ""}`);
  if (res.length) parts.push(`resources: ${res.join(", ")}`);
  return parts.join(", ");
}

let passed = 0;
let failed = 0;
const print = (s) => process.stdout.write(s + "\n");
for (const file of files) {
  let report;
  try {
    report = await validate(file);
  } catch (e) {
    print(`${file}: FAIL (${e && e.code ? e.code + ": " : ""}${e && e.message ? e.message : String(e)})`);
    failed++;
    continue;
  }
  const issues = report.issues ?? {};
  const n = [issues.numErrors ?? 0, issues.numWarnings ?? 0, issues.numInfos ?? 0, issues.numHints ?? 0];
  const messages = issues.messages ?? [];
  const bad = n[0] > 0 || n[1] > 0 || issues.truncated === true;
  print(`${file}: ${n[0]} errors, ${n[1]} warnings, ${n[2]} infos, ${n[3]} hints  ${bad ? "FAIL" : "ok"}` +
        (issues.truncated ? " (issue list truncated)" : ""));
  const serious = messages.filter((m) => m.severity <= 1);
  serious.slice(0, maxMessages).forEach((m) => {
    print(`  ${SEVERITY[m.severity]} ${m.code} ${m.pointer ?? (m.offset !== undefined ? "@" + m.offset : "-")}: ${m.message}`);
  });
  if (serious.length > maxMessages) print(`  ... ${serious.length - maxMessages} more errors and warnings`);
  const groups = new Map();
  for (const m of messages) {
    if (m.severity <= 1) continue;
    const k = `${SEVERITY[m.severity] ?? m.severity} ${m.code}`;
    if (!groups.has(k)) groups.set(k, { count: 0, first: m });
    groups.get(k).count++;
  }
  for (const [k, g] of groups) {
    print(`  ${k} x${g.count}: ${g.first.message} (${g.first.pointer ?? "-"})`);
  }
  const summary = summaryOf(report);
  if (summary) print(`  validator ${report.validatorVersion ?? validator.version()}: ${summary}`);
  if (bad) failed++;
  else passed++;
}
print(`${passed} passed, ${failed} failed`);
process.exitCode = failed ? 1 : 0;
