// `info`'s reading of an input: the skeleton, the clip's frames counted as they pass, a glTF's facts.
#include "posec/formats/input.hpp"
#include "posec/pipeline/describe.hpp"

namespace posec {

InputDescription describe_input(const CompileOptions& options) {
  OpenedClips run = open_clips(options, std::nullopt);
  InputDescription description;
  description.skeleton = run.skeleton();
  if (!run.inputs.front().rest_pose) {
    FrameSource& clip = *run.clips.front();
    ClipFacts facts;
    facts.name = run.names.front();
    FrameValues values;
    while (const std::size_t count = clip.next(values)) facts.frames += count;
    facts.rate = clip.rate();
    description.facts.clip = facts;
  }
  // A glTF's own listing comes from its JSON, read once more (standard input cannot be).
  if (options.skeleton_path != "-") {
    InputStream input(options.skeleton_path);
    std::string head;
    (void)input.read_more(head, kSniffBytes);
    const FileKind kind = sniff_file(options.skeleton_path, head);
    if (kind == FileKind::Glb || kind == FileKind::GltfJson) {
      input.read_rest(head);
      description.facts.gltf = read_gltf_facts(head, input.display_name());
    }
  }
  return description;
}

}  // namespace posec
