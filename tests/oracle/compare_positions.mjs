// Compares two world-position CSVs (`frame,time,joint,x,y,z`, as posec's `--csv positions` and
// three_bvh_positions.mjs write them), row by row matched by (frame, joint).
//
// usage: node compare_positions.mjs [--tol T] A.csv B.csv
//
// Every (frame, joint) of one file must be in the other: what is missing on either side is listed
// (the first few, with a count), and a (frame, joint) given twice in one file is an error. Over the
// pairs present in both, it prints the largest distance |A - B| between positions and where it
// occurs, the skeleton height H (the diagonal of the bounding box of all joint positions in frame 0
// of A) and max/H. The time column is read but not compared. Fields may be quoted as RFC 4180 says
// (joint names with commas, quotes, CR or LF); lines end in LF or CRLF.
//
// The last line is a summary for scripts:
//   summary: frames=F joints=J rows=R max=M H=H ratio=M/H missing=K result=ok|FAIL
// (F, J: distinct frames and joints of A). Exit 0 when nothing is missing and max/H <= T (default
// 1e-5), 1 otherwise, 2 on bad usage or a malformed file.

import { createReadStream } from "node:fs";

let tol = 1e-5;
// --float32: a point within a few float32 steps of its own coordinates also passes. glTF stores
// keyframes as float32, so a joint far from the origin (a root that travelled) cannot be closer
// than that, however small the skeleton.
let float32 = false;
const files = [];
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; i++) {
  const a = argv[i];
  if (a === "--tol" || a.startsWith("--tol=")) {
    const v = a === "--tol" ? argv[++i] : a.slice(6);
    tol = Number(v);
    if (v === undefined || v === "" || !(tol >= 0)) usage(`bad --tol value "${v}"`);
  } else if (a === "--float32") {
    float32 = true;
  } else if (a.startsWith("--") && a !== "--") {
    usage(`unknown option ${a}`);
  } else {
    files.push(a);
  }
}
if (files.length !== 2) usage("two CSV files expected");

function usage(msg) {
  process.stderr.write(`compare_positions: ${msg}\nusage: node compare_positions.mjs [--tol T] A.csv B.csv\n`);
  process.exit(2);
}
function malformed(file, line, msg) {
  process.stderr.write(`compare_positions: ${file}:${line}: ${msg}\n`);
  process.exit(2);
}

// Streams the records of an RFC 4180 CSV file: calls onRecord(fields, lineNumber) for each
// non-empty record. Quoted fields may hold commas, doubled quotes and line breaks; records end in
// LF, CRLF or CR. A state machine, so that a chunk boundary can fall anywhere.
async function readCsv(file, onRecord) {
  const START = 0, UNQUOTED = 1, QUOTED = 2, QUOTE_IN_QUOTED = 3;
  let state = START;
  let fields = [];
  let field = "";
  let line = 1; // line of the current character
  let recordLine = 1; // line where the current record began
  let skipLF = false; // the previous character was a CR that ended a record
  const endField = () => {
    fields.push(field);
    field = "";
    state = START;
  };
  const endRecord = () => {
    endField();
    if (!(fields.length === 1 && fields[0] === "")) onRecord(fields, recordLine);
    fields = [];
  };
  try {
    const stream = createReadStream(file, { encoding: "utf8", highWaterMark: 1 << 16 });
    for await (const chunk of stream) {
      for (let i = 0; i < chunk.length; i++) {
        const c = chunk[i];
        if (skipLF) {
          skipLF = false;
          if (c === "\n") continue;
        }
        const eol = c === "\n" || c === "\r";
        switch (state) {
          case QUOTED:
            if (c === '"') state = QUOTE_IN_QUOTED;
            else {
              if (c === "\n" || (c === "\r" && chunk[i + 1] !== "\n")) line++;
              field += c;
            }
            continue;
          case QUOTE_IN_QUOTED:
            if (c === '"') {
              field += '"';
              state = QUOTED;
              continue;
            }
            if (c !== "," && !eol) malformed(file, line, `character "${c}" after a closing quote`);
            break; // , or a line end: handled below
          case START:
            if (c === '"') {
              state = QUOTED;
              continue;
            }
            break;
        }
        if (c === ",") {
          endField();
        } else if (eol) {
          endRecord();
          line++;
          recordLine = line;
          skipLF = c === "\r";
        } else {
          field += c;
          state = UNQUOTED;
        }
      }
    }
  } catch (e) {
    process.stderr.write(`compare_positions: cannot read ${file}: ${e.message}\n`);
    process.exit(2);
  }
  if (state === QUOTED) malformed(file, recordLine, "unterminated quoted field");
  if (state !== START || fields.length) endRecord();
}

const HEADER = ["frame", "time", "joint", "x", "y", "z"];

function parseRow(file, fields, ln) {
  if (fields.length !== 6) malformed(file, ln, `${fields.length} fields, 6 expected`);
  const frame = fields[0];
  if (!/^\d+$/.test(frame)) malformed(file, ln, `frame "${frame}" is not a whole number`);
  const p = [Number(fields[3]), Number(fields[4]), Number(fields[5])];
  for (let k = 0; k < 3; k++) {
    if (fields[3 + k].trim() === "" || !Number.isFinite(p[k])) {
      malformed(file, ln, `${HEADER[3 + k]} "${fields[3 + k]}" is not a finite number`);
    }
  }
  return { frame: Number(frame), joint: fields[2], p };
}

