// `posec diff`: two inputs evaluated to world matrices and compared joint by joint (matched by name),
// frame by frame, with tolerances on position, rotation and scale.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "posec/compile.hpp"
#include "posec/fk.hpp"

namespace posec {

// World matrices of a clip: frames × joints, frame-major; from any input posec reads.
struct WorldSeries {
  std::vector<std::string> joints;
  std::vector<Affine> world;
  std::size_t frames = 0;
  std::vector<double> times;                // each frame's time in seconds
  bool positions_only = false;              // a `--csv positions` file: no rotations or scales
  std::optional<LengthUnit> length_unit;    // unknown for world CSV files
};

// Reads a world-matrix (or positions) CSV as posec writes it.
[[nodiscard]] WorldSeries read_world_csv(std::string_view text, const std::string& source);

// Any input: a world CSV, or a skeleton (posec JSON with `pose_path`, BVH, glTF) evaluated with FK.
// `unit` labels a world CSV, which carries none; for the formats that say their own unit (posec
// JSON, glTF) it must agree with it. A BVH's unit is options.bvh.units.
[[nodiscard]] WorldSeries load_world_series(const std::string& path, const std::string& pose_path,
                                            const ReadOptions& options,
                                            std::optional<LengthUnit> unit = std::nullopt);

struct DiffOptions {
  std::optional<double> pos_tol;  // in A's length unit; default 1e-6 × A's skeleton height
  double rot_tol = 1e-4;          // degrees
  double scale_tol = 1e-6;        // relative
  std::size_t max_report = 10;
};

struct DiffEntry {
  std::string joint;
  std::size_t frame = 0;
  std::string quantity;  // "position", "rotation", "scale", "missing"
  std::string a;         // the value on each side, as text
  std::string b;
  double difference = 0.0;
  double excess = 0.0;   // difference / tolerance, for ranking
};

struct DiffReport {
  bool same = true;
  std::size_t frames_compared = 0;
  std::size_t joints_compared = 0;
  std::size_t frames_differing = 0;
  std::size_t joints_differing = 0;
  std::vector<std::string> only_in_a;  // joints
  std::vector<std::string> only_in_b;
  std::size_t frames_a = 0;
  std::size_t frames_b = 0;
  double pos_tol = 0.0;
  double max_position = 0.0;
  double max_rotation = 0.0;
  double max_scale = 0.0;
  std::vector<DiffEntry> worst;  // at most max_report, worst first

  [[nodiscard]] std::string summary() const;
  [[nodiscard]] std::string text() const;
  [[nodiscard]] std::string json() const;
};

[[nodiscard]] DiffReport diff_worlds(const WorldSeries& a, const WorldSeries& b, const DiffOptions& options);

}  // namespace posec
