// The glTF reader's accessors: an accessor's elements as doubles, after checking that they lie
// inside their buffer view and it inside its buffer (each fault at the JSON pointer to blame).
#pragma once

#include <string>
#include <vector>

#include "formats/gltf_model.hpp"

namespace posec::gltf_read {

// Accessor `index`'s elements, component by component (normalized integers mapped to [0, 1] or
// [−1, 1]): zeros for an accessor without a buffer view, then glTF's sparse replacements (indices
// increasing, below the count). `what` names its use in messages; `reference` is the pointer of
// the value that names the accessor. Throws InputError, also for a value that is not finite.
[[nodiscard]] std::vector<double> read_accessor(const gltf_input::Model& model, int index, const std::string& path,
                                                const std::string& what, const std::string& reference);

}  // namespace posec::gltf_read
