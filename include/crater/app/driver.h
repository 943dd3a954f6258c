#ifndef crater_app_driver_h
#define crater_app_driver_h

#include <crater/base/summary.h>

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace crater
{
  /** Declare every entry of every subsection (Run, SPH, Material, scenes). */
  void
  declare_all_parameters(dealii::ParameterHandler &prm);

  /** Options of one run that do not come from the parameter file. */
  struct RunOptions
  {
    bool quiet = false; //< no progress lines, no headline
    /** Every summary figure and the timer table at the end (--verbose),
     * not the headline. */
    bool verbose = false;
    /** Check the input and set the scene up, print the plan, write nothing
     * and return without running (crater FILE --check). */
    bool check_only = false;
    /** The parameter file, never removed from a reused output directory. */
    std::string parameter_file;
    /** Resume from RESTART/checkpoint.h5 and write on into RESTART
     * (crater FILE --restart RESTART); empty: a new run. */
    std::string restart_directory;
    /** Run on this process alone even under mpirun (a test's one-rank
     * reference beside a run on all ranks). */
    bool one_rank = false;
  };

  /**
   * Run the simulation described by @p prm (already read). Everything is
   * checked before the output directory is created, so bad input leaves no
   * files behind. Returns the summary that was written to summary.json
   * ("status": "completed", or "interrupted" after SIGINT/SIGTERM while a
   * StopOnSignal was active in run_application). A guard's stop throws
   * RunFailed after writing.
   */
  Summary
  run_simulation(dealii::ParameterHandler &prm,
                 std::ostream             &log,
                 const RunOptions         &options = RunOptions());

  /**
   * Read @p file with @p overrides ("Subsection/Entry", "value") and run it;
   * the convenience entry point of tests and benchmarks.
   */
  Summary
  run_file(const std::string                                      &file,
           const std::vector<std::pair<std::string, std::string>> &overrides,
           std::ostream                                           &log,
           const RunOptions &options = RunOptions());

  /**
   * The whole command line program: returns the exit code. User errors are
   * printed to @p err as one message, "crater: error: ...".
   */
  int
  run_application(const std::vector<std::string> &arguments,
                  std::ostream                   &out,
                  std::ostream                   &err);
} // namespace crater

#endif
