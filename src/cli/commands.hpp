// The CLI's commands: each declares its options on a CLI11 subcommand and, when chosen, maps them
// onto one library call. Nothing here parses a file or computes a matrix.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

#include "posec/base/error.hpp"

namespace posec::cli {

// Exit statuses, as README and --help state them.
inline constexpr int kExitOk = 0;
inline constexpr int kExitDifferent = 1;
inline constexpr int kExitError = 2;

struct GlobalOptions {
  bool quiet = false;
};

// Warnings to stderr as "posec: warning: …", unless --quiet.
[[nodiscard]] Warnings stderr_warnings(const GlobalOptions& global);
// Prints every diagnostic of an error as "posec: error: …".
void print_error(const InputError& error);
void print_error(const std::string& message);

using Runner = std::function<int()>;

void add_compile_command(CLI::App& app, const GlobalOptions& global, Runner& run);
void add_convert_command(CLI::App& app, const GlobalOptions& global, Runner& run);
void add_diff_command(CLI::App& app, const GlobalOptions& global, Runner& run);
// The CLI's name for a library option a message names ("trust_frame_data" → "--trust-frame-data").
[[nodiscard]] std::string cli_option(std::string_view library_name);

void add_jacobian_command(CLI::App& app, const GlobalOptions& global, Runner& run);
void add_ik_command(CLI::App& app, const GlobalOptions& global, Runner& run);
void add_render_command(CLI::App& app, const GlobalOptions& global, Runner& run);
void add_plot_command(CLI::App& app, const GlobalOptions& global, Runner& run);
void add_info_command(CLI::App& app, const GlobalOptions& global, Runner& run);
void add_formats_command(CLI::App& app, const GlobalOptions& global, Runner& run);
void add_validate_command(CLI::App& app, const GlobalOptions& global, Runner& run);

}  // namespace posec::cli
