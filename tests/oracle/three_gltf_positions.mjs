// World positions of every skin joint of a glTF animation, computed by three.js (GLTFLoader and
// AnimationMixer, an implementation no one in this project wrote), for comparison with
// `posec compile … --csv positions` (scaled to metres).
//
// usage: node three_gltf_positions.mjs FILE.glb|FILE.gltf [ANIMATION_INDEX] > positions.csv
//
// The file is parsed by three's GLTFLoader (examples/jsm/loaders/GLTFLoader.js, parse() of an
// ArrayBuffer; a .gltf's external buffers are read from the files beside it, data: URIs decoded).
// An AnimationMixer on the loaded scene plays animation ANIMATION_INDEX (default 0) once, clamped
// at its end. Its frames are the keyframes of its time accessor (the input of the animation's
// first sampler, as three loaded it): for each frame f the mixer is set to that keyframe's time
// (three's float32 value, so that every sampler lands exactly on its keyframe f), the scene's
// world matrices are updated, and the world position (translation of matrixWorld) of every joint
// of every skin (skin.joints order, skins in order, each node once) is written as CSV
//
//   frame,time,joint,x,y,z
//
// with time = f / fps, fps = (count - 1) / (max - min) of the time accessor (a note on stderr when
// the keyframes are not evenly spaced, or when samplers use different time accessors). Joint names
// are the glTF nodes' own names from the file's JSON (three renames nodes: "mixamorig:Hips" becomes
// "mixamorigHips"), mapped through the loader's node associations; quoted as RFC 4180 says where
// needed. A file without a skin has no joints to write: that is an error (exit 3). A file with no
// animation at all (as a writer may make of a clip that never leaves the rest pose) gives its
// rest pose as frame 0, time 0, with a note on stderr.
//
// THREE_SAMPLE_AT=SPF:N samples at N frame times f · SPF from the animation's start instead (a
// reduced animation's keys are not its frames: it is sampled at the source's frame times), the
// time column then f · SPF. THREE_JOINTS=scene writes every node of the default scene, not the
// skins' joints (a file without skins, as posec reads it).
//
// Anything three logs through console.error/console.warn while loading or playing (GLTFLoader
// and PropertyBinding log and go on, e.g. for an animation channel whose node they cannot bind) is
// repeated on stderr as `three.js: …`, and the exit status is then 3, after the positions are
// written; an exception while loading is `three.js GLTFLoader failed: …` and exit 3 at once.
// Exit 2 is bad usage or an unreadable file. Output is streamed (written in chunks, waiting for
// the pipe).

import { readFileSync } from "node:fs";
import { readFile } from "node:fs/promises";
import path from "node:path";
import { pathToFileURL, fileURLToPath } from "node:url";
import { once } from "node:events";

const args = process.argv.slice(2);
function usage(msg) {
  process.stderr.write(`three_gltf_positions: ${msg}\n` +
                       "usage: node three_gltf_positions.mjs FILE.glb|FILE.gltf [ANIMATION_INDEX]\n");
  process.exit(2);
}
if (args.length < 1 || args.length > 2 || args.some((a) => a.startsWith("--"))) usage("bad arguments");
const file = args[0];
const animIndex = args.length > 1 ? Number(args[1]) : 0;
if (!Number.isInteger(animIndex) || animIndex < 0) usage(`bad animation index "${args[1]}"`);

let bytes;
try {
  bytes = readFileSync(file);
} catch (e) {
  process.stderr.write(`three_gltf_positions: cannot read ${file}: ${e.message}\n`);
  process.exit(2);
}
const data = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length);

// --- the file's JSON (for the node names only) -------------------------------------------------
function gltfJson(buf) {
  const dv = new DataView(buf);
  if (buf.byteLength >= 12 && dv.getUint32(0, true) === 0x46546c67) { // "glTF"
    if (buf.byteLength < 20) throw new Error("GLB shorter than its header and first chunk header");
    const len = dv.getUint32(12, true);
    if (dv.getUint32(16, true) !== 0x4e4f534a) throw new Error("first GLB chunk is not JSON");
    return JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 20, len)));
  }
  return JSON.parse(new TextDecoder().decode(new Uint8Array(buf)));
}
let json;
try {
  json = gltfJson(data);
} catch (e) {
  process.stderr.write(`three_gltf_positions: ${file} is not glTF or GLB: ${e.message}\n`);
  process.exit(2);
}

