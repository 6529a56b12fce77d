// Human- and machine-readable descriptions of a skeleton, for `posec info`.
#pragma once

#include <string>

#include "posec/model/skeleton.hpp"

namespace posec {

// A joint's local matrix in words, e.g. "L = T(offset)·Rz(rz)·Ry(ry)·Rx(rx)".
[[nodiscard]] std::string describe_local_product(const Skeleton& skeleton, std::size_t joint);

// The joint tree (indented), the Φ layout and every joint's product, as text.
[[nodiscard]] std::string describe_skeleton_text(const Skeleton& skeleton,
                                                 const std::string& source);
// The same as a JSON document.
[[nodiscard]] std::string describe_skeleton_json(const Skeleton& skeleton,
                                                 const std::string& source);

}  // namespace posec
