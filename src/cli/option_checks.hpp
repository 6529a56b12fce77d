// Checks for numeric options: every number an option takes is finite and within a range that
// posec's readers also accept, and a value outside it is refused with the range written as a
// person would write it.
#pragma once

#include <string>
#include <utility>

#include <CLI/CLI.hpp>
#include <glm/vec3.hpp>

namespace posec::cli {

// A finite number in [min, max].
[[nodiscard]] CLI::Validator number_in(double min, double max);
// A finite number ≥ 0.
[[nodiscard]] CLI::Validator non_negative_number();
// A whole number in [min, max].
[[nodiscard]] CLI::Validator whole_number_in(long long min, long long max);

// "WxH" (or "COLSxROWS"): two whole numbers from 1 to `most`; throws InputError naming `option`
// otherwise.
[[nodiscard]] std::pair<int, int> parse_size(const std::string& text, const char* option, int most);

// A length above 0 in metres: a number, in metres, or a number and a unit (m, cm, mm, in, ft):
// "0.001", "1mm", "2.5 cm". Throws InputError naming `option` otherwise.
[[nodiscard]] double parse_length_in_metres(const std::string& text, const char* option);

// "x,y,z": three finite numbers; throws InputError naming `option` otherwise.
[[nodiscard]] glm::dvec3 parse_point(const std::string& text, const std::string& option);

}  // namespace posec::cli
