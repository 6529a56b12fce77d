// Message printing shared by every command.
#include <cstdio>

#include "cli/commands.hpp"

namespace posec::cli {

namespace {
void print_warning(void* /*context*/, const std::string& message) {
  std::fprintf(stderr, "posec: warning: %s\n", render_options(message, cli_option).c_str());
}
}  // namespace

Warnings stderr_warnings(const GlobalOptions& global) {
  return global.quiet ? Warnings{} : Warnings{&print_warning, nullptr};
}

void print_error(const InputError& error) {
  for (const Diagnostic& d : error.diagnostics()) {
    std::fprintf(stderr, "posec: error: %s\n", d.to_string(cli_option).c_str());
  }
}

void print_error(const std::string& message) {
  std::fprintf(stderr, "posec: error: %s\n", message.c_str());
}

}  // namespace posec::cli
