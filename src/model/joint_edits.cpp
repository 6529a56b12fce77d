// Joint edits (strip a prefix, rename, keep subtrees, drop joints) as a rebuild of the skeleton from
// edited joint specs: names first, then which joints remain, then each remaining joint's spec with
// the removed joints above it folded in. See posec/model/joint_edits.hpp for the rules.
#include "posec/model/joint_edits.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>

#include "base/suggest.hpp"
#include "model/joint_channels.hpp"
#include "posec/base/error.hpp"

namespace posec {

namespace {

std::string quoted(const std::string& name) { return "\"" + name + "\""; }

// Throws the problems, each once (a joint that cannot be folded is met once per child).
[[noreturn]] void fail(const std::vector<Diagnostic>& problems) {
  std::vector<Diagnostic> unique;
  std::set<std::string, std::less<>> seen;
  for (const Diagnostic& problem : problems) {
    if (seen.insert(problem.message).second) unique.push_back(problem);
  }
  throw InputError(std::move(unique));
}

// Step 1: the names without the prefix.
std::vector<std::string> stripped_names(const Skeleton& skeleton, const std::string& prefix) {
  std::vector<std::string> names;
  names.reserve(skeleton.joints().size());
  for (const Joint& joint : skeleton.joints()) {
    names.push_back(!prefix.empty() && joint.name.starts_with(prefix) ? joint.name.substr(prefix.size())
                                                                      : joint.name);
  }
  if (prefix.empty()) return names;
  std::vector<Diagnostic> problems;
  std::map<std::string, std::size_t, std::less<>> owner;
  for (std::size_t j = 0; j < names.size(); ++j) {
    const std::string& original = skeleton.joints()[j].name;
    if (names[j].empty()) {
      problems.push_back(in_options("stripping the prefix " + quoted(prefix) + " from joint " +
                                    quoted(original) + " leaves an empty name"));
      continue;
    }
    const auto [it, fresh] = owner.emplace(names[j], j);
    if (!fresh) {
      problems.push_back(in_options("stripping the prefix " + quoted(prefix) + " gives joints " +
                                    quoted(skeleton.joints()[it->second].name) + " and " +
                                    quoted(original) + " the same name " + quoted(names[j])));
    }
  }
  if (!problems.empty()) fail(problems);
  return names;
}

// Step 2: all renames at once, so that names may be swapped.
void apply_renames(const JointEdits& edits, std::vector<std::string>& names) {
  std::map<std::string, std::size_t, std::less<>> index;
  for (std::size_t j = 0; j < names.size(); ++j) index.emplace(names[j], j);
  std::vector<Diagnostic> problems;
  std::vector<std::string> renamed = names;
  std::map<std::size_t, std::string> new_name;  // joint → the rename that gave it its name
  for (const auto& [from, to] : edits.renames) {
    const auto it = index.find(from);
    if (it == index.end()) {
      std::string hint = suggestion_suffix(from, names);
      const std::string& prefix = edits.strip_prefix;
      if (!prefix.empty() && from.starts_with(prefix) && index.contains(from.substr(prefix.size()))) {
        hint = " (renames name joints without the prefix " + quoted(prefix) + ": did you mean " +
               quoted(from.substr(prefix.size())) + "?)";
      }
      problems.push_back(in_options("no joint named " + quoted(from) + " to rename" + hint));
      continue;
    }
    if (to.empty()) {
      problems.push_back(in_options("joint " + quoted(from) + " cannot be renamed to an empty name"));
      continue;
    }
    if (const auto [earlier, fresh] = new_name.emplace(it->second, to); !fresh) {
      problems.push_back(in_options("joint " + quoted(from) + " is renamed twice, to " +
                                    quoted(earlier->second) + " and to " + quoted(to)));
      continue;
    }
    renamed[it->second] = to;
  }
  if (!problems.empty()) fail(problems);
  std::map<std::string, std::size_t, std::less<>> owner;
  for (std::size_t j = 0; j < renamed.size(); ++j) {
    const auto [it, fresh] = owner.emplace(renamed[j], j);
    if (fresh) continue;
    const std::size_t other = it->second;
    const bool this_renamed = new_name.contains(j);
    const bool other_renamed = new_name.contains(other);
    std::string message = "renaming ";
    if (this_renamed && other_renamed) {
      message += "joints " + quoted(names[other]) + " and " + quoted(names[j]) + " both to " +
                 quoted(renamed[j]);
    } else {
      const std::size_t moved = this_renamed ? j : other;
      message += "joint " + quoted(names[moved]) + " to " + quoted(renamed[j]) +
                 " clashes with the joint already named so";
    }
    problems.push_back(in_options(message));
  }
  if (!problems.empty()) fail(problems);
  names = std::move(renamed);
}

// A keep or drop name that names no joint: what it may have meant.
std::string unknown_joint(const std::string& name, const std::string& purpose, const JointEdits& edits,
                          const std::vector<std::string>& names) {
  std::string message = "no joint named " + quoted(name) + " to " + purpose;
  for (const auto& [from, to] : edits.renames) {
    if (from == name) return message + " (it is renamed to " + quoted(to) + ")";
  }
  const std::string& prefix = edits.strip_prefix;
  if (!prefix.empty() && name.starts_with(prefix)) {
    const std::string bare = name.substr(prefix.size());
    for (const std::string& candidate : names) {
      if (candidate == bare) {
        return message + " (the prefix " + quoted(prefix) + " is stripped first: did you mean " +
               quoted(bare) + "?)";
      }
    }
  }
  return message + suggestion_suffix(name, names);
}

struct Selection {
  std::vector<bool> remains;
  std::vector<bool> dropped;  // by a drop (else, when not remaining, by keep)
};

// Steps 3 and 4: which joints remain.
Selection select_joints(const Skeleton& skeleton, const JointEdits& edits,
                        const std::vector<std::string>& names) {
  std::map<std::string, std::size_t, std::less<>> index;
  for (std::size_t j = 0; j < names.size(); ++j) index.emplace(names[j], j);
  std::vector<Diagnostic> problems;
  auto mark = [&](const std::vector<std::string>& list, const std::string& purpose, std::vector<bool>& marks) {
    for (const std::string& name : list) {
      const auto it = index.find(name);
      if (it == index.end()) {
        problems.push_back(in_options(unknown_joint(name, purpose, edits, names)));
      } else {
        marks[it->second] = true;
      }
    }
  };
  const std::size_t n = skeleton.joints().size();
  std::vector<bool> kept(n, false);
  Selection selection{std::vector<bool>(n, false), std::vector<bool>(n, false)};
  mark(edits.keep, "keep", kept);
  mark(edits.drop, "drop", selection.dropped);
  if (!problems.empty()) fail(problems);
  // Parents come before their children, so one pass spreads "inside a kept subtree" down.
  std::vector<bool> inside(n, edits.keep.empty());
  std::size_t remaining = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const std::int32_t parent = skeleton.joints()[j].parent;
    if (kept[j] || (parent >= 0 && inside[static_cast<std::size_t>(parent)])) inside[j] = true;
    selection.remains[j] = inside[j] && !selection.dropped[j];
    if (selection.remains[j]) ++remaining;
  }
  if (remaining == 0) {
    fail({in_options(edits.keep.empty() ? "dropping every joint leaves no skeleton"
                                        : "the joints dropped are all the kept subtrees hold, which "
                                          "leaves no skeleton")});
  }
  return selection;
}

// A joint that only translates: no DoFs, and channels (if any) all constant translations.
bool only_translates(const Skeleton& skeleton, const Joint& joint) {
  if (joint.dof_count != 0) return false;
  for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
    if (skeleton.channels()[joint.first_channel + c].op != ChannelOp::Translate) return false;
  }
  return true;
}

