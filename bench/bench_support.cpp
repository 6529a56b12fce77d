#include "bench_support.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <vector>

#include "posec/base/error.hpp"
#include "posec/formats/input.hpp"

namespace posec::bench {

namespace {

void append_number(std::string& out, double value) {
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%.4f", value);
  out.append(buffer, static_cast<std::size_t>(n));
}

}  // namespace

std::string make_small_bvh(std::size_t joints, std::size_t frames) {
  if (joints == 0) joints = 1;
  // Chains of up to three joints hang off the root: Hips → C0_0 → C0_1 → C0_2 (End Site), C1_0 …
  std::string text = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0.0 0.0 0.0\n"
                     "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  std::size_t made = 1;
  for (std::size_t chain = 0; made < joints; ++chain) {
    std::size_t depth = 0;
    for (; depth < 3 && made < joints; ++depth, ++made) {
      const std::string indent(depth + 1, '\t');
      text += indent + "JOINT C" + std::to_string(chain) + "_" + std::to_string(depth) + "\n" +
              indent + "{\n" + indent + "\tOFFSET ";
      append_number(text, static_cast<double>(chain) - 1.5);
      text += " ";
      append_number(text, depth == 0 ? 2.0 : 10.0);
      text += " 0.0\n" + indent + "\tCHANNELS 3 Zrotation Xrotation Yrotation\n";
    }
    const std::string tip(depth + 1, '\t');
    text += tip + "End Site\n" + tip + "{\n" + tip + "\tOFFSET 0.0 5.0 0.0\n" + tip + "}\n";
    for (std::size_t d = depth; d > 0; --d) text += std::string(d, '\t') + "}\n";
  }
  text += "}\nMOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.0333333\n";
  const std::size_t channels = 6 + 3 * (joints - 1);
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t c = 0; c < channels; ++c) {
      if (c > 0) text += ' ';
      const double t = static_cast<double>(f) * 0.0333333;
      append_number(text, (c < 3 ? 20.0 : 45.0) * std::sin(t * (1.0 + 0.1 * static_cast<double>(c)) +
                                                           static_cast<double>(c)));
    }
    text += '\n';
  }
  return text;
}

const std::string& small_bvh_text() {
  static const std::string text = make_small_bvh();
  return text;
}

std::string large_bvh_path() {
  const char* path = std::getenv("POSEC_BENCH_BVH");
  return path == nullptr ? std::string() : std::string(path);
}

const std::string* large_bvh_text(std::string* error) {
  struct Loaded {
    std::optional<std::string> text;
    std::string error;
  };
  static const Loaded loaded = [] {
    Loaded result;
    const std::string path = large_bvh_path();
    if (path.empty()) {
      result.error = "POSEC_BENCH_BVH is not set (a large BVH file; bench/make_large_bvh.sh makes one)";
      return result;
    }
    try {
      result.text = read_input(path).text;
    } catch (const std::exception& e) {
      result.error = std::string("POSEC_BENCH_BVH: ") + e.what();
    }
    return result;
  }();
  if (!loaded.text) {
    if (error != nullptr) *error = loaded.error;
    return nullptr;
  }
  return &*loaded.text;
}

BvhDocument parse_bvh(const std::string& text, const std::string& source, unsigned threads) {
  BvhReadOptions options;
  options.threads = threads;
  return read_bvh(text, source, options, Warnings{});
}

const BvhDocument* large_bvh_document(std::string* error) {
  struct Parsed {
    std::optional<BvhDocument> document;
    std::string error;
  };
  static const Parsed parsed = [] {
    Parsed result;
    const std::string* text = large_bvh_text(&result.error);
    if (text == nullptr) return result;
    try {
      result.document = parse_bvh(*text, large_bvh_path());
    } catch (const InputError& e) {
      result.error = e.diagnostics().front().to_string();
    } catch (const std::exception& e) {
      result.error = e.what();
    }
    return result;
  }();
  if (!parsed.document) {
    if (error != nullptr) *error = parsed.error;
    return nullptr;
  }
  return &*parsed.document;
}

namespace {
std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

LoopClock::LoopClock() : start_ns_(now_ns()) {}

double LoopClock::ns_per(const benchmark::State& state, double units) const {
  const double count = static_cast<double>(state.iterations()) * units;
  return count > 0 ? static_cast<double>(now_ns() - start_ns_) / count : 0.0;
}

}  // namespace posec::bench
