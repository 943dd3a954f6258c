// What a user sees at the end of a run: the headline. The paper's reference
// impact (12.8 um, 50 m/s, 90 deg; the quickstart in the axisymmetric model,
// a/3, about a second) ends with at most 8 lines: the case, the crater
// beside the paper's simulation and experiment (0.48 / 4 and 0.41 / 2.9 um),
// the removal mode beside the paper's, the contact, the energy, the files
// and the command for the pictures; no timer table. --verbose prints every
// summary figure instead, and the timer table.

#include <crater/app/driver.h>

#include <algorithm>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

namespace
{
  std::string
  run(const std::string &dir, const bool verbose)
  {
    std::vector<std::string> args = {prm_file("quickstart.prm"),
                                     "--output",
                                     dir,
                                     "--set",
                                     "Run/Geometry=axisymmetric",
                                     "--set",
                                     "Run/Progress interval=0"};
    if (verbose)
      args.push_back("--verbose");
    std::ostringstream out, err;
    crater::run_application(args, out, err);
    const std::string text = out.str();
    return text.substr(std::min(text.find("crater: done"), text.size()));
  }

  bool
  has(const std::string &text, const std::string &word)
  {
    return text.find(word) != std::string::npos;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string                        headline = run("headline", false);
  std::cout << headline;
  const auto lines = std::count(headline.begin(), headline.end(), '\n');
  check("the headline: at most 8 lines from 'crater: done'",
        lines >= 6 && lines <= 8,
        std::to_string(lines) + " lines");
  check("the crater beside the paper's simulation and experiment",
        has(headline, "crater   depth ")
          && has(headline, "simulation 0.48 / 4 um, experiment 0.41 / 2.9 um"));
  check("the removal mode beside the paper's",
        has(headline, "removal ") && has(headline, "paper: brittle"));
  check("contact, energy, status, files and the pictures' command",
        has(headline, "peak force") && has(headline, "elastic Hertz")
          && has(headline, "% of the") && has(headline, "status completed")
          && has(headline, "summary.json")
          && has(headline, "scripts/report headline"));
  check("no timer table, no list of every figure",
        !has(headline, "Total wallclock") && !has(headline, "Results:"));
  const std::string all = run("verbose", true);
  check("--verbose: every figure and the timer table",
        has(all, "Results:") && has(all, "crater_depth_m")
          && has(all, "theory_hertz_contact_time_s")
          && has(all, "Total wallclock"));
  return finish();
}