glm::dvec3 translation_of(const Skeleton& skeleton, const Joint& joint) {
  glm::dvec3 t = joint.offset;
  for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
    const Channel& ch = skeleton.channels()[joint.first_channel + c];
    t += ch.axis.direction * ch.constant;
  }
  return t;
}

void add_offset_channels(const glm::dvec3& offset, std::vector<ChannelSpec>& channels) {
  for (int axis = 0; axis < 3; ++axis) {
    if (offset[axis] == 0.0) continue;
    ChannelSpec channel;
    channel.op = ChannelOp::Translate;
    channel.axis = Axis::coordinate(axis);
    channel.value = offset[axis];
    channels.push_back(channel);
  }
}

// The spec being folded together for one remaining joint, and the source of each DoF it declares.
struct Fold {
  JointSpec spec;
  std::vector<std::uint32_t> dof_source;
  std::set<std::string, std::less<>> taken;  // DoF names used in this joint
};

// Appends one joint's channels to the fold, its DoFs renamed with `prefix` (kept unique) unless
// the prefix is empty, their rest values and limits carried.
void append_channels(const Skeleton& skeleton, const CustomChannels& custom, const std::string& prefix,
                     Fold& fold) {
  std::size_t next_dof = 0;
  for (ChannelSpec channel : custom.channels) {
    if (!channel.name.empty() && !prefix.empty()) {
      const std::string base = prefix + "_" + channel.name;
      channel.name = base;
      for (int n = 2;; ++n) {
        bool clash = false;
        for (const std::string& name : declared_dof_names(channel)) clash |= fold.taken.contains(name);
        if (!clash) break;
        channel.name = base + "_" + std::to_string(n);
      }
    }
    const std::vector<std::string> names = declared_dof_names(channel);
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::uint32_t source = custom.dofs[next_dof++];
      const Dof& dof = skeleton.dofs()[source];
      fold.taken.insert(names[k]);
      fold.dof_source.push_back(source);
      if (dof.rest != default_rest(channel, k)) fold.spec.rest[names[k]] = dof.rest;
      if (dof.limits) fold.spec.limits[names[k]] = *dof.limits;
    }
    fold.spec.channels.push_back(std::move(channel));
  }
}

