// Plots of a clip (plot.hpp): DoF curves from the clip read whole with its values as the file gives
// them, each clamped as FK takes it and marked where it was; or joints' kinematic quantities.
#include "posec/pipeline/plot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/suggest.hpp"
#include "posec/formats/output_file.hpp"

namespace posec {

namespace {

// One curve a DoF, clamped to its limits as FK takes it and marked where it was.
std::vector<PlotSeries> dof_series(const Skeleton& skeleton, const Clip& clip, const std::vector<std::string>& dofs) {
  std::vector<std::string> names;
  for (const Dof& dof : skeleton.dofs()) names.push_back(dof.full_name);
  std::vector<PlotSeries> series;
  for (const std::string& name : dofs) {
    const auto d = skeleton.find_dof(name);
    if (!d) {
      throw InputError(in_options(option_ref("dofs") + " \"" + name + "\": no such DoF in the skeleton" + suggestion_suffix(name, names)));
    }
    const Dof& dof = skeleton.dofs()[*d];
    PlotSeries s;
    s.name = name;
    s.unit = dof.kind == DofKind::Angle ? std::string(to_string(skeleton.angle_unit()))
             : dof.kind == DofKind::Length ? std::string(to_string(skeleton.length_unit()))
                                           : std::string();
    s.limits = dof.limits;
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
      double v = clip.frame(f)[*d];
      bool clamped = false;
      if (dof.limits && (v < dof.limits->min || v > dof.limits->max)) {
        v = std::clamp(v, dof.limits->min, dof.limits->max);
        clamped = true;
      }
      s.values.push_back(v);
      s.clamped.push_back(clamped ? 1 : 0);
    }
    series.push_back(std::move(s));
  }
  return series;
}

// The joints' quantity in the world frame, from FK of every frame and the kinematics stream's
// finite differences; angular rates in the skeleton's angle unit per second.
std::vector<PlotSeries> quantity_series(const Skeleton& skeleton, const Clip& clip, Quantity quantity,
                                        const std::vector<std::string>& joint_names) {
  const bool angular = quantity == Quantity::AngularVelocity || quantity == Quantity::AngularAcceleration;
  if (quantity != Quantity::Speed && quantity != Quantity::Velocity && quantity != Quantity::Acceleration && !angular) {
    throw InputError(in_options(option_ref("quantity") + ": a plot takes speed, velocity, acceleration, "
                                "angular-velocity or angular-acceleration"));
  }
  if (joint_names.empty()) throw InputError(in_options(option_ref("joints") + ": name at least one joint to plot"));
  std::vector<std::string> names;
  std::vector<std::int32_t> parents;
  for (const Joint& joint : skeleton.joints()) names.push_back(joint.name), parents.push_back(joint.parent);
  std::vector<std::uint32_t> joints;
  for (const std::string& name : joint_names) {
    const auto j = skeleton.find_joint(name);
    if (!j) {
      throw InputError(in_options(option_ref("joints") + " \"" + name + "\": no such joint in the skeleton" + suggestion_suffix(name, names)));
    }
    joints.push_back(*j);
  }
  const std::string length = std::string(to_string(skeleton.length_unit()));
  const std::string angle = std::string(to_string(skeleton.angle_unit()));
  const double rate = skeleton.angle_unit() == AngleUnit::Degree ? 180.0 / std::numbers::pi : 1.0;
  const bool second = quantity == Quantity::Acceleration || quantity == Quantity::AngularAcceleration;
  const std::string unit = (angular ? angle : length) + (second ? "/s²" : "/s");
  const char* suffix = quantity == Quantity::Speed ? "" : quantity == Quantity::Velocity ? ".v" : quantity == Quantity::Acceleration ? ".a"
                       : quantity == Quantity::AngularVelocity ? ".ω" : ".α";
  std::vector<PlotSeries> series;
  for (const std::string& name : joint_names) {
    if (quantity == Quantity::Speed) {
      series.push_back({name + " speed", unit, {}, std::nullopt, {}});
      continue;
    }
    for (const char* axis : {"x", "y", "z"}) series.push_back({name + suffix + axis, unit, {}, std::nullopt, {}});
  }
  KinematicsOptions k;
  k.quantities = {{quantity, ""}};
  KinematicsStream stream(names, parents, k);
  std::vector<Affine> world(skeleton.joint_count());
  std::vector<JointKinematics> out;
  std::size_t frame = 0;
  double time = 0.0;
  const auto drain = [&] {
    while (stream.pop(frame, time, out)) {
      for (std::size_t i = 0; i < joints.size(); ++i) {
        const JointKinematics& q = out[joints[i]];
        const std::array<double, 3>& v = quantity == Quantity::Speed || quantity == Quantity::Velocity ? q.velocity
                                         : quantity == Quantity::Acceleration                        ? q.acceleration
                                         : quantity == Quantity::AngularVelocity ? q.angular_velocity
                                                                                 : q.angular_acceleration;
        if (quantity == Quantity::Speed) {
          series[i].values.push_back(std::hypot(v[0], v[1], v[2]));
          continue;
        }
        for (std::size_t c = 0; c < 3; ++c) series[3 * i + c].values.push_back(v[c] * (angular ? rate : 1.0));
      }
    }
  };
  try {
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
      evaluate_pose(skeleton, clip.frame(f), world);
      stream.push(clip.rate.time(f), world);
      drain();
    }
    stream.finish();
    drain();
  } catch (const KinematicsError& e) {
    throw InputError(in_options("frame " + std::to_string(e.frame) + ": " + e.what()));
  }
  return series;
}

}  // namespace

PlotData plot_data(const PlotRunOptions& options) {
  if (options.input.pose_paths.size() > 1) {
    throw InputError(in_options("a plot is of one clip; " + std::to_string(options.input.pose_paths.size()) + " pose files were given"));
  }
  if (options.dofs.empty() == !options.quantity.has_value()) {
    throw InputError(in_options(options.dofs.empty() ? option_ref("dofs") + " or " + option_ref("quantity") + ": name what to plot"
                                                     : option_ref("dofs") + " and " + option_ref("quantity") + ": plot one or the other"));
  }
  if (!options.quantity && !options.joints.empty()) {
    throw InputError(in_options(option_ref("joints") + " names the joints of a " + option_ref("quantity")));
  }
  CompileOptions input = options.input;
  // DoFs: the plot shows the clamping itself. Quantities: of the motion FK gives.
  input.clip.limits = options.quantity ? LimitPolicy::Clamp : LimitPolicy::Ignore;
  OpenedClips run = open_clips(input, std::nullopt);
  const Skeleton skeleton = run.skeleton();
  const Clip clip = read_whole(*run.clips.front());
  return {options.quantity ? quantity_series(skeleton, clip, *options.quantity, options.joints)
                           : dof_series(skeleton, clip, options.dofs),
          clip.rate.seconds_per_frame()};
}

void write_plot(const PlotRunOptions& options) {
  check_outputs(options.input);
  const OutputFormat format = resolve_output_format(options.input.write.output_path, options.input.write.output_format);
  if (format != OutputFormat::Png && format != OutputFormat::Svg && format != OutputFormat::Pdf) {
    throw InputError(in_file(options.input.write.output_path, "a plot is a picture: name the file .png, .svg or .pdf"));
  }
  const PlotData data = plot_data(options);
  const std::string bytes = draw_plot(data.series, data.seconds_per_frame, options.plot, format, options.input.write.output_path);
  OutputFile out(options.input.write.output_path);
  out.write(bytes);
  out.commit();
}

}  // namespace posec
