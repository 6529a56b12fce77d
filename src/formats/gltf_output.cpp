// The glTF writer as a clip writer: one animation a clip. A skeleton whose joints are all T·R·S by
// construction streams its clips; otherwise (helper nodes are decided from every frame), and for a
// bind pose taken from a frame, the clips come whole.
#include <set>

#include "posec/formats/format_table.hpp"
#include "posec/formats/gltf.hpp"

namespace posec {

namespace {

// Animations named after their files' stems: two files of one stem (walk.csv in two folders) would
// give two animations of one name, which no player can tell apart, so the later ones get _2, _3, …
void make_names_unique(std::vector<GltfClip>& clips, const Warnings& warnings) {
  std::set<std::string> taken;
  for (const GltfClip& clip : clips) taken.insert(clip.name);
  std::set<std::string> seen;
  for (GltfClip& clip : clips) {
    if (seen.insert(clip.name).second) continue;
    std::string name;
    for (int n = 2; taken.contains(name = clip.name + "_" + std::to_string(n)); ++n) {
    }
    warnings("two clips are named \"" + clip.name + "\"; this one is written as \"" + name + "\"");
    clip.name = name;
    taken.insert(name);
    seen.insert(name);
  }
}

class GltfOutput final : public ClipWriter {
 public:
  explicit GltfOutput(const WriteOptions& options) : options_(options) {
    binary_ = resolve_output_format(options.output_path, options.output_format) == OutputFormat::Glb;
    if (options.output_path == "-" && !binary_ && options.gltf.buffers == GltfBuffers::External) {
      throw InputError(in_file("<stdout>", "a .gltf on standard output needs " + option_ref("embedded_buffers")));
    }
    if (!options.poses_path.empty()) {
      throw InputError(in_file(options.poses_path, option_ref("poses_path") + " goes with a skeleton JSON output"));
    }
  }

  [[nodiscard]] bool needs_whole_clips(const Skeleton& skeleton) const override {
    return options_.gltf.bind_frame.has_value() || !gltf_streamable(skeleton);
  }
  [[nodiscard]] std::size_t max_clips() const override { return SIZE_MAX; }
  void set_threads(unsigned threads) override { threads_ = threads; }

  void write(const Skeleton& skeleton, std::span<const WriterClip> clips) override {
    std::vector<GltfClip> animations;
    for (const WriterClip& clip : clips) animations.push_back({clip.whole, clip.name, clip.whole ? nullptr : clip.frames});
    make_names_unique(animations, options_.warnings);
    if (!options_.clip_name.empty()) {
      if (animations.size() != 1) {
        throw InputError(in_file(options_.output_path,
                                 option_ref("clip_name") + " names one clip; got " + std::to_string(animations.size())));
      }
      animations.front().name = options_.clip_name;
    }
    GltfWriteOptions gltf = options_.gltf;
    gltf.binary = binary_;
    gltf.threads = threads_;
    gltf.progress = options_.progress;
    write_gltf(options_.output_path, skeleton, animations, gltf);
  }

 private:
  const WriteOptions& options_;
  bool binary_ = true;
  unsigned threads_ = 0;
};

}  // namespace

std::unique_ptr<ClipWriter> make_gltf_writer(const WriteOptions& options) { return std::make_unique<GltfOutput>(options); }

}  // namespace posec
