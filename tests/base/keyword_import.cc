// crater --import-keyword FILE.k: the paper's Table 1 written as an LS-DYNA
// *MAT_JOHNSON_HOLMQUIST_CERAMICS card in SI (fixed format, *CONTROL_UNITS)
// and in g-cm-us (free format, --units) gives the Material subsection of
// crater's paper glass: every JH-2 constant equal to its default (Table 1)
// to 1e-12, the density 2530 kg/m^3, the two imports identical, and a file
// that runs (--check). Refused, exit 2, naming the field: FS > 0 (erosion),
// SFMAX blank, a field that is not a number, a file without units, two cards
// without --mid.

#include <crater/app/driver.h>
#include <crater/base/input.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

namespace
{
  struct Result
  {
    int         code;
    std::string out, err;
  };

  Result
  import(const std::vector<std::string> &args)
  {
    std::ostringstream out, err;
    const int          code = crater::run_application(args, out, err);
    std::cout << "exit " << code << " " << err.str();
    return {code, out.str(), err.str()};
  }

  /** The text without its comment lines. */
  std::string
  body(const std::string &text)
  {
    std::istringstream in(text);
    std::string        kept;
    for (std::string line; std::getline(in, line);)
      if (line.rfind('#', 0) != 0)
        kept += line + "\n";
    return kept;
  }

  bool
  has(const std::string &text, const std::string &word)
  {
    return text.find(word) != std::string::npos;
  }

  const std::string table1_card
    = "*MAT_JOHNSON_HOLMQUIST_CERAMICS\n"
      "         1      2530   3.04E10      0.93     0.088     0.003      0.35  "
      "    0.77\n"
      "       1.0    1.50E8       0.5   5.95E09   2.92E09       1.0\n"
      "     0.053      0.85   4.54E10 -1.38E11   2.90E11      -1.0\n";
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const Result                             si = import(
    {"--import-keyword", prm_file("verification/keyword/table1_si.k")});
  const Result cgs = import({"--import-keyword",
                             prm_file("verification/keyword/table1_g-cm-us.k"),
                             "--units",
                             "g-cm-us"});
  std::cout << si.out << cgs.out;
  check("both cards import (exit 0)", si.code == 0 && cgs.code == 0);
  check("SI and g-cm-us give the same Material subsection",
        !body(si.out).empty() && body(si.out) == body(cgs.out));

  // Read back as a parameter file: every constant against crater's paper
  // glass, the defaults (Table 1).
  std::ofstream("imported.prm") << "subsection Run\n  set Output directory = "
                                   "imported\nend\n"
                                << si.out;
  dealii::ParameterHandler read, defaults;
  crater::declare_all_parameters(read);
  crater::declare_all_parameters(defaults);
  crater::read_parameters(read, "imported.prm", {});
  read.enter_subsection("Material");
  defaults.enter_subsection("Material");
  check("Model JH-2, density 2530 kg/m^3, Tensile failure = model (FS < 0)",
        read.get("Model") == "JH-2" && read.get_double("Density") == 2530
          && read.get("Tensile failure") == "model");
  read.enter_subsection("JH-2");
  defaults.enter_subsection("JH-2");
  unsigned int equal = 0, n = 0;
  for (const std::string name : {"G",
                                 "A",
                                 "B",
                                 "C",
                                 "M",
                                 "N",
                                 "EPS0",
                                 "T",
                                 "SFMAX",
                                 "HEL",
                                 "PHEL",
                                 "BETA",
                                 "D1",
                                 "D2",
                                 "K1",
                                 "K2",
                                 "K3"})
    {
      const double a = read.get_double(name), b = defaults.get_double(name);
      const bool   same = std::abs(a - b) <= 1e-12 * std::abs(b);
      equal += same;
      ++n;
      if (!same)
        std::cout << name << ": imported " << a << ", Table 1 " << b << "\n";
    }
  check("every JH-2 constant equals Table 1 (crater's defaults) to 1e-12",
        equal == n && n == 17);
  const Result runs = import({"imported.prm", "--check"});
  check("the imported subsection runs (--check)", runs.code == 0);

  // What cannot be mapped.
  const auto refused = [](const std::string              &what,
                          const std::string              &text,
                          std::vector<std::string>        extra,
                          const std::vector<std::string> &words) {
    static int        count = 0;
    const std::string file  = "bad_" + std::to_string(++count) + ".k";
    std::ofstream(file) << text;
    std::vector<std::string> args = {"--import-keyword", file};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r     = import(args);
    bool         named = r.code == 2 && r.out.empty();
    for (const auto &w : words)
      named = named && has(r.err, w);
    check(what + ": refused (exit 2), naming it", named, r.err);
  };
  std::string erosion = table1_card;
  erosion.replace(erosion.rfind("-1.0"), 4, " 0.5");
  refused("FS > 0 (erosion at a plastic strain)",
          erosion,
          {"--units", "SI"},
          {"field FS", "0.5", "never deleted"});
  std::string no_cap = table1_card;
  no_cap.replace(no_cap.find("       0.5"), 10, "          ");
  refused("SFMAX blank", no_cap, {"--units", "SI"}, {"field SFMAX"});
  std::string text = table1_card;
  text.replace(text.find("      0.93"), 10, "      0.9x");
  refused("a field that is not a number",
          text,
          {"--units", "SI"},
          {"field A", "0.9x", "not a number"});
  refused("no units stated", table1_card, {}, {"--units", "does not state"});
  refused("a card without data lines",
          "*KEYWORD\n*MAT_110\n*END\n",
          {"--units", "SI"},
          {"ends after 0 of its 20 fields"});
  std::string two = table1_card + table1_card;
  two.replace(two.rfind("         1      2530"), 10, "         7");
  refused("two cards without --mid",
          two,
          {"--units", "SI"},
          {"MID 1, 7", "--mid"});
  const std::string second = "two_cards.k";
  std::ofstream(second) << two;
  const Result chosen
    = import({"--import-keyword", second, "--units", "SI", "--mid", "7"});
  check("--mid 7 chooses the second card",
        chosen.code == 0 && has(chosen.out, "MID 7"));
  return finish();
}
