// Linear blend skinning, the SIMD kernel beside the scalar reference in the same run:
//
//   BM_SkinVertices_Small/SIMD, BM_SkinVertices_Small/Scalar   100,000 vertices, 4 influences each
//                                  over a 31-joint skin (random joints and weights summing to 1)
//
// Counter vertices_per_second (Google Benchmark's items_per_second): vertices posed per second, on
// one core.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "posec/model/skin.hpp"

namespace {

struct Mesh {
  std::vector<float> positions;
  std::vector<std::uint32_t> joints;
  std::vector<float> weights;
  std::vector<posec::SkinMatrix> matrices;
};

const Mesh& mesh() {
  static const Mesh made = [] {
    Mesh m;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    const std::size_t vertices = 100000;
    const std::uint32_t skin_joints = 31;
    for (std::size_t v = 0; v < vertices; ++v) {
      m.positions.insert(m.positions.end(), {unit(rng), unit(rng), unit(rng)});
      float total = 0.0f;
      float w[4];
      for (float& x : w) total += x = 0.5f + 0.5f * unit(rng);
      for (int k = 0; k < 4; ++k) {
        m.joints.push_back(static_cast<std::uint32_t>(rng() % skin_joints));
        m.weights.push_back(w[k] / total);
      }
    }
    m.matrices.resize(skin_joints);
    for (posec::SkinMatrix& matrix : m.matrices) {
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 3; ++r) matrix.column[c][r] = unit(rng);
        matrix.column[c][3] = 0.0f;
      }
    }
    return m;
  }();
  return made;
}

void skin_benchmark(benchmark::State& state, bool simd) {
  const Mesh& m = mesh();
  const posec::SkinnedVertices vertices{m.positions, m.joints, m.weights, 4};
  std::vector<float> out(m.positions.size());
  for (auto _ : state) {
    if (simd) {
      posec::skin_vertices(m.matrices, vertices, out);
    } else {
      posec::skin_vertices_scalar(m.matrices, vertices, out);
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(vertices.vertex_count()));
}

void BM_SkinVertices_Small(benchmark::State& state) { skin_benchmark(state, state.range(0) != 0); }
BENCHMARK(BM_SkinVertices_Small)->ArgName("simd")->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace
