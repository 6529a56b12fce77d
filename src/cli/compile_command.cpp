// `posec compile SKELETON [POSE…] -o OUT`: evaluate poses with forward kinematics.
#include "cli/pipeline_options.hpp"

namespace posec::cli {

void add_compile_command(CLI::App& app, const GlobalOptions& global, Runner& run) {
  CLI::App* cmd = app.add_subcommand(
      "compile", "Evaluate a skeleton's poses with forward kinematics and write world matrices");
  add_pipeline_options(cmd, std::make_shared<PipelineState>(), global, run, true);
  cmd->footer(R"(Examples:
  posec compile arm.skeleton.json wave.pose.csv -o arm.csv
  posec compile arm.skeleton.json -o rest.csv                  # the rest pose, one frame
  posec compile clip.bvh -o clip.csv                           # a BVH's own motion
  posec compile clip.bvh other.pose.csv -o other.csv           # other poses on a BVH's skeleton
  posec compile clip.bvh -o clip.glb                           # baked glTF animation
  posec compile sk.skeleton.json walk.csv run.csv -o anims.glb # one animation per pose file
  posec compile arm.skeleton.json wave.pose.json -o - --to csv --csv positions
  cat wave.pose.csv | posec compile arm.skeleton.json - -o arm.csv --limits error
  posec compile sk.skeleton.json poses/*.csv --out-dir baked --to glb -j 4   # batch
  posec compile clip.bvh -o clip30.glb --resample 30            # resampled at 30 fps
  posec compile clip.bvh -o slow.csv --fps 60                   # the same frames, said to be 60 fps
  posec compile clip.bvh -o part.csv --frames 100:200 --drop LeftHandThumb1   # a range, a joint less

--fps relabels the input's frames (any input); --resample resamples them (slerp for rotations).
A BVH is written in --bvh-units (cm by default), converted from the source's unit.

Exit status: 0 success, 2 error (nothing is written on error; in a batch, 2 if any input failed).)");
}

void add_convert_command(CLI::App& app, const GlobalOptions& global, Runner& run) {
  CLI::App* cmd = app.add_subcommand(
      "convert", "Convert between formats: BVH, glTF, posec skeleton JSON + pose file, world CSV");
  add_pipeline_options(cmd, std::make_shared<PipelineState>(), global, run, false);
  cmd->footer(R"(Examples:
  posec convert clip.bvh -o clip.skeleton.json --poses clip.pose.csv   # BVH → posec JSON
  posec convert clip.skeleton.json clip.pose.csv -o clip.bvh           # posec JSON → BVH
  posec convert clip.bvh -o clean.bvh --euler-order zxy                # BVH → BVH, rotations re-expressed
  posec convert arm.skeleton.json wave.pose.csv -o arm.bvh             # metres → a BVH in cm (--bvh-units)
  posec convert clip.glb -o clip.bvh --resample 120                    # glTF sampled at 120 fps
  posec convert clip.bvh -o - --to csv --csv positions | head          # BVH → world CSV
  posec convert character.glb -o character.bvh                         # glTF → BVH
  posec convert crane.gltf -o jib.csv --csv positions --root jib       # a glTF without skins: one node's tree
  posec convert mocap/*.bvh --out-dir baked --to glb --depfile          # batch, with depfiles
  posec convert walk.bvh run.bvh -o moves.glb                          # one animation each, one GLB
  posec convert take.bvh -o cut.glb --time 2:6.5 --strip-prefix mixamorig:   # 4.5 s, plain names
  posec convert take.bvh -o small.glb --optimize 1mm                   # fewer keys, joints within 1 mm
  posec convert take.bvh -o tiny.glb --optimize 1mm --quantize-rotations 16 --compress meshopt

--fps relabels the input's frames (any input); --resample resamples them (slerp for rotations).
A BVH is written in --bvh-units (cm by default), converted from the source's unit.

Exit status: 0 success, 2 error (nothing is written on error; in a batch, 2 if any input failed).)");
}

}  // namespace posec::cli
