// Output options every command that writes a clip shares (compile, convert, ik): the file, its
// format, and each format's own settings, mapped onto WriteOptions.
#pragma once

#include <string>

#include "cli/commands.hpp"
#include "cli/quantity_options.hpp"
#include "posec/formats/clip_writer.hpp"
#include "posec/formats/format_table.hpp"
#include "posec/formats/read_options.hpp"

namespace posec::cli {

struct OutputOptions {
  QuantityOptions quantities;
  std::string mesh = "bones";
  std::string buffers = "external";
  std::string up = "y";
  bool no_split = false;
  long long bind_frame = -1;
  std::string length_unit;
  std::string optimize;  // a length, "1mm", "0.001", …
  std::string shell;
  int rotation_bits = 0;
  std::string compress;
  bool cubic = false;

  // Declares -o, --to and the formats' options on cmd, the plain ones bound to `write`.
  void add(CLI::App* cmd, WriteOptions& write);
  // The rest into `write`, once the command line is parsed; `read` gives the BVH units.
  void apply(const CLI::App& cmd, WriteOptions& write, const ReadOptions& read) const;
};

// Warns of each output option given that the chosen output does not take.
void warn_options_without_effect(const CLI::App& cmd, OutputFormat format, const Warnings& warnings);

// Refuses a GLB to standard output when it is a terminal.
void refuse_binary_on_terminal(const std::string& output_path, OutputFormat format);

}  // namespace posec::cli
