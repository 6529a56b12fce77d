// One frame's Φ as the scalar channel ops read it (channel_ops-inl.h): phi.dof(k) is DoF k.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace posec {

struct FramePhi {
  std::span<const double> phi;
  [[nodiscard]] double dof(std::int32_t k) const { return phi[static_cast<std::size_t>(k)]; }
};

}  // namespace posec
