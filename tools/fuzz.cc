// crater-fuzz: the parameter front end (prm text, JSON, --set strings) on
// generated inputs; doc/robustness.md gives the command and the last result.
#include <crater/base/fuzz.h>

#include <iostream>
#include <string>

int
main(int argc, char **argv)
{
  crater::FuzzOptions options;
  options.corpus = std::string(CRATER_SOURCE_DIR) + "/prm";
  for (int i = 1; i + 1 < argc; i += 2)
    {
      const std::string a = argv[i], v = argv[i + 1];
      if (a == "--inputs")
        options.inputs = std::stoul(v);
      else if (a == "--seed")
        options.seed = std::stoul(v);
      else if (a == "--corpus")
        options.corpus = v;
      else if (a == "--work")
        options.work = v;
      else if (a == "--timeout")
        options.timeout = std::stod(v);
      else
        {
          std::cerr << "usage: crater-fuzz [--inputs N] [--seed S] [--corpus "
                       "DIR] [--work DIR] [--timeout SECONDS]\n";
          return 2;
        }
    }
  std::cout << "crater-fuzz: " << options.inputs << " inputs from "
            << options.corpus << ", seed " << options.seed << "\n";
  const auto report = crater::fuzz_parameter_front_end(options, std::cout);
  std::cout << "outcomes:\n";
  for (const auto &[what, n] : report.outcomes)
    std::cout << "  " << what << ": " << n << "\n";
  std::cout << report.findings.size() << " findings in " << report.wall
            << " s (" << report.wall / options.inputs * 1e3
            << " ms per input)\n";
  return report.findings.empty() ? 0 : 1;
}
