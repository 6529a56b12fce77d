// The shortest round-trip text of a double, as std::to_chars(first, last, value) writes it, for the
// magnitudes that world positions and matrices take, several times faster than the library's
// general algorithm.
#pragma once

namespace posec {

// Writes value at `at` (room for 32 characters) exactly as std::to_chars(at, at + 32, value) would
// and returns the end; or returns nullptr, writing nothing that matters, where value is outside the
// range this handles (zero, below 2^-16 or from 2^53 in magnitude, a power of two, not finite, or a
// tie between two shortest texts), and the caller is to use std::to_chars.
char* put_shortest_double(char* at, double value);

}  // namespace posec
