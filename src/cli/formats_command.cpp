// `posec formats`: the format table as a user sees it (the shell completion reads --names).
#include <cstdio>

#include "cli/commands.hpp"
#include "posec/formats/format_table.hpp"

namespace posec::cli {

void add_formats_command(CLI::App& app, const GlobalOptions& /*global*/, Runner& run) {
  CLI::App* cmd = app.add_subcommand("formats", "List the formats posec reads and writes");
  auto names = std::make_shared<bool>(false);
  cmd->add_flag("--names", *names, "Only the names --to takes, one a line");
  cmd->footer(R"(Examples:
  posec formats
  posec formats --names

Exit status: 0 success, 2 error.)");
  cmd->callback([names, &run] {
    run = [names] {
      std::string text;
      if (*names) {
        for (const std::string_view name : output_format_names()) text += std::string(name) + "\n";
      } else {
        text = "format   reads as          writes  what\n";
        for (const FormatEntry& entry : format_table()) {
          std::string name(entry.name.empty() ? entry.read_extensions.front() : entry.name);
          // A format with no reader and no check (a picture) is written only.
          const char* reads = entry.open_skeleton ? "skeleton + clip"
                              : entry.open_poses  ? "pose file"
                              : entry.check       ? "diff only"
                                                  : "no";
          std::string line = name;
          line.resize(std::max<std::size_t>(line.size() + 1, 9), ' ');
          line += reads;
          line.resize(std::max<std::size_t>(line.size() + 1, 27), ' ');
          line += entry.make_writer ? "yes" : "no";
          line.resize(std::max<std::size_t>(line.size() + 1, 35), ' ');
          text += line + std::string(entry.what.substr(entry.what.find(' ') + 1)) + "\n";
        }
      }
      std::fwrite(text.data(), 1, text.size(), stdout);
      return std::fflush(stdout) == 0 ? kExitOk : kExitError;
    };
  });
}

}  // namespace posec::cli
