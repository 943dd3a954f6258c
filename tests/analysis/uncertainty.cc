// scripts/uncertainty's estimator and its reproducibility, on the Ishigami
// function (a = 7, b = 0.1), whose Sobol indices are known in closed form
// (Ishigami & Homma 1990; Saltelli et al. 2008): S1 = 0.3139, S2 = 0.4424,
// S3 = 0 and ST1 = 0.5576, ST2 = 0.4424, ST3 = 0.2437. Saltelli's design of
// N = 4096 points (20,480 evaluations) must hold each closed-form index
// inside the 95% interval it reports, and its mean and standard deviation
// within 1% of a / 2 = 3.5 and 3.7208. The same seed gives the same sample
// and the same indices with one job or two; another seed another sample.
// A polynomial chaos of degree 6 on N = 256 (1,280 points) gives every
// index within 0.02.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

namespace
{
  std::string
  run(const std::string &out,
      const unsigned int seed,
      const unsigned int jobs,
      const std::string &options = "--samples 4096 --chaos-degree 0")
  {
    const std::string source = CRATER_SOURCE_DIR;
    const std::string command
      = "/usr/bin/python3 " + source
        + "/scripts/uncertainty.py --model ishigami" + " --table " + source
        + "/prm/uncertainty/ishigami.csv " + options
        + " --bootstrap 200 --seed " + std::to_string(seed) + " --jobs "
        + std::to_string(jobs) + " --out " + out + " > " + out + ".log 2>&1";
    const int rc = std::system(command.c_str());
    check("the script ran (seed " + std::to_string(seed) + ", "
            + std::to_string(jobs)
            + " job(s)); needs python3-openturns and "
              "python3-scipy: scripts/setup --uncertainty",
          rc == 0);
    return out;
  }

  std::string
  text(const std::string &file)
  {
    std::ifstream      in(file);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
} // namespace

int
main()
{
  const std::string a = run("ishigami_1", 1, 1);
  const std::string b = run("ishigami_1_two_jobs", 1, 2);
  const std::string c = run("ishigami_2", 2, 1);

  const auto   report   = nlohmann::json::parse(text(a + "/uncertainty.json"));
  const auto  &y        = report["outputs"]["y"];
  const double pi       = M_PI;
  const double first[3] = {0.3139, 0.4424, 0.0};
  const double total[3] = {0.5576, 0.4424, 0.2437};
  // Closed-form variance: a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2.
  const double sd = std::sqrt(49.0 / 8 + 0.1 * std::pow(pi, 4) / 5
                              + 0.01 * std::pow(pi, 8) / 18 + 0.5);
  for (unsigned int i = 0; i < 3; ++i)
    {
      const auto       &s    = y["sobol"]["x" + std::to_string(i + 1)];
      const std::string name = "x" + std::to_string(i + 1);
      check(name
              + ": the closed-form first-order index inside the reported "
                "95% interval",
            s["first_interval"][0].get<double>() <= first[i]
              && first[i] <= s["first_interval"][1].get<double>(),
            s["first"].dump() + " in " + s["first_interval"].dump());
      check(name
              + ": the closed-form total index inside the reported 95% "
                "interval",
            s["total_interval"][0].get<double>() <= total[i]
              && total[i] <= s["total_interval"][1].get<double>(),
            s["total"].dump() + " in " + s["total_interval"].dump());
      check(name + ": the first-order interval narrower than 0.1",
            s["first_interval"][1].get<double>()
                - s["first_interval"][0].get<double>()
              < 0.1);
    }
  check("mean within 1% of a / 2 = 3.5",
        std::abs(y["bands"]["mean"].get<double>() / 3.5 - 1) < 0.01);
  check("standard deviation within 1% of the closed form 3.7208",
        std::abs(y["bands"]["sd"].get<double>() / sd - 1) < 0.01);
  check("doubling the sample (N/2 to N) moves no first-order index by more "
        "than its interval's half-width",
        y["convergence"]["within"].get<bool>());
  check("one job and two: the same sample",
        text(a + "/sample.csv") == text(b + "/sample.csv"));
  check("one job and two: the same indices and intervals",
        text(a + "/uncertainty.json") == text(b + "/uncertainty.json"));
  check("another seed: another sample",
        text(a + "/sample.csv") != text(c + "/sample.csv"));
  check("the sample holds N (d + 2) = 20,480 points",
        report["runs"].get<unsigned int>() == 20480);

  // The polynomial chaos (degree 6, fitted to the 1,280 points of N = 256):
  // its indices within 0.02 of the closed form (measured: 0.006 at most),
  // its 5-fold Q2 above 0.95 (measured 0.98).
  const std::string d
    = run("ishigami_chaos",
          1,
          1,
          "--samples 256 --chaos-degree 6 --chaos-bootstrap 0");
  const auto chaos = nlohmann::json::parse(
    text(d + "/uncertainty.json"))["outputs"]["y"]["chaos"];
  check("chaos: 5-fold Q2 above 0.95",
        chaos["q2"].get<double>() > 0.95,
        chaos["q2"].dump());
  for (unsigned int i = 0; i < 3; ++i)
    {
      const auto &e = chaos["indices"]["x" + std::to_string(i + 1)];
      check("chaos: x" + std::to_string(i + 1)
              + " first-order and total indices within 0.02 of the closed form",
            std::abs(e["first"].get<double>() - first[i]) < 0.02
              && std::abs(e["total"].get<double>() - total[i]) < 0.02,
            e["first"].dump() + ", " + e["total"].dump());
    }
  return finish();
}