std::string removal_phrase(const std::string& name, bool dropped, const std::string& kept_name) {
  return dropped ? "cannot drop joint " + quoted(name)
                 : "cannot remove joint " + quoted(name) + " above the kept joint " + quoted(kept_name);
}

// The spec of remaining joint j with the removed joints `above` it (top first) folded in. Adds a
// problem when a joint involved has no custom form.
Fold fold_joint(const Skeleton& skeleton, std::size_t j, const std::vector<std::uint32_t>& above,
                const std::vector<std::string>& names, const Selection& selection,
                std::vector<Diagnostic>& problems) {
  const Joint& joint = skeleton.joints()[j];
  Fold fold;
  fold.spec = skeleton.spec(j);
  fold.spec.name = names[j];
  fold.dof_source.resize(joint.dof_count);
  std::iota(fold.dof_source.begin(), fold.dof_source.end(), joint.first_dof);
  // Joints that only translate add to the offset, as long as nothing before them moves.
  glm::dvec3 offset{0.0};
  std::size_t first_moving = 0;
  while (first_moving < above.size() && only_translates(skeleton, skeleton.joints()[above[first_moving]])) {
    offset += translation_of(skeleton, skeleton.joints()[above[first_moving]]);
    ++first_moving;
  }
  if (first_moving == above.size()) {
    fold.spec.offset = offset + joint.offset;
    return fold;
  }

  CustomChannels own;
  if (const std::string why = as_custom_channels(skeleton, j, own); !why.empty()) {
    const std::uint32_t removed = above.back();
    problems.push_back(in_options(removal_phrase(names[removed], selection.dropped[removed], names[j]) +
                                  ": its child " + quoted(names[j]) + " cannot take it in, as " + why));
    return fold;
  }
  fold.spec = JointSpec{};
  fold.spec.name = names[j];
  fold.spec.type = JointType::Custom;
  fold.spec.box = skeleton.spec(j).box;
  fold.dof_source.clear();
  for (const std::uint32_t source : own.dofs) fold.taken.insert(skeleton.dofs()[source].name);
  for (std::size_t k = first_moving; k < above.size(); ++k) {
    const std::uint32_t a = above[k];
    const Joint& removed = skeleton.joints()[a];
    CustomChannels channels;
    if (const std::string why = as_custom_channels(skeleton, a, channels); !why.empty()) {
      problems.push_back(in_options(removal_phrase(names[a], selection.dropped[a], names[j]) + ": " + why));
      return fold;
    }
    if (k == first_moving) {
      fold.spec.offset = offset + removed.offset;
    } else {
      add_offset_channels(removed.offset, fold.spec.channels);
    }
    append_channels(skeleton, channels, names[a], fold);
  }
  add_offset_channels(joint.offset, fold.spec.channels);
  append_channels(skeleton, own, "", fold);
  return fold;
}

}  // namespace

