// The glTF reader's animation channels (gltf_animation_channels.hpp).
#include "formats/gltf_animation_channels.hpp"

#include <algorithm>
#include <cmath>

#include "formats/gltf_accessor.hpp"
#include "formats/gltf_read_fault.hpp"
#include "formats/shown_text.hpp"
#include "model/trs.hpp"
#include "posec/base/number_format.hpp"

namespace posec::gltf_read {

namespace {

// The animation a name or index picks. A name two animations share is refused, as is one no
// animation has; both messages list what the file holds.
const gltf_input::Animation* find_animation(const gltf_input::Model& model, const std::string& wanted, const std::string& path) {
  std::string listing;
  std::vector<std::size_t> named;
  for (std::size_t i = 0; i < model.animations.size(); ++i) {
    if (model.animations[i].name == wanted) named.push_back(i);
    listing += (i > 0 ? ", " : "") + std::to_string(i) + " \"" + model.animations[i].name + "\"";
  }
  const std::string holds = "; the file has " + std::to_string(model.animations.size()) + ": " + listing;
  if (named.size() > 1) {
    fail(path, std::to_string(named.size()) + " animations are named \"" + wanted + "\"" + holds +
                   "; choose one by its index");
  }
  if (named.size() == 1) return &model.animations[named.front()];
  if (!wanted.empty() && std::all_of(wanted.begin(), wanted.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
      wanted.size() < 10) {
    const std::size_t index = std::stoul(wanted);
    if (index < model.animations.size()) return &model.animations[index];
  }
  fail(path, "no animation \"" + wanted + "\"" + holds);
}

// glTF's accessor formats for animation samplers: float times, and float values of the target's
// width (rotations may also be normalized integers).
void check_formats(const gltf_input::Model& model, const gltf_input::AnimationSampler& s, const Sampler& sampler,
                   const std::string& sampler_at, const std::string& target_path, const std::string& path) {
  const auto& input = model.accessors[static_cast<std::size_t>(s.input)];
  if (input.components != 1 || input.component_type != gltf_input::kFloat || input.normalized) {
    fail_at(path, sampler_at + "/input", "accessor " + std::to_string(s.input) + ": animation times must be float SCALARs");
  }
  const auto& output = model.accessors[static_cast<std::size_t>(s.output)];
  const int type = output.component_type;
  const bool normalized_rotation = sampler.rotation && output.normalized &&
                                   (type == gltf_input::kByte || type == gltf_input::kUnsignedByte ||
                                    type == gltf_input::kShort || type == gltf_input::kUnsignedShort);
  if (output.components != sampler.width || !((type == gltf_input::kFloat && !output.normalized) || normalized_rotation)) {
    fail_at(path, sampler_at + "/output",
            "accessor " + std::to_string(s.output) + ": " + target_path + " keys must be float " +
                (sampler.rotation ? "VEC4s (or normalized byte or short VEC4s)" : "VEC3s"));
  }
}

// Float rotation keys of unit length (the validator's tolerance), which players would otherwise
// each normalise their own way.
void check_unit_rotations(const gltf_input::Model& model, const gltf_input::AnimationSampler& s, const Sampler& sampler,
                          const std::string& sampler_at, const std::string& path) {
  if (!sampler.rotation || model.accessors[static_cast<std::size_t>(s.output)].component_type != gltf_input::kFloat) return;
  const bool cubic = sampler.interpolation == "CUBICSPLINE";
  for (std::size_t k = 0; k < sampler.times.size(); ++k) {
    const double* q = sampler.values.data() + 4 * (cubic ? 3 * k + 1 : k);
    const double length = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(length - 1.0) > gltf_input::kUnitQuaternionSlack) {
      fail_at(path, sampler_at + "/output", "accessor " + std::to_string(s.output) + ": rotation key " + std::to_string(k) +
                                                " has length " + format_number(length) + ", not 1");
    }
  }
}

// A channel's sampler, its keyframes read and checked.
Sampler read_sampler(const gltf_input::Model& model, const gltf_input::Animation& animation,
                     const gltf_input::AnimationChannel& channel, const std::string& animation_at,
                     const std::string& channel_at, const std::string& path, const Warnings& warnings) {
  const auto& s = animation.samplers[static_cast<std::size_t>(channel.sampler)];
  const std::string sampler_at = animation_at + "/samplers/" + std::to_string(channel.sampler);
  if (!s.interpolation.empty() && s.interpolation != "LINEAR" && s.interpolation != "STEP" &&
      s.interpolation != "CUBICSPLINE") {
    fail_at(path, sampler_at + "/interpolation",
            "unknown interpolation \"" + shown(s.interpolation) + "\"; glTF has LINEAR, STEP and CUBICSPLINE");
  }
  Sampler sampler;
  sampler.pointer = sampler_at;
  sampler.channel_pointer = channel_at;
  sampler.rotation = channel.target_path == "rotation";
  sampler.width = sampler.rotation ? 4 : 3;
  sampler.interpolation = s.interpolation.empty() ? "LINEAR" : s.interpolation;
  sampler.times = read_accessor(model, s.input, path, "animation input", sampler_at + "/input");
  sampler.values = read_accessor(model, s.output, path, "animation output", sampler_at + "/output");
  check_formats(model, s, sampler, sampler_at, channel.target_path, path);
  const std::size_t per_key = static_cast<std::size_t>(sampler.width) * (sampler.interpolation == "CUBICSPLINE" ? 3 : 1);
  if (sampler.times.empty() || sampler.values.size() != sampler.times.size() * per_key) {
    fail_at(path, sampler_at + "/output",
            "an animation sampler's input and output disagree in length: " + std::to_string(sampler.times.size()) +
                " keyframes of " + channel.target_path + (sampler.interpolation == "CUBICSPLINE" ? " (CUBICSPLINE)" : "") +
                " need " + std::to_string(sampler.times.size() * per_key) + " numbers, accessor " +
                std::to_string(s.output) + " has " + std::to_string(sampler.values.size()));
  }
  check_unit_rotations(model, s, sampler, sampler_at, path);
  // glTF asks for increasing times from 0 on. An accessor without a buffer view (zeros) cannot give
  // them, and glTF's validator passes it: its repeated times are read as players such as three.js
  // read them, as a jump at that instant, with a warning.
  const auto& input = model.accessors[static_cast<std::size_t>(s.input)];
  const bool zeros = input.buffer_view < 0 && !input.sparse;
  if (sampler.times.front() < 0) {
    fail_at(path, sampler_at + "/input", "animation times must not be negative: keyframe 0 of accessor " +
                                             std::to_string(s.input) + " is at " + format_number(sampler.times.front()) + " s");
  }
  for (std::size_t t = 1; t < sampler.times.size(); ++t) {
    if (!(sampler.times[t] > sampler.times[t - 1]) && !(zeros && sampler.times[t] == sampler.times[t - 1])) {
      fail_at(path, sampler_at + "/input",
              "animation times must increase: keyframe " + std::to_string(t) + " of accessor " + std::to_string(s.input) +
                  " is at " + format_number(sampler.times[t]) + " s, keyframe " + std::to_string(t - 1) + " at " +
                  format_number(sampler.times[t - 1]) + " s");
    }
  }
  if (zeros && sampler.times.size() > 1) {
    warnings(path + ": " + sampler_at + "/input: accessor " + std::to_string(s.input) +
             " has no buffer view, so its keyframes are all at 0 s (glTF asks for increasing times); read as a jump "
             "at that time");
  }
  return sampler;
}

}  // namespace

void Sampler::sample(double t, double* out) const {
  const std::size_t keys = times.size();
  const bool cubic = interpolation == "CUBICSPLINE";
  auto value = [&](std::size_t k) { return values.data() + (cubic ? (3 * k + 1) : k) * static_cast<std::size_t>(width); };
  if (keys == 1 || t <= times.front()) {
    std::copy_n(value(0), width, out);
    return;
  }
  if (t >= times.back()) {
    std::copy_n(value(keys - 1), width, out);
    return;
  }
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const double dt = times[k + 1] - times[k];
  const double s = dt > 0 ? (t - times[k]) / dt : 0.0;
  const double* a = value(k);
  const double* b = value(k + 1);
  if (interpolation == "STEP") {
    std::copy_n(a, width, out);
  } else if (cubic) {
    const double* out_tangent = values.data() + (3 * k + 2) * static_cast<std::size_t>(width);
    const double* in_tangent = values.data() + (3 * (k + 1)) * static_cast<std::size_t>(width);
    const double s2 = s * s;
    const double s3 = s2 * s;
    for (int i = 0; i < width; ++i) {
      out[i] = (2 * s3 - 3 * s2 + 1) * a[i] + (s3 - 2 * s2 + s) * dt * out_tangent[i] + (-2 * s3 + 3 * s2) * b[i] +
               (s3 - s2) * dt * in_tangent[i];
    }
  } else if (rotation) {
    const Quat q = slerp({a[0], a[1], a[2], a[3]}, {b[0], b[1], b[2], b[3]}, s);
    std::copy(q.begin(), q.end(), out);
  } else {
    for (int i = 0; i < width; ++i) out[i] = a[i] + s * (b[i] - a[i]);
  }
  if (rotation && interpolation != "LINEAR") {  // slerp's result is unit already
    const double n = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
    if (n > 0) {
      for (int i = 0; i < 4; ++i) out[i] /= n;
    }
  }
}

const gltf_input::Animation* choose_animation(const gltf_input::Model& model, const std::string& wanted,
                                              const std::string& path) {
  if (model.animations.empty()) {
    if (!wanted.empty()) fail(path, "the file has no animations");
    return nullptr;
  }
  return wanted.empty() ? &model.animations.front() : find_animation(model, wanted, path);
}

AnimationChannels read_channels(const gltf_input::Model& model, const gltf_input::Animation* animation,
                                const std::vector<bool>& read_node, const std::string& path, const Warnings& warnings) {
  AnimationChannels out;
  if (animation == nullptr) return out;
  const auto a = static_cast<std::size_t>(animation - model.animations.data());
  out.pointer = item("animations", a);
  for (const gltf_input::AnimationChannel& channel : animation->channels) {
    // Named by its JSON index: the model leaves out the channels without a target node.
    const std::string channel_at = out.pointer + "/channels/" + std::to_string(channel.json_index);
    if (channel.target_path != "translation" && channel.target_path != "rotation" && channel.target_path != "scale") {
      continue;  // morph weights move no joint
    }
    if (channel.sampler < 0 || static_cast<std::size_t>(channel.sampler) >= animation->samplers.size()) {
      fail_at(path, channel_at + "/sampler", "an animation channel names a missing sampler " + std::to_string(channel.sampler));
    }
    if (channel.target_node < 0 || static_cast<std::size_t>(channel.target_node) >= model.nodes.size()) {
      fail_at(path, channel_at + "/target/node",
              "an animation channel targets node " + std::to_string(channel.target_node) + ", which does not exist");
    }
    if (!read_node[static_cast<std::size_t>(channel.target_node)]) continue;  // moves no joint
    if (const auto it = out.samplers.find({channel.target_node, channel.target_path}); it != out.samplers.end()) {
      fail_at(path, channel_at + "/target", "node " + std::to_string(channel.target_node) + "'s " + channel.target_path +
                                                " is animated twice in one animation: also by " + it->second.channel_pointer);
    }
    out.samplers[{channel.target_node, channel.target_path}] =
        read_sampler(model, *animation, channel, out.pointer, channel_at, path, warnings);
  }
  return out;
}

}  // namespace posec::gltf_read
