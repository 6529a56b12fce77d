// Whether two skeletons are the same one: the joints, their order, parents, offsets and channels,
// and the DoFs; for clips from several files written against one skeleton.
#pragma once

#include <optional>
#include <string>

#include "posec/model/skeleton.hpp"

namespace posec {

// The first difference, in words ("joint 3 is \"LeftKnee\" here and \"LeftLeg\" there"); nothing
// when the skeletons are the same. Offsets and constants compare exactly.
[[nodiscard]] std::optional<std::string> first_difference(const Skeleton& a, const Skeleton& b);

}  // namespace posec
