// Euler angles from rotation matrices, for writers whose formats store angles (BVH).
#pragma once

#include <array>
#include <string_view>

#include "posec/model/fk.hpp"

namespace posec {

// Angles (radians) of R = R_a(θ0) · R_b(θ1) · R_c(θ2), where `order` is the three distinct axis
// letters a, b, c in multiplication order (the BVH CHANNELS order). Only the linear part of m is
// read; it must be a rotation. In gimbal lock θ2 is 0.
[[nodiscard]] std::array<double, 3> euler_from_matrix(const Affine& m, std::string_view order);

// The angle equal to `angle` modulo 2π that is nearest to `previous`, so that curves do not jump.
[[nodiscard]] double nearest_turn(double angle, double previous);

// How far the linear part of m is from a rotation: max |MᵀM − I| entry, plus |det − 1|.
[[nodiscard]] double rotation_defect(const Affine& m);

}  // namespace posec
