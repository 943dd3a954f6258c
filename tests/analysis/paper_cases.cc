// The paper's cases a run compares itself with (analysis::paper_cases, the
// headline's "paper" figures): every row equal to prm/cao2021/paper.csv,
// the table the studies and scripts read, so that the two cannot drift; and
// the look-up by sphere, speed and angle (within 1%).

#include <crater/analysis/paper.h>

#include <fstream>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main()
{
  std::ifstream in(prm_file("cao2021/paper.csv"));
  std::string   line;
  std::getline(in, line); // the header
  const auto  &cases = crater::analysis::paper_cases();
  unsigned int rows = 0, equal = 0;
  const auto   number = [](const std::string &text) {
    return text.empty() ? -1.0 : std::stod(text);
  };
  while (std::getline(in, line))
    {
      std::vector<std::string> f;
      std::string              cell;
      std::istringstream       row(line);
      while (std::getline(row, cell, ','))
        f.push_back(cell);
      f.resize(9);
      if (rows < cases.size())
        {
          const auto &c    = cases[rows];
          const bool  same = c.diameter_um == number(f[0])
                            && c.speed_m_per_s == number(f[1])
                            && c.angle_deg == number(f[2])
                            && c.depth_simulation_um == number(f[3])
                            && c.width_simulation_um == number(f[4])
                            && c.depth_experiment_um == number(f[5])
                            && c.width_experiment_um == number(f[6])
                            && c.removal_mode == f[7] && c.source == f[8];
          equal += same;
          if (!same)
            std::cout << "differs: " << line << "\n";
        }
      ++rows;
    }
  check("as many cases as prm/cao2021/paper.csv has rows (13)",
        rows == cases.size() && rows == 13);
  check("every case equal to its row of paper.csv", equal == rows);
  const auto *reference = crater::analysis::find_paper_case(12.8e-6, 50, 90);
  check("12.8 um, 50 m/s, 90 deg: the paper's 0.48 / 4.0 um (0.41 / 2.9 "
        "measured), brittle",
        reference && reference->depth_simulation_um == 0.48
          && reference->width_simulation_um == 4.0
          && reference->depth_experiment_um == 0.41
          && reference->width_experiment_um == 2.9
          && reference->removal_mode == "brittle");
  check("within 1%: 12.9 um at 50.4 m/s and 90 deg is that case; 13 um is "
        "none",
        crater::analysis::find_paper_case(12.9e-6, 50.4, 90) == reference
          && crater::analysis::find_paper_case(13e-6, 50, 90) == nullptr);
  return finish();
}
