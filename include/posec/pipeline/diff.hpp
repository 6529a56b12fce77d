// `posec diff`: two inputs evaluated to world matrices and compared joint by joint (matched by name)
// and frame by frame at the same times, with tolerances on position, rotation, scale and time.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "posec/formats/diff_picture.hpp"
#include "posec/formats/world_csv.hpp"
#include "posec/pipeline/compile.hpp"
#include "posec/model/fk.hpp"

namespace posec {

// World matrices of a clip: frames × joints, frame-major; from any input posec reads.
// One side of a diff: a world CSV, or a skeleton (posec JSON with `pose_path`, BVH, glTF) that FK
// evaluates. `unit` labels a world CSV, which carries none, and says a BVH's unit (else
// read.bvh.units); for the formats that say their own unit (posec JSON, glTF) it must agree.
struct DiffInput {
  std::string path;
  std::string pose_path;
  ReadOptions read;
  ClipOptions clip;
  std::optional<LengthUnit> unit;
};

struct DiffOptions {
  std::optional<double> pos_tol;   // in A's length unit; default 1e-6 × A's skeleton height
  double rot_tol = 1e-4;           // degrees
  double scale_tol = 1e-6;         // relative
  std::optional<double> time_tol;  // seconds; default 1e-3 × A's frame time
  bool resample = false;           // evaluate B at A's times whatever B is (not a world CSV)
  std::size_t max_report = 10;
};

struct DiffEntry {
  std::string joint;
  std::size_t frame = 0;
  std::string quantity;     // "position", "rotation" (a unit quaternion x, y, z, w), "scale", "time"
  std::vector<double> a;    // the value on each side
  std::vector<double> b;
  double difference = 0.0;  // length, degrees, relative, seconds
  double excess = 0.0;      // difference / tolerance, for ranking
};

struct DiffReport {
  bool same = true;
  std::size_t frames_compared = 0;
  std::size_t joints_compared = 0;
  std::size_t frames_differing = 0;
  std::size_t joints_differing = 0;
  std::size_t times_differing = 0;     // frames whose times differ
  std::vector<std::string> only_in_a;  // joints
  std::vector<std::string> only_in_b;
  std::size_t frames_a = 0;
  std::size_t frames_b = 0;
  bool rotations_compared = true;      // false when a side has positions only
  // The tolerances used: position (A's unit), rotation (degrees), scale (relative), time (s); with
  // a glTF side a position also passes within 4 float32 steps of its distance from the origin, and
  // a time within one float32 step of it.
  double pos_tol = 0.0;
  double rot_tol = 0.0;
  double scale_tol = 0.0;
  double time_tol = 0.0;
  bool float32 = false;
  double max_position = 0.0;
  double max_rotation = 0.0;
  double max_scale = 0.0;
  double max_time = 0.0;
  std::vector<std::string> notes;  // how the sides were matched (a side evaluated at the other's times)
  std::string ended_early;         // "B ends at … s, A at … s" when the side evaluated so is shorter
  std::vector<DiffEntry> worst;    // at most max_report, worst first
  // For a picture of the difference (write_diff_picture): each compared frame's largest distance
  // between a joint's two positions, and the frame to show — the worst entry's, or the frame of
  // the largest position difference when there is none — with the joints that differ in it.
  std::vector<double> frame_position_difference;
  OverlaidFrame worst_frame;
  double seconds_per_frame = 0.0;  // A's, over the frames compared
  std::string length_unit;         // A's ("m", …), empty when unknown

  [[nodiscard]] std::string summary() const;
  [[nodiscard]] std::string text() const;
  [[nodiscard]] std::string json() const;
};

// Reads both sides and compares them. When their frame times differ and one side is a glTF
// animation (or options.resample), that side is evaluated at the other's times with its own
// interpolation (a glTF's samplers; resample_clip for other inputs), and a note says so.
[[nodiscard]] DiffReport diff_inputs(const DiffInput& a, const DiffInput& b, const DiffOptions& options);

// The time tolerance diff uses: options.time_tol, else a thousandth of A's frame time (B's when A
// has one frame, a millisecond when neither has more).
[[nodiscard]] double time_tolerance(const WorldSeries& a, const WorldSeries& b, const DiffOptions& options);

// What two frame times may differ by: `tolerance`, plus one float32 step of the time when a side
// is a glTF animation (its key times are float32).
[[nodiscard]] double allowed_time_difference(double tolerance, bool float32, double ta, double tb);

// Compares two world series frame by frame.
[[nodiscard]] DiffReport diff_worlds(const WorldSeries& a, const WorldSeries& b, const DiffOptions& options);

// Writes the picture of the report's worst frame and its per-frame position differences to `path`
// (its format from `format`, a format table name, or else the name's extension: png, svg, pdf).
// Throws InputError for another format; nothing is written on error.
void write_diff_picture(const DiffReport& report, const std::string& path, const std::string& format,
                        const DiffPictureOptions& options);
// The picture format write_diff_picture would write, or InputError for one that is not a picture:
// for checking the options before a diff is run.
[[nodiscard]] OutputFormat diff_picture_format(const std::string& path, const std::string& format);

}  // namespace posec
