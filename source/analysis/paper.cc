#include <crater/analysis/paper.h>

#include <cmath>

namespace crater
{
  namespace analysis
  {
    const std::vector<PaperCase> &
    paper_cases()
    {
      // Cao et al. 2021: diameter (um), speed (m/s), angle (deg); depth and
      // width of its simulation, then of its experiment (um; -1: not
      // stated); removal mode; where the paper says it.
      // One row a line, as in paper.csv.
      // clang-format off
      static const std::vector<PaperCase> cases = {
        {12.8, 30, 90, -1, -1, -1, -1, "plastic", "Fig. 6"},
        {12.8, 35, 90, 0.28, 2.7, 0.21, 1.6, "plastic", "Sec. 3.2 / Fig. 7 (range ends)"},
        {12.8, 40, 90, -1, -1, -1, -1, "plastic", "Figs. 4 and 6"},
        {12.8, 45, 90, -1, -1, -1, -1, "brittle", "Fig. 6 (short lateral cracks)"},
        {12.8, 50, 90, 0.48, 4.0, 0.41, 2.9, "brittle", "Sec. 3.2 / Figs. 7 10 12"},
        {12.8, 55, 90, -1, -1, -1, -1, "brittle", "Fig. 6 (lateral and radial cracks)"},
        {12.8, 50, 15, 0.15, 1.8, -1, -1, "", "Fig. 10"},
        {12.8, 50, 30, 0.29, 3.4, -1, -1, "", "Fig. 10"},
        {12.8, 50, 45, 0.50, 4.6, -1, -1, "", "Fig. 10"},
        {12.8, 50, 60, 0.46, 4.9, -1, -1, "brittle", "Fig. 10 (lateral cracks)"},
        {12.8, 50, 75, 0.62, 5.4, -1, -1, "brittle", "Fig. 10 (median cracks)"},
        {6, 50, 90, 0.35, 2.9, -1, -1, "plastic", "Fig. 12"},
        {9, 50, 90, 0.39, 3.3, -1, -1, "brittle", "Fig. 12 (short lateral and radial cracks)"},
      };
      // clang-format on
      return cases;
    }



    const PaperCase *
    find_paper_case(const double diameter_m,
                    const double speed_m_per_s,
                    const double angle_deg)
    {
      const auto near = [](const double a, const double b) {
        return std::abs(a - b) <= 0.01 * std::abs(b);
      };
      for (const auto &c : paper_cases())
        if (near(diameter_m * 1e6, c.diameter_um)
            && near(speed_m_per_s, c.speed_m_per_s)
            && near(angle_deg, c.angle_deg))
          return &c;
      return nullptr;
    }
  } // namespace analysis
} // namespace crater
