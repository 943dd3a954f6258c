#ifndef crater_scene_driver_h
#define crater_scene_driver_h

#include <crater/base/summary.h>

#include <iosfwd>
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
    bool quiet = false; //< no progress lines and timer table
  };

  /**
   * Run the simulation described by @p prm (already read). Everything is
   * checked before the output directory is created, so bad input leaves no
   * files behind. Returns the summary that was written to summary.json.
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