async function readPositions(file, onRow) {
  let first = true;
  await readCsv(file, (fields, ln) => {
    if (first) {
      first = false;
      if (fields.join(",") !== HEADER.join(",")) {
        malformed(file, ln, `header "${fields.join(",")}", expected "${HEADER.join(",")}"`);
      }
      return;
    }
    onRow(parseRow(file, fields, ln), ln);
  });
  if (first) malformed(file, 1, "empty file (no header)");
}

const key = (frame, joint) => frame + "\u0000" + joint;
const show = (frame, joint) => `frame ${frame}, joint ${JSON.stringify(joint)}`;

// A: kept in memory, keyed by (frame, joint).
const [fileA, fileB] = files;
const a = new Map();
const framesA = new Set();
const jointsA = new Set();
const lo = [Infinity, Infinity, Infinity];
const hi = [-Infinity, -Infinity, -Infinity];
let firstFrame = Infinity;
const duplicates = [];
await readPositions(fileA, (r, ln) => {
  const k = key(r.frame, r.joint);
  if (a.has(k)) {
    duplicates.push(`${fileA}:${ln}: ${show(r.frame, r.joint)} given twice`);
    return;
  }
  a.set(k, r.p);
  framesA.add(r.frame);
  jointsA.add(r.joint);
});
// H from frame 0 of A (the smallest frame number, should A not start at 0).
for (const f of framesA) firstFrame = Math.min(firstFrame, f);
for (const [k, p] of a) {
  if (Number(k.slice(0, k.indexOf("\u0000"))) !== firstFrame) continue;
  for (let c = 0; c < 3; c++) {
    lo[c] = Math.min(lo[c], p[c]);
    hi[c] = Math.max(hi[c], p[c]);
  }
}
const H = a.size ? Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) : 0;

// B: streamed against A.
const seenB = new Set();
const missingInA = [];
let missingInACount = 0;
let rowsB = 0;
let matched = 0;
let max = 0;
let where = null;
let float32Exceeded = 0;  // points beyond both tol·H and the float32 floor (checked once H is known)
const pending = [];
await readPositions(fileB, (r, ln) => {
  rowsB++;
  const k = key(r.frame, r.joint);
  if (seenB.has(k)) {
    duplicates.push(`${fileB}:${ln}: ${show(r.frame, r.joint)} given twice`);
    return;
  }
  seenB.add(k);
  const pa = a.get(k);
  if (!pa) {
    missingInACount++;
    if (missingInA.length < 8) missingInA.push(show(r.frame, r.joint));
    return;
  }
  matched++;
  const d = Math.hypot(pa[0] - r.p[0], pa[1] - r.p[1], pa[2] - r.p[2]);
  if (float32) {
    const floor = 4 * Math.pow(2, -24) * Math.hypot(pa[0], pa[1], pa[2]);
    if (d > floor) pending.push(d);
  }
  if (d > max || where === null) {
    max = d;
    where = { frame: r.frame, joint: r.joint, pa, pb: r.p };
  }
});
const missingInB = [];
let missingInBCount = 0;
for (const k of a.keys()) {
  if (seenB.has(k)) continue;
  missingInBCount++;
  if (missingInB.length < 8) {
    const i = k.indexOf("\u0000");
    missingInB.push(show(k.slice(0, i), k.slice(i + 1)));
  }
}

// Report.
const out = [];
out.push(`A: ${fileA}: ${a.size} rows, ${framesA.size} frames, ${jointsA.size} joints`);
out.push(`B: ${fileB}: ${rowsB} rows`);
for (const d of duplicates.slice(0, 20)) out.push(`duplicate: ${d}`);
if (duplicates.length > 20) out.push(`duplicate: ... ${duplicates.length - 20} more`);
const listMissing = (what, list, count) => {
  if (!count) return;
  out.push(`${count} (frame, joint) in ${what}:`);
  for (const m of list) out.push(`  ${m}`);
  if (count > list.length) out.push(`  ... ${count - list.length} more`);
};
listMissing(`A but missing in B`, missingInB, missingInBCount);
listMissing(`B but missing in A`, missingInA, missingInACount);
if (where) {
  out.push(`max |A-B| = ${max} at ${show(where.frame, where.joint)}: A (${where.pa.join(", ")}), B (${where.pb.join(", ")})`);
} else {
  out.push(`max |A-B| = 0 (no pairs compared)`);
}
const ratio = max === 0 ? 0 : H > 0 ? max / H : Infinity;
out.push(`skeleton height H (bounding-box diagonal of frame ${firstFrame === Infinity ? 0 : firstFrame} of A) = ${H}`);
const missing = missingInBCount + missingInACount;
for (const d of pending) if (d > tol * H) float32Exceeded++;
const within = float32 ? float32Exceeded === 0 : ratio <= tol;
const ok = missing === 0 && duplicates.length === 0 && matched > 0 && within;
if (float32 && ratio > tol) {
  out.push(`max/H is above tol, but every point is within tol·H or 4 float32 steps of its coordinates` +
           (float32Exceeded ? ` except ${float32Exceeded}` : ""));
}
out.push(`max/H = ${ratio} ${ratio <= tol ? "<=" : ">"} tol ${tol}` + (float32 ? " (--float32)" : "") +
         (matched === 0 ? "; no (frame, joint) pairs to compare" : "") +
         (missing ? `; ${missing} (frame, joint) missing` : "") +
         (duplicates.length ? `; ${duplicates.length} duplicates` : ""));
out.push(`summary: frames=${framesA.size} joints=${jointsA.size} rows=${a.size} max=${max} H=${H} ratio=${ratio} ` +
         `missing=${missing} result=${ok ? "ok" : "FAIL"}`);
process.stdout.write(out.join("\n") + "\n");
process.exitCode = ok ? 0 : 1;
