#include "cli/clip_options.hpp"

#include "posec/formats/input.hpp"
#include "posec/formats/rename_map.hpp"

namespace posec::cli {

void add_clip_edit_options(CLI::App* command, ClipEditOptions& options) {
  command->add_option("--frames", options.frames,
                      "Only frames A to B, B not included (A:B; either may be left out; negative numbers count "
                      "from the end: -100: is the last 100); the frames kept start at time 0")
      ->type_name("A:B");
  command->add_option("--time", options.time,
                      "Only the frames from T0 seconds up to T1, T1 not included (T0:T1; either may be left out)")
      ->type_name("T0:T1")
      ->excludes("--frames");
  command->add_option("--rename", options.renames, "Rename a joint (repeatable): OLD=NEW, OLD as named after --strip-prefix")
      ->type_name("OLD=NEW");
  command->add_option("--rename-map", options.rename_map, "Rename joints from a CSV of two columns, old,new")
      ->type_name("FILE");
  command->add_option("--strip-prefix", options.strip_prefix,
                      "Remove this prefix from every joint name that has it (e.g. mixamorig:)")
      ->type_name("PREFIX");
  command->add_option("--drop", options.drop,
                      "Drop a joint (repeatable): its children attach to its parent with its transform folded in, "
                      "so every other joint keeps its world matrix")
      ->type_name("JOINT");
  command->add_option("--keep", options.keep,
                      "Keep only these joints' subtrees (repeatable), the joints above folded into each subtree's root")
      ->type_name("JOINT");
}

void ClipEditOptions::apply(ClipOptions& clip) const {
  if (!frames.empty()) {
    const std::optional<FrameRange> range = parse_frame_range(frames, false);
    if (!range) {
      throw InputError(in_options("--frames " + frames + ": expected A:B, whole frame numbers (e.g. 10:200, 10:, :-1)"));
    }
    clip.range = *range;
  }
  if (!time.empty()) {
    const std::optional<FrameRange> range = parse_frame_range(time, true);
    if (!range) {
      throw InputError(in_options("--time " + time + ": expected T0:T1, seconds from the clip's start (e.g. 1.5:4, 2:)"));
    }
    clip.range = *range;
  }
  clip.joints.strip_prefix = strip_prefix;
  if (!rename_map.empty()) {
    const TextInput input = read_input(rename_map);
    clip.joints.renames = read_rename_map(input.text, input.display_name);
  }
  for (const std::string& rename : renames) {
    const auto equals = rename.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == rename.size()) {
      throw InputError(in_options("--rename " + rename + ": expected OLD=NEW"));
    }
    clip.joints.renames.emplace_back(rename.substr(0, equals), rename.substr(equals + 1));
  }
  clip.joints.drop = drop;
  clip.joints.keep = keep;
}

}  // namespace posec::cli
