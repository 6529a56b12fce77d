// "Did you mean …?" for misspelt names: the closest candidate by edit distance.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace posec {

// The closest candidate when it is close enough to be a plausible typo, else empty.
[[nodiscard]] std::string closest_match(std::string_view word,
                                        const std::vector<std::string>& candidates);
// " (did you mean \"x\"?)" or "".
[[nodiscard]] std::string suggestion_suffix(std::string_view word,
                                            const std::vector<std::string>& candidates);

}  // namespace posec
