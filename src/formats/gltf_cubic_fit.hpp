// CUBICSPLINE keys for the glTF writer's keyframe reduction (--optimize --cubic): a segment's
// Hermite curve as players evaluate it, and the tangents that bring it nearest the frames between
// its keys.
//
// glTF's CUBICSPLINE gives each key an in-tangent and an out-tangent of its own, so a segment's two
// tangents (the out-tangent of the key at its start, the in-tangent of the key at its end) are free
// of every other segment's: each is fitted alone, by least squares over the frames it replaces,
// with the key values themselves the sampled ones (the curve passes through every kept frame).
#pragma once

#include <cstddef>
#include <vector>

namespace posec::gltf_write {

// The value at time t of the segment from key p0 (time t0, out-tangent `leaving`) to key p1 (time
// t1, in-tangent `arriving`), `width` components, as three.js's GLTFCubicSplineInterpolant makes it
// (tangents per second, times the segment's length); a rotation is then normalised, as its
// quaternion interpolant does.
void hermite_as_players(const float* p0, const float* leaving, const float* arriving, const float* p1, int width,
                        double t0, double t1, double t, bool rotation, double* out);

// The tangents (per second, as glTF stores them, rounded to float) of the segment between frames a
// and b of `values` (frames × width): the least-squares fit of the frames between them, two or
// more; with fewer, the chord's (a straight line).
void fit_tangents(const float* values, int width, const std::vector<float>& times, std::size_t a, std::size_t b,
                  float* leaving, float* arriving);

}  // namespace posec::gltf_write
