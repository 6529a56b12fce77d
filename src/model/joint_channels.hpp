// A joint of a built skeleton written back as custom channels: the channel specs that expand to the
// very channels FK runs for it. Joint edits fold a dropped joint into its children with them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "posec/model/skeleton.hpp"

namespace posec {

struct CustomChannels {
  // Named as the joint's DoFs are (a quaternion by the prefix of its four DoFs).
  std::vector<ChannelSpec> channels;
  // For each DoF the channels declare, in the order a custom joint declares them: the index in
  // skeleton.dofs() of the DoF it stands for.
  std::vector<std::uint32_t> dofs;
};

// The joint's channels as custom channels, into out. Returns why not when they have none (a DoF
// that drives two channels, or drives one with a factor of its own, as a screw's angle does), else
// an empty string. A shear of several terms becomes one-term shears in an order whose product is
// the same matrix, when there is one.
[[nodiscard]] std::string as_custom_channels(const Skeleton& skeleton, std::size_t joint,
                                             CustomChannels& out);

// The DoF names a custom channel declares: none for a constant, four for a quaternion.
[[nodiscard]] std::vector<std::string> declared_dof_names(const ChannelSpec& channel);

// The rest value a custom joint gives the `index`-th DoF of `channel` when the spec says none.
[[nodiscard]] double default_rest(const ChannelSpec& channel, std::size_t index);

}  // namespace posec
