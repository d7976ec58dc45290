// smoothsim: the command line of the robotic optical smoothing simulator.
// Errors: every failure is one line on stderr ("smoothsim: error: ...") and a non-zero exit
// code (experiments/cli/cli_util.hpp ExitCode, README "Exit codes").

#include <cstddef>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include <fmt/format.h>

#include "experiments/cli/allocation.hpp"
#include "experiments/cli/cli_util.hpp"
#include "experiments/cli/commands.hpp"
#include "common/allocation_failure.hpp"
#include "common/io/atomic_file.hpp"
#include "common/io/h5.hpp"
#include "common/io/output_dir.hpp"
#include "smoothsim/git_revision.hpp"

namespace {

/// `what` on one line: line breaks (a library message, a multi-line validator) become "; ".
std::string oneLine(std::string what) {
  for (std::size_t i = what.find_first_of("\r\n"); i != std::string::npos;
       i = what.find_first_of("\r\n", i)) {
    const std::size_t end = what.find_first_not_of("\r\n", i);
    what.replace(i, (end == std::string::npos ? what.size() : end) - i,
                 end == std::string::npos ? "" : "; ");
  }
  return what;
}

}  // namespace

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
  app.footer(
      "Exit codes: 0 success; 1 input rejected or I/O failed (missing/malformed file, NaN, "
      "out-of-range value, unknown key); 2 command-line usage (unknown/missing option, bad "
      "option value, existing output without --force); 3 negative outcome (ik without a "
      "solution, check beyond tolerance); 130/143 interrupted. Errors are one line on stderr.");

  // Subcommands are registered here, in pipeline order (see experiments/cli/commands.hpp).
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
  smoothsim::cli::addSweepCommand(app);

  // Ctrl-C / SIGTERM: remove the temporaries of the files being written, then die by the
  // signal; finished outputs are complete files, unfinished ones never appear (io::AtomicFile).
  smoothsim::io::installInterruptCleanup();
  // HDF5 errors are our one exception line (common/io/h5.hpp), never the library's stack dump.
  smoothsim::io::h5::silenceLibraryErrors();

  // Exit codes: README "Exit codes", smoothsim::cli::ExitCode. One line on stderr for every error.
  namespace cli = smoothsim::cli;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "smoothsim: error: %s (see --help)\n", oneLine(e.what()).c_str());
    return cli::kExitUsage;
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "smoothsim: error: %s\n", oneLine(e.what()).c_str());
    return cli::kExitUsage;
  } catch (const smoothsim::io::OutputDirBusy& e) {
    std::fprintf(stderr, "smoothsim: error: %s\n", oneLine(e.what()).c_str());
    return cli::kExitUsage;
  } catch (const cli::OutcomeFailure& e) {
    std::fprintf(stderr, "smoothsim: %s\n", oneLine(e.what()).c_str());
    return cli::kExitFailed;
  } catch (const std::bad_alloc& e) {
    const auto* sized = dynamic_cast<const smoothsim::common::AllocationFailure*>(&e);
    const std::size_t bytes = sized ? sized->bytes() : smoothsim::cli::failedAllocationBytes();
    if (bytes == 0) {
      std::fprintf(stderr, "smoothsim: error: out of memory\n");
    } else {
      std::fprintf(stderr, "smoothsim: error: out of memory (an allocation of %zu bytes failed)\n",
                   bytes);
    }
    return cli::kExitError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smoothsim: error: %s\n", oneLine(e.what()).c_str());
    return cli::kExitError;
  } catch (...) {
    std::fprintf(stderr, "smoothsim: error: unknown exception\n");
    return cli::kExitError;
  }
  return cli::kExitOk;
}
