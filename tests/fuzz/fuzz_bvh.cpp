// libFuzzer target: posec::read_bvh, with the default options and with every option flipped, and
// its motion parsed in pieces on several threads against one.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_common.hpp"
#include "posec/formats/bvh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = posec_fuzz::as_text(data, size);
  posec_fuzz::WarningCounter counter;

  posec::BvhReadOptions defaults;
  posec::BvhReadOptions flipped;
  flipped.position = posec::BvhPositionMode::Add;
  flipped.end_sites = false;
  flipped.units = posec::LengthUnit::Metre;
  flipped.trust_frame_data = true;

  for (const posec::BvhReadOptions* options : {&defaults, &flipped}) {
    posec_fuzz::expect_success_or_input_error([&] {
      const posec::BvhDocument document = posec::read_bvh(text, "fuzz.bvh", *options, counter.warnings());
      posec_fuzz::check_skeleton(document.skeleton);
      posec_fuzz::check_clip(document.skeleton, document.clip);
    });
  }
  // The motion parsed in pieces of a few lines on three threads: the same values and frames, or
  // the same error, as on one.
  posec::BvhReadOptions pieces = defaults;
  pieces.threads = 3;
  pieces.piece_bytes = 64;
  const auto outcome = [&](const posec::BvhReadOptions& options) {
    std::pair<std::string, posec::FrameValues> result;
    try {
      result.second = posec::read_bvh(text, "fuzz.bvh", options, counter.warnings()).clip.values;
    } catch (const posec::InputError& error) {
      for (const posec::Diagnostic& d : error.diagnostics()) result.first += d.to_string() + "\n";
    }
    return result;
  };
  POSEC_FUZZ_CHECK("bvh-parallel-differs", outcome(defaults) == outcome(pieces));
  return 0;
}
