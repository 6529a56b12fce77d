// posec's entry point: the command table, and exit statuses that mean something.
#include <algorithm>
#include <cstdio>
#include <exception>

#include "cli/commands.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/model/fk.hpp"
#include "posec/version.hpp"

int main(int argc, char** argv) {
  using namespace posec::cli;
  CLI::App app{"posec: a pose compiler. Reads skeletons and poses, evaluates forward kinematics, "
               "writes world matrices.",
               "posec"};
  app.set_version_flag("--version", std::string("posec ") + posec::kVersion);
  app.require_subcommand(1);
  app.fallthrough();
  GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "Print no warnings (errors are still printed)");
  app.footer(R"(Examples:
  posec compile samples/arm/arm.skeleton.json samples/arm/wave.pose.csv -o arm.csv
  posec compile arm.skeleton.json wave.pose.json -o - --to csv --csv positions
  posec info samples/humanoid/humanoid.skeleton.json
  posec jacobian samples/arm/arm.skeleton.json samples/arm/wave.pose.csv --joint hand -o J.csv
  posec validate samples/*/*.skeleton.json

Exit status: 0 success, 2 error (bad input, bad options, failed write).
Run `posec COMMAND --help` for a command's options. File formats: docs/formats.md.)");

  posec::remove_temporaries_on_interrupt();
  Runner run;
  add_compile_command(app, global, run);
  add_convert_command(app, global, run);
  add_diff_command(app, global, run);
  add_info_command(app, global, run);
  add_jacobian_command(app, global, run);
  add_ik_command(app, global, run);
  add_render_command(app, global, run);
  add_plot_command(app, global, run);
  add_validate_command(app, global, run);
  add_formats_command(app, global, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return kExitOk;
  } catch (const CLI::CallForVersion&) {
    // The FK kernels' instruction set is part of the version: their last bits may differ by it.
    std::printf("posec %s (FK: %s)\n", posec::kVersion, posec::fk_simd_target());
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // Subcommand help is handled by CLI11 through the same exceptions, with the subcommand's text.
    if (e.get_exit_code() == 0) {
      app.exit(e);
      return kExitOk;
    }
    // A first word that is no command: say so, rather than that a command is missing.
    const char* const* word = std::find_if(argv + 1, argv + argc, [](const char* arg) { return arg[0] != '-'; });
    if (app.get_subcommands().empty() && word != argv + argc) {
      print_error(std::string("unknown command \"") + *word + "\"; the commands are compile, convert, diff, info, jacobian, validate and formats");
      std::fputs("Run `posec --help` for usage.\n", stderr);
      return kExitError;
    }
    print_error(e.what());
    // The help of the command whose options were being read, when there was one.
    const std::vector<CLI::App*> chosen = app.get_subcommands();
    const std::string command = chosen.empty() ? "posec" : "posec " + chosen.front()->get_name();
    std::fprintf(stderr, "Run `%s --help` for usage.\n", command.c_str());
    return kExitError;
  }
  try {
    return run ? run() : kExitError;
  } catch (const posec::InputError& e) {
    print_error(e);
    return kExitError;
  } catch (const std::bad_alloc&) {
    print_error("out of memory");
    return kExitError;
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitError;
  }
}
