// glb_animation_bytes.mjs FILE.glb: the bytes of a GLB's animations alone, as ACL counts a
// compressed clip: the stored bytes (compressed, with EXT_meshopt_compression) of the buffer views
// its samplers read, and the JSON of its animations and of those accessors and views. The mesh,
// skin, nodes and the rest of the document are left out. Prints the number.
import { readFileSync } from "node:fs";

const glb = readFileSync(process.argv[2]);
const jsonLength = glb.readUInt32LE(12);
const doc = JSON.parse(glb.subarray(20, 20 + jsonLength).toString("utf8"));
const accessors = new Set();
for (const animation of doc.animations ?? []) {
  for (const sampler of animation.samplers) accessors.add(sampler.input).add(sampler.output);
}
const views = new Set([...accessors].map((a) => doc.accessors[a].bufferView));
let bytes = JSON.stringify(doc.animations ?? []).length;
for (const a of accessors) bytes += JSON.stringify(doc.accessors[a]).length;
for (const v of views) {
  const view = doc.bufferViews[v];
  bytes += JSON.stringify(view).length + (view.extensions?.EXT_meshopt_compression?.byteLength ?? view.byteLength);
}
console.log(bytes);
