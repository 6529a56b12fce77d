// libFuzzer target: posec::read_pose_json against several skeletons, and check_pose_structure. Then
// two differential checks: the same file streamed from an InputStream (a head of a few bytes, so
// that the reader must refill) reads exactly as the whole text does, and the reader rejects as a
// syntax error, in nlohmann's words, just what nlohmann's own DOM parser rejects.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "fuzz_pose_common.hpp"

namespace {

// What a read gave, for comparison: the values' bits and the frame rate, or the error's text.
std::string outcome(const std::function<posec::Clip()>& read) {
  try {
    const posec::Clip clip = read();
    std::string bits = "frames " + std::to_string(clip.frames) + "\n";
    const double rate[] = {clip.rate.fps(), clip.rate.given_per_second() ? 1.0 : 0.0};
    bits.append(reinterpret_cast<const char*>(rate), sizeof rate);
    bits.append(reinterpret_cast<const char*>(clip.values.data()), clip.values.size() * sizeof(double));
    return bits;
  } catch (const posec::InputError& error) {
    return std::string("error ") + error.what();
  }
}

const std::string& scratch_path() {
  static const std::string path = "/tmp/posec-fuzz-pose-json-" + std::to_string(::getpid()) + ".json";
  return path;
}

void check_streamed(std::string_view text, std::size_t head_size) {
  const posec::Skeleton& skeleton = posec_fuzz::pose_skeletons().front().skeleton;
  const std::string& path = scratch_path();
  if (std::FILE* file = std::fopen(path.c_str(), "wb")) {
    std::fwrite(text.data(), 1, text.size(), file);
    std::fclose(file);
  } else {
    return;
  }
  const std::string whole = outcome([&] { return posec::read_pose_json(text, path, skeleton, {}, {}); });
  const std::string streamed = outcome([&] {
    posec::InputStream input(path);
    std::string head;
    if (head_size > 0) (void)input.read_more(head, head_size);
    const auto stream = posec::open_pose_stream(input, std::move(head), skeleton, {}, {});
    return posec::read_all(*stream, skeleton.dof_count());
  });
  POSEC_FUZZ_CHECK("pose-json-streamed-differs", streamed == whole);
}

void check_syntax_verdict(std::string_view text) {
  std::string dom_error;
  try {
    const nlohmann::json parsed = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    dom_error = e.what();
    dom_error = dom_error.substr(dom_error.find("syntax error"));
  } catch (const nlohmann::json::exception& e) {
    dom_error = "number";  // out of range
  }
  std::string ours;
  try {
    posec::check_pose_structure(posec::PoseFormat::Json, text, "f.json");
  } catch (const posec::InputError& error) {
    ours = error.diagnostics().front().message;
  }
  if (dom_error.empty()) {
    POSEC_FUZZ_CHECK("pose-json-rejects-valid-json", ours.rfind("syntax error", 0) != 0 &&
                                                         ours.find("out of range") == std::string::npos &&
                                                         ours.find("overflow") == std::string::npos);
  } else if (dom_error == "number") {
    POSEC_FUZZ_CHECK("pose-json-number-range",
                     ours.find("out of range") != std::string::npos || ours.find("overflow") != std::string::npos);
  } else {
    POSEC_FUZZ_CHECK("pose-json-syntax-message", ours == dom_error);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)posec_fuzz::pose_skeletons();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = posec_fuzz::as_text(data, size);
  posec_fuzz::fuzz_pose(posec::PoseFormat::Json, text, "fuzz.pose.json",
                        [](auto&&... args) { return posec::read_pose_json(args...); });
  check_syntax_verdict(text);
  // A head size from the input itself, so that the fuzzer moves the break through the text.
  check_streamed(text, size == 0 ? 0 : 1 + data[0] % (size + 1));
  return 0;
}