bool JointEdits::empty() const {
  return strip_prefix.empty() && renames.empty() && keep.empty() && drop.empty();
}

EditedSkeleton edit_joints(const Skeleton& skeleton, const JointEdits& edits) {
  EditedSkeleton result;
  result.source_dof_count = skeleton.dof_count();
  if (edits.empty()) {
    result.skeleton = skeleton;
    result.dof_source.resize(skeleton.dof_count());
    std::iota(result.dof_source.begin(), result.dof_source.end(), 0u);
    return result;
  }
  std::vector<std::string> names = stripped_names(skeleton, edits.strip_prefix);
  apply_renames(edits, names);
  const Selection selection = select_joints(skeleton, edits, names);

  std::vector<JointSpec> specs;
  std::vector<Diagnostic> problems;
  std::vector<std::uint32_t> above;
  for (std::size_t j = 0; j < skeleton.joints().size(); ++j) {
    if (!selection.remains[j]) continue;
    // The removed joints between this one and its nearest remaining ancestor, nearest first.
    above.clear();
    std::int32_t parent = skeleton.joints()[j].parent;
    while (parent >= 0 && !selection.remains[static_cast<std::size_t>(parent)]) {
      above.push_back(static_cast<std::uint32_t>(parent));
      parent = skeleton.joints()[static_cast<std::size_t>(parent)].parent;
    }
    std::reverse(above.begin(), above.end());
    Fold fold = fold_joint(skeleton, j, above, names, selection, problems);
    fold.spec.parent = parent >= 0 ? names[static_cast<std::size_t>(parent)] : std::string();
    specs.push_back(std::move(fold.spec));
    result.dof_source.insert(result.dof_source.end(), fold.dof_source.begin(), fold.dof_source.end());
  }
  if (!problems.empty()) fail(problems);

  const std::vector<SpecProblem> built =
      build_skeleton({skeleton.name(), skeleton.length_unit(), skeleton.angle_unit(), specs}, result.skeleton);
  if (!built.empty()) {
    for (const SpecProblem& problem : built) {
      problems.push_back(in_options("the edited joint " + quoted(specs[problem.joint].name) +
                                    " is not valid: " + problem.message));
    }
    fail(problems);
  }
  if (result.skeleton.dof_count() != result.dof_source.size()) {
    throw std::logic_error("edit_joints: the edited skeleton has " +
                           std::to_string(result.skeleton.dof_count()) + " DoFs, expected " +
                           std::to_string(result.dof_source.size()));
  }
  return result;
}

void edited_frames(const EditedSkeleton& edited, std::span<const double> original, std::size_t count,
                   FrameValues& out) {
  const std::size_t from = edited.source_dof_count;
  const std::size_t to = edited.dof_source.size();
  if (original.size() < count * from) {
    throw std::invalid_argument("edited_frames: " + std::to_string(count) + " frames of " +
                                std::to_string(from) + " DoFs need " + std::to_string(count * from) +
                                " values, got " + std::to_string(original.size()));
  }
  out.resize(count * to);
  const std::uint32_t* source = edited.dof_source.data();
  for (std::size_t f = 0; f < count; ++f) {
    const double* in = original.data() + f * from;
    double* row = out.data() + f * to;
    for (std::size_t d = 0; d < to; ++d) row[d] = in[source[d]];
  }
}

}  // namespace posec