// --- Node shims ------------------------------------------------------------------------------
// FileLoader fetches buffers: give it file: URLs (Node's fetch does data: but not file:).
const realFetch = globalThis.fetch;
globalThis.fetch = async (input, init) => {
  const url = typeof input === "string" ? input : input.url ?? String(input);
  if (url.startsWith("file:")) {
    try {
      const body = await readFile(fileURLToPath(url));
      return new Response(body, { status: 200, headers: { "Content-Length": String(body.length) } });
    } catch (e) {
      return new Response(null, { status: 404, statusText: e.message });
    }
  }
  return realFetch(input, init);
};
// Image loading names the browser's global object.
if (typeof globalThis.self === "undefined") globalThis.self = globalThis;
// FileLoader reports progress with a DOM ProgressEvent, which Node lacks.
if (typeof globalThis.ProgressEvent === "undefined") {
  globalThis.ProgressEvent = class ProgressEvent extends Event {
    constructor(type, init = {}) {
      super(type);
      this.lengthComputable = Boolean(init.lengthComputable);
      this.loaded = init.loaded ?? 0;
      this.total = init.total ?? 0;
    }
  };
}

let THREE, GLTFLoader, MeshoptDecoder;
try {
  THREE = await import("three");
  ({ GLTFLoader } = await import("three/examples/jsm/loaders/GLTFLoader.js"));
  // EXT_meshopt_compression's buffers, decoded by meshoptimizer's own decoder as three ships it.
  ({ MeshoptDecoder } = await import("three/examples/jsm/libs/meshopt_decoder.module.js"));
} catch (e) {
  process.stderr.write(`three_gltf_positions: cannot load three (run npm ci in tests/oracle): ${e.message}\n`);
  process.exit(2);
}

// --- load with three, catching what it logs ----------------------------------------------------
const complaints = [];
console.error = (...a) => complaints.push(a.map(String).join(" "));
console.warn = (...a) => complaints.push(a.map(String).join(" "));
function fail(reason) {
  process.stderr.write(`three.js GLTFLoader failed: ${reason}` +
                       (complaints.length ? ` (after: ${complaints.join("; ")})` : "") + "\n");
  process.exit(3);
}

const base = pathToFileURL(path.dirname(path.resolve(file)) + path.sep).href;
let gltf;
try {
  gltf = await new Promise((resolve, reject) =>
    new GLTFLoader().setMeshoptDecoder(MeshoptDecoder).parse(data, base, resolve, reject));
} catch (e) {
  fail(e && e.message ? `${e.name}: ${e.message}` : String(e));
}
const parser = gltf.parser;
// A file without scenes (glTF allows it) gives three no scene: its root nodes, loaded one by one,
// make one here.
let scene = gltf.scene;
if (!scene) {
  scene = new THREE.Group();
  const nodes = json.nodes ?? [];
  const isChild = new Set(nodes.flatMap((n) => n.children ?? []));
  for (const i of nodes.keys()) {
    if (!isChild.has(i)) scene.add(await parser.getDependency("node", i));
  }
}

// glTF node index -> three object, from the loader's associations.
const nodeObject = new Map();
scene.traverse((obj) => {
  const a = parser.associations.get(obj);
  if (a && a.nodes !== undefined && !nodeObject.has(a.nodes)) nodeObject.set(a.nodes, obj);
});

// Joints: every skin's joints, in order, each node once.
const joints = [];
const seen = new Set();
for (const [s, skin] of (process.env.THREE_JOINTS === "scene" ? [] : json.skins ?? []).entries()) {
  for (const j of skin.joints ?? []) {
    if (seen.has(j)) continue;
    seen.add(j);
    const obj = nodeObject.get(j);
    if (!obj) fail(`skin ${s} joint node ${j} is not in three's scene`);
    const own = json.nodes?.[j]?.name;
    // posec's name for a node without one.
    const name = typeof own === "string" && own !== "" ? own : `node${j}`;
    joints.push({ node: j, obj, name });
  }
}
// THREE_JOINTS=scene: every node of the default scene instead (a file without skins), named as
// posec names them: the node's name, "node<i>" without one, "_2", "_3", … after a name taken
// before in depth-first order (roots by index, children in the order listed).
if (process.env.THREE_JOINTS === "scene") {
  const nodes = json.nodes ?? [];
  const sceneIndex = json.scene ?? 0;
  const inScene = new Set();
  // Without scenes, every node.
  const stack = json.scenes ? [...(json.scenes[sceneIndex]?.nodes ?? [])] : [...nodes.keys()];
  while (stack.length) {
    const n = stack.pop();
    inScene.add(n);
    stack.push(...(nodes[n].children ?? []));
  }
  const isChild = new Set(nodes.flatMap((n) => n.children ?? []));
  const order = [];
  const walk = [...nodes.keys()].filter((i) => !isChild.has(i)).reverse();
  while (walk.length) {
    const n = walk.pop();
    order.push(n);
    walk.push(...[...(nodes[n].children ?? [])].reverse());
  }
  const taken = new Set();
  for (const n of order) {
    if (!inScene.has(n)) continue;
    const obj = nodeObject.get(n);
    if (!obj) fail(`scene node ${n} is not in three's scene`);
    const own = typeof nodes[n].name === "string" && nodes[n].name !== "" ? nodes[n].name : `node${n}`;
    let name = own;
    for (let k = 2; taken.has(name); k++) name = `${own}_${k}`;
    taken.add(name);
    joints.push({ node: n, obj, name });
  }
}
if (joints.length === 0) fail("the file has no skin (no joints to write)");
const names = new Set();
for (const j of joints) {
  if (names.has(j.name)) fail(`two joint nodes are named "${j.name}"`);
  names.add(j.name);
}

