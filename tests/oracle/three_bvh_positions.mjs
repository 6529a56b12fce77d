// World positions of every joint of a BVH clip, computed by three.js (an implementation no one in
// this project wrote), for comparison with `posec compile FILE --bvh-position add --csv positions`.
//
// usage: node three_bvh_positions.mjs [--three-names] FILE.bvh > positions.csv
//
// The file is parsed by three's BVHLoader (examples/jsm/loaders/BVHLoader.js, parse(text)). For
// every frame i of the clip, each bone's position and quaternion are set from the i-th keyframe of
// its two tracks (the keyframe values themselves, no interpolation: three keeps them in float32),
// the world matrices are updated from the root, and each bone's world position (the translation of
// its matrixWorld) is written as CSV
//
//   frame,time,joint,x,y,z
//
// one row per frame and bone, bones in the order BVHLoader lists them (the file's declaration
// order), time = i * Frame Time, numbers as JavaScript's Number -> string gives them (shortest
// round trip). Joint names are quoted as RFC 4180 says where needed.
//
// Names: three names every End Site "ENDSITE"; here it is written `<parent bone name>_end`, which is
// what posec calls it. BVHLoader also keeps only the first word of a joint name (`JOINT Left Arm`
// becomes "Left"), so the names written are the full names taken from the file's ROOT/JOINT lines,
// after checking that three's name is the first word of each (a note on stderr says when a name was
// longer than three's); --three-names writes three's own names instead. Only the labels come from
// the file: every number comes from three.
//
// Anything BVHLoader reports through console.error/console.warn while parsing (it logs and goes
// on rather than throwing), an exception from it, or a clip whose tracks do not match its bones,
// makes this script print `three.js BVHLoader failed: REASON` on stderr and exit 3. Exit 2 is bad
// usage or an unreadable file. Output is streamed (written in chunks, waiting for the pipe).

import { readFileSync } from "node:fs";
import { once } from "node:events";

let threeNames = false;
const args = process.argv.slice(2).filter((a) => {
  if (a === "--three-names") {
    threeNames = true;
    return false;
  }
  return true;
});
if (args.length !== 1 || args[0].startsWith("--")) {
  process.stderr.write("usage: node three_bvh_positions.mjs [--three-names] FILE.bvh\n");
  process.exit(2);
}
const file = args[0];

let text;
try {
  text = readFileSync(file, "utf8");
} catch (e) {
  process.stderr.write(`three_bvh_positions: cannot read ${file}: ${e.message}\n`);
  process.exit(2);
}

function fail(reason) {
  process.stderr.write(`three.js BVHLoader failed: ${reason}\n`);
  process.exit(3);
}

let BVHLoader;
try {
  ({ BVHLoader } = await import("three/examples/jsm/loaders/BVHLoader.js"));
} catch (e) {
  process.stderr.write(`three_bvh_positions: cannot load three (run npm ci in tests/oracle): ${e.message}\n`);
  process.exit(2);
}

// --- parse with three, catching what it logs -------------------------------------------------
const complaints = [];
const savedError = console.error;
const savedWarn = console.warn;
console.error = (...a) => complaints.push(a.map(String).join(" "));
console.warn = (...a) => complaints.push(a.map(String).join(" "));
let result;
try {
  result = new BVHLoader().parse(text);
} catch (e) {
  console.error = savedError;
  console.warn = savedWarn;
  fail(`${e.name}: ${e.message}${complaints.length ? " (after: " + complaints.join("; ") + ")" : ""}`);
} finally {
  console.error = savedError;
  console.warn = savedWarn;
}
if (complaints.length) fail(complaints.join("; "));

const bones = result.skeleton.bones;
const tracks = result.clip.tracks;

// --- the file's own names, in declaration order (labels only) ---------------------------------
// Each ROOT/JOINT line gives a name (the rest of the line after the keyword); each End Site gives
// null. Declaration order is the order of these lines, which is BVHLoader's bone order.
const declared = [];
for (const raw of text.split(/\r\n|\r|\n/)) {
  const line = raw.trim();
  if (line === "MOTION") break;
  let m;
  if ((m = /^(?:ROOT|JOINT)[ \t]+(.*)$/i.exec(line))) declared.push(m[1].trim());
  else if (/^End[ \t]+Site\b/i.test(line)) declared.push(null);
}

