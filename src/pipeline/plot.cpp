// DoF curves (plot.hpp): the clip read whole with its values as the file gives them, each asked
// DoF clamped as FK takes it and marked where it was.
#include "posec/pipeline/plot.hpp"

#include <algorithm>

#include "base/suggest.hpp"
#include "posec/formats/output_file.hpp"

namespace posec {

void write_plot(const PlotRunOptions& options) {
  check_outputs(options.input);
  const OutputFormat format = resolve_output_format(options.input.write.output_path, options.input.write.output_format);
  if (format != OutputFormat::Png && format != OutputFormat::Svg && format != OutputFormat::Pdf) {
    throw InputError(in_file(options.input.write.output_path, "a plot is a picture: name the file .png, .svg or .pdf"));
  }
  if (options.input.pose_paths.size() > 1) {
    throw InputError(in_options("a plot is of one clip; " + std::to_string(options.input.pose_paths.size()) + " pose files were given"));
  }
  if (options.dofs.empty()) throw InputError(in_options(option_ref("dofs") + ": name at least one DoF to plot"));
  CompileOptions input = options.input;
  input.clip.limits = LimitPolicy::Ignore;  // the plot shows the clamping itself
  OpenedClips run = open_clips(input, std::nullopt);
  const Skeleton skeleton = run.skeleton();
  const Clip clip = read_whole(*run.clips.front());
  std::vector<std::string> names;
  for (const Dof& dof : skeleton.dofs()) names.push_back(dof.full_name);
  std::vector<PlotSeries> series;
  for (const std::string& name : options.dofs) {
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
  const std::string bytes = draw_plot(series, clip.rate.seconds_per_frame(), options.plot, format, options.input.write.output_path);
  OutputFile out(options.input.write.output_path);
  out.write(bytes);
  out.commit();
}

}  // namespace posec
