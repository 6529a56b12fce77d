// The pose targets read each input against every skeleton below (the project's sample and fixture
// skeletons, embedded at configure time), so that the DoF names of every seed resolve somewhere, and
// check the input's structure without a skeleton (check_pose_structure).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_common.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace posec_fuzz {

struct NamedSkeleton {
  std::string name;
  posec::Skeleton skeleton;
};

inline const std::vector<NamedSkeleton>& pose_skeletons() {
  static const std::vector<NamedSkeleton> skeletons = [] {
    static const std::pair<const char*, const char*> embedded[] = {
#include "fuzz_skeletons.inc"
    };
    std::vector<NamedSkeleton> out;
    for (const auto& [name, text] : embedded) {
      try {
        out.push_back({name, posec::read_skeleton_json(text, std::string(name) + ".skeleton.json")});
      } catch (const posec::InputError& error) {
        std::fprintf(stderr, "posec fuzz: the embedded skeleton %s does not read: %s\n", name, error.what());
        std::abort();
      }
    }
    if (out.empty()) {
      std::fprintf(stderr, "posec fuzz: no skeleton embedded\n");
      std::abort();
    }
    return out;
  }();
  return skeletons;
}

template <class Read>
void fuzz_pose(posec::PoseFormat format, std::string_view text, const char* source, Read&& read) {
  WarningCounter counter;
  posec::PoseReadOptions options;
  for (const NamedSkeleton& s : pose_skeletons()) {
    expect_success_or_input_error([&] {
      const posec::Clip clip = read(text, source, s.skeleton, options, counter.warnings());
      check_clip(s.skeleton, clip);
    });
  }
  // Another frame rate source: the override (CSV files without a time column take default_fps).
  options.fps_override = 24.0;
  options.default_fps = 50.0;
  expect_success_or_input_error([&] {
    const posec::Skeleton& skeleton = pose_skeletons().front().skeleton;
    const posec::Clip clip = read(text, source, skeleton, options, counter.warnings());
    check_clip(skeleton, clip);
  });
  expect_success_or_input_error([&] { posec::check_pose_structure(format, text, source); });
}

}  // namespace posec_fuzz
