#ifndef crater_base_fuzz_h
#define crater_base_fuzz_h

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace crater
{
  /** What crater-fuzz and the suite's short variant run. */
  struct FuzzOptions
  {
    unsigned long inputs  = 1000; //< generated inputs
    unsigned long seed    = 1;    //< the generator's seed: a run is repeatable
    double        timeout = 20;   //< s per input before it counts as a hang
    std::string   corpus;         //< directory of .prm files to mutate
    std::string   work = "fuzz";  //< scratch directory; findings kept here
  };

  /** How the inputs ended. */
  struct FuzzReport
  {
    std::map<std::string, unsigned long> outcomes; //< "accepted", "refused"...
    std::vector<std::string>             findings; //< inputs that went wrong
    double                               wall = 0; //< s
  };

  /**
   * Mutate the corpus's parameter files (values replaced by edge values,
   * lines deleted, duplicated or swapped, bytes flipped, inserted or cut,
   * subsections opened and closed), as .prm text, as JSON and as --set
   * strings, and give each input to `crater FILE --check` in a forked child
   * with a time limit. Exit 0 (valid) and exit 2 (a clean refusal) are
   * expected; any other exit code, a signal (a crash) or the time limit (a
   * hang) is a finding, kept with its input in @p options.work.
   */
  FuzzReport
  fuzz_parameter_front_end(const FuzzOptions &options, std::ostream &log);
} // namespace crater

#endif
