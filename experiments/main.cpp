// smoothsim: the command line of the robotic optical smoothing simulator.
// Errors: every failure is one line on stderr ("smoothsim: error: ...") and a non-zero exit.

#include <cstdio>
#include <exception>
#include <string>

#include <fmt/format.h>

#include "experiments/commands.hpp"
#include "smoothsim/git_revision.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "smoothsim — simulator of robotic optical smoothing with path-error compensation and "
      "surface metrology (reproduces Opt. Express 31(19) 30359, 2023).\n"
      "Units: option names carry their unit (…_mm, …_deg); JSON keys likewise."};
  app.set_version_flag("--version",
                       fmt::format("smoothsim {} (git {})", smoothsim::kVersion,
                                   smoothsim::kGitRevision),
                       "Print the version and the git revision it was built from");
  app.require_subcommand(1);
  app.fallthrough(false);

  // Subcommands are registered here, in pipeline order (see experiments/commands.hpp).
  smoothsim::cli::addFkCommand(app);
  smoothsim::cli::addIkCommand(app);
  smoothsim::cli::addMeasureCommand(app);
  smoothsim::cli::addToolpathCommand(app);
  smoothsim::cli::addSimulateCommand(app);
  smoothsim::cli::addCalibrateCommand(app);
  smoothsim::cli::addEvaluateCommand(app);
  smoothsim::cli::addCheckCommand(app);

  // `experiment <name>`: the paper's experiments (calibration comparison, Experiments I-III).
  auto* experiment = app.add_subcommand(
      "experiment", "Reproduce the paper's experiments (calibration comparison, Experiments I-III)");
  experiment->require_subcommand(1);
  smoothsim::cli::addExperimentCalibrationCommand(*experiment);
  smoothsim::cli::addExperimentRunCommand(*experiment);
  smoothsim::cli::addExperimentFitCommand(*experiment);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "smoothsim: error: %s (see --help)\n", e.what());
    return e.get_exit_code() != 0 ? e.get_exit_code() : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smoothsim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
