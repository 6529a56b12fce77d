// Sines and cosines of an array of angles at once, with the SIMD kernels' Sin and Cos (within 3 ulp;
// std::sin and std::cos beyond ±39000 rad and for NaN), the instruction set chosen at run time: for
// per-pose work (Jacobians) whose angles are many but whose frames come one at a time.
#pragma once

#include <cstddef>

namespace posec {

// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n.
void sin_cos_array(const double* x, std::size_t n, double* s, double* c);

}  // namespace posec