// Bones that are not End Sites carry one position and one quaternion track each, in bone order.
// End Sites are told apart by the file's structure, not by three's "ENDSITE" name alone.
if (declared.length !== bones.length) {
  fail(`three lists ${bones.length} bones, the file declares ${declared.length} joints and End Sites` +
       " (BVHLoader reads a single ROOT only)");
}
const posTrack = new Array(bones.length).fill(null);
const rotTrack = new Array(bones.length).fill(null);
let t = 0;
for (let b = 0; b < bones.length; b++) {
  const isEnd = declared[b] === null;
  if (isEnd !== (bones[b].name === "ENDSITE")) {
    fail(`bone ${b} is "${bones[b].name}" in three, but ${isEnd ? "an End Site" : `"${declared[b]}"`} in the file`);
  }
  if (isEnd) continue;
  const p = tracks[t++];
  const q = tracks[t++];
  if (!p || !q || p.name !== bones[b].name + ".position" || q.name !== bones[b].name + ".quaternion") {
    fail(`the clip's tracks do not follow the bones at bone ${b} ("${bones[b].name}")`);
  }
  posTrack[b] = p;
  rotTrack[b] = q;
}
if (t !== tracks.length) fail(`the clip has ${tracks.length} tracks, ${t} expected`);

const names = bones.map((bone, b) => {
  if (declared[b] !== null) {
    const full = declared[b];
    if (full.split(/\s+/)[0] !== bone.name) {
      fail(`three names bone ${b} "${bone.name}", the file "${full}"`);
    }
    if (full !== bone.name && !threeNames) {
      process.stderr.write(`three_bvh_positions: note: three.js names the joint "${full}" "${bone.name}"` +
                           " (first word only); writing the file's name\n");
    }
    return threeNames ? bone.name : full;
  }
  return null; // filled below from the parent
});
for (let b = 0; b < bones.length; b++) {
  if (names[b] !== null) continue;
  const parent = bones[b].parent;
  const pi = bones.indexOf(parent);
  if (pi < 0) fail(`End Site bone ${b} has no parent bone`);
  names[b] = names[pi] + "_end";
}

// --- frame count and time --------------------------------------------------------------------
let frames = -1;
for (const tr of tracks) {
  const n = tr.times.length;
  if (frames < 0) frames = n;
  else if (n !== frames) fail(`tracks have different keyframe counts (${frames} and ${n})`);
}
for (let b = 0; b < bones.length; b++) {
  if (posTrack[b] && (posTrack[b].values.length !== 3 * frames || rotTrack[b].values.length !== 4 * frames)) {
    fail(`track values of "${bones[b].name}" do not hold ${frames} keyframes`);
  }
}
if (frames < 0) frames = 0;
// Frame Time as BVHLoader reads it (third word of the line after Frames:), kept in double: three's
// track times are float32.
const ftMatch = /^[ \t]*Frame[ \t]+Time:?[ \t]*(\S+)/im.exec(text);
const frameTime = ftMatch ? parseFloat(ftMatch[1]) : NaN;
if (!(frameTime > 0)) fail("no positive Frame Time");

// --- output ----------------------------------------------------------------------------------
function csvField(s) {
  return /[",\r\n]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s;
}
const quoted = names.map(csvField);
const roots = bones.filter((bone) => !bones.includes(bone.parent));

const out = process.stdout;
let chunk = "frame,time,joint,x,y,z\n";
async function flush(force) {
  if (chunk.length < 1 << 16 && !force) return;
  const ok = out.write(chunk);
  chunk = "";
  if (!ok) await once(out, "drain");
}
out.on("error", (e) => {
  if (e.code === "EPIPE") process.exit(0);
  throw e;
});

for (let i = 0; i < frames; i++) {
  for (let b = 0; b < bones.length; b++) {
    if (!posTrack[b]) continue; // End Sites keep their OFFSET as position, no rotation
    bones[b].position.fromArray(posTrack[b].values, 3 * i);
    bones[b].quaternion.fromArray(rotTrack[b].values, 4 * i);
  }
  for (const root of roots) root.updateMatrixWorld(true);
  const time = String(i * frameTime);
  for (let b = 0; b < bones.length; b++) {
    const e = bones[b].matrixWorld.elements; // column-major: translation is 12, 13, 14
    chunk += `${i},${time},${quoted[b]},${e[12]},${e[13]},${e[14]}\n`;
  }
  await flush(false);
}
await flush(true);
