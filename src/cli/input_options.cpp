// Input options, declared once for every command that reads skeletons and clips.
#include "cli/input_options.hpp"

namespace posec::cli {

void InputOptions::apply(ReadOptions& read) const {
  read.bvh.position = bvh_position == "add" ? BvhPositionMode::Add : BvhPositionMode::Replace;
  read.bvh.units = *parse_length_unit(bvh_units);
  read.bvh.end_sites = !no_end_sites;
  read.bvh.trust_frame_data = read.bvh.trust_frame_data || trust_frame_data;
  read.gltf.root = root;
  read.gltf.animation = animation;
}

void add_input_options(CLI::App* cmd, InputOptions& o) {
  cmd->add_option("--bvh-position", o.bvh_position,
                  "BVH input: position channels replace OFFSET (Blender, assimp) or add to it (three.js)")
      ->check(CLI::IsMember({"replace", "add"}))
      ->default_str("replace");
  cmd->add_option("--bvh-units", o.bvh_units,
                  "The unit of BVH lengths (BVH has none): BVH input is read in it, BVH output written in it")
      ->check(CLI::IsMember({"cm", "m", "mm", "in", "ft"}))
      ->default_str("cm");
  cmd->add_flag("--no-end-sites", o.no_end_sites, "BVH input: drop End Sites (kept by default as <parent>_end)");
  cmd->add_flag("--trust-frame-data", o.trust_frame_data,
                "BVH input: take the motion lines as they are when Frames: disagrees (a warning)");
  cmd->add_option("--root", o.root, "glTF input: read the node tree under NODE (a name, an index, node<i> or /nodes/<i>) instead of the "
                  "first skin (or, without skins, the default scene's nodes)");
  cmd->add_option("--animation", o.animation, "glTF input: the animation to read, by name or index (default the first)");
}

}  // namespace posec::cli
