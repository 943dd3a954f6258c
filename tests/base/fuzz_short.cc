// The short fuzz of the parameter front end: 400 inputs generated with seed
// 1 from prm/ (mutated prm text, JSON, --set strings), each checked by
// `crater FILE --check` in a child with a 20 s limit. Every input must end
// as valid (exit 0) or as a clean refusal (exit 2): no crash, no hang, no
// other exit code. The long run (crater-fuzz, 100,000 inputs) is in
// doc/robustness.md.

#include <crater/base/fuzz.h>

#include "../tests.h"

using namespace crater_tests;

int
main()
{
  crater::FuzzOptions options;
  options.inputs    = 400;
  options.seed      = 1;
  options.corpus    = std::string(CRATER_SOURCE_DIR) + "/prm";
  const auto report = crater::fuzz_parameter_front_end(options, std::cout);
  for (const auto &[what, n] : report.outcomes)
    std::cout << what << ": " << n << "\n";
  std::string findings;
  for (const auto &f : report.findings)
    findings += "\n  " + f;
  check("400 fuzzed inputs: each valid or cleanly refused (no crash, hang "
        "or other exit)",
        report.findings.empty(),
        findings);
  check("the inputs reach both outcomes",
        report.outcomes.count("accepted") && report.outcomes.count("refused"));
  return finish();
}
