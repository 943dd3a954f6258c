#ifndef crater_tests_tests_h
#define crater_tests_tests_h

// Shared helpers of crater's tests. A test writes its verdicts, one line per
// check, to the file "output" that deal.II's harness compares with
// <name>.output; the measured numbers go to stdout (kept in the test
// directory) so a failing check shows what was measured.

#include <deal.II/base/mpi.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace crater_tests
{
  /** A number for the log: 6 significant digits, scientific when small. */
  inline std::string
  num(const double x)
  {
    std::ostringstream o;
    o << x;
    return o.str();
  }

  inline std::ofstream &
  out()
  {
    static std::ofstream file("output");
    return file;
  }

  inline int &
  failures()
  {
    static int n = 0;
    return n;
  }

  /** Record one check: "PASS what" or "FAIL what" in output. */
  inline void
  check(const std::string &what, const bool ok, const std::string &detail = "")
  {
    out() << (ok ? "PASS " : "FAIL ") << what << std::endl;
    std::cout << (ok ? "PASS " : "FAIL ") << what
              << (detail.empty() ? "" : ": " + detail) << std::endl;
    if (!ok)
      ++failures();
  }

  /**
   * |measured - expected| <= tol * |expected|, with both printed. The
   * ratio measured/expected also goes to output with four significant
   * digits, so a figure that drifts inside its tolerance changes the
   * .output (numdiff compares it to 1e-8) and shows in review.
   */
  inline void
  check_relative(const std::string &what,
                 const double       measured,
                 const double       expected,
                 const double       tol)
  {
    const double      err = std::abs(measured - expected) / std::abs(expected);
    const std::string pct
      = tol >= 1e-4 ? std::to_string(tol * 100).substr(0, 4) : num(tol * 100);
    check(what + " within " + pct + "%",
          err <= tol,
          "measured " + num(measured) + ", expected " + num(expected)
            + ", relative error " + num(err));
    std::ostringstream ratio;
    ratio << std::fixed << std::setprecision(4) << measured / expected;
    out() << "  measured/expected = " << ratio.str() << std::endl;
  }

  /** The numeric columns of a CSV file by name (empty if absent). */
  inline std::map<std::string, std::vector<double>>
  csv_columns(const std::string &file)
  {
    std::ifstream            in(file);
    std::string              line, a;
    std::vector<std::string> names;
    std::getline(in, line);
    std::istringstream h(line);
    while (std::getline(h, a, ','))
      names.push_back(a);
    std::map<std::string, std::vector<double>> columns;
    while (std::getline(in, line))
      {
        std::istringstream r(line);
        for (unsigned int k = 0; k < names.size() && std::getline(r, a, ',');
             ++k)
          columns[names[k]].push_back(std::stod(a));
      }
    return columns;
  }

  /** The columns of DIR/time_series.csv by name (empty if absent). */
  inline std::map<std::string, std::vector<double>>
  time_series(const std::string &dir)
  {
    return csv_columns(dir + "/time_series.csv");
  }

  inline std::string
  prm_file(const std::string &name)
  {
    return std::string(CRATER_SOURCE_DIR) + "/prm/" + name;
  }

  /** Exit code of a test: non-zero if any check failed. */
  inline int
  finish()
  {
    out() << "DONE" << std::endl;
    return failures() == 0 ? 0 : 1;
  }
} // namespace crater_tests

#endif