// --- the animation and its frames ----------------------------------------------------------------
const animations = json.animations ?? [];
let frameTimes = [0];
let fps = NaN;
let mixer = null;
if (animations.length === 0) {
  process.stderr.write(`three_gltf_positions: ${file} has no animation: writing the rest pose as frame 0\n`);
} else {
  if (animIndex >= animations.length) usage(`animation ${animIndex} asked for, the file has ${animations.length}`);
  const anim = animations[animIndex];
  const clip = gltf.animations[animIndex];
  if (!clip) fail(`three made no clip of animation ${animIndex}`);
  const samplers = anim.samplers ?? [];
  const channels = anim.channels ?? [];
  if (channels.length === 0) fail(`animation ${animIndex} has no channels`);
  const input = samplers[channels[0].sampler]?.input;
  if (input === undefined) fail(`animation ${animIndex}: channel 0 has no sampler input`);
  const inputs = new Set(samplers.map((s) => s.input));
  if (inputs.size > 1) {
    process.stderr.write(`three_gltf_positions: note: animation ${animIndex}'s samplers use ${inputs.size} time accessors;` +
                         ` frames are the keyframes of accessor ${input}\n`);
  }
  let attr;
  try {
    attr = await parser.getDependency("accessor", input);
  } catch (e) {
    fail(`cannot load time accessor ${input}: ${e.message}`);
  }
  frameTimes = Array.from(attr.array.subarray(0, attr.count));
  const n = frameTimes.length;
  if (n === 0) fail(`time accessor ${input} is empty`);
  if (n > 1) {
    fps = (n - 1) / (frameTimes[n - 1] - frameTimes[0]);
    const dt = 1 / fps;
    let worst = 0;
    for (let f = 1; f < n; f++) worst = Math.max(worst, Math.abs(frameTimes[f] - frameTimes[f - 1] - dt));
    if (worst > 1e-3 * dt + 4 * Math.abs(frameTimes[n - 1]) * 2 ** -24) {
      process.stderr.write(`three_gltf_positions: note: keyframes of accessor ${input} are not evenly spaced ` +
                           `(spacing off by up to ${worst} s from 1/fps = ${dt})\n`);
    }
  }
  const sampleAt = process.env.THREE_SAMPLE_AT;
  if (sampleAt) {
    const [spf, count] = sampleAt.split(":").map(Number);
    if (!(spf > 0) || !(Number.isInteger(count) && count > 0)) usage(`bad THREE_SAMPLE_AT "${sampleAt}"`);
    const start = frameTimes[0];
    frameTimes = Array.from({ length: count }, (_, f) => start + f * spf);
    fps = 1 / spf;
  }
  mixer = new THREE.AnimationMixer(scene);
  var action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
}

// --- output ----------------------------------------------------------------------------------
function csvField(s) {
  return /[",\r\n]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s;
}
const quoted = joints.map((j) => csvField(j.name));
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

const t0 = frameTimes[0];
for (let f = 0; f < frameTimes.length; f++) {
  if (mixer) {
    // LoopOnce + clampWhenFinished pauses the action once it reaches the end: undo that, so that
    // every frame is a fresh setTime.
    action.paused = false;
    action.enabled = true;
    mixer.setTime(frameTimes[f]);
  }
  scene.updateMatrixWorld(true);
  const time = String(process.env.THREE_SAMPLE_AT ? frameTimes[f] : Number.isFinite(fps) ? t0 + f / fps : frameTimes[f]);
  for (let k = 0; k < joints.length; k++) {
    const e = joints[k].obj.matrixWorld.elements; // column-major: translation is 12, 13, 14
    chunk += `${f},${time},${quoted[k]},${e[12]},${e[13]},${e[14]}\n`;
  }
  await flush(false);
}
await flush(true);

if (complaints.length) {
  for (const c of complaints) process.stderr.write(`three.js: ${c}\n`);
  process.exitCode = 3;
}
