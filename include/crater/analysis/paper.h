#ifndef crater_analysis_paper_h
#define crater_analysis_paper_h

#include <string>
#include <vector>

namespace crater
{
  namespace analysis
  {
    /**
     * One case of Cao et al. (2021) as the paper states it: its simulation's
     * and experiment's crater (um; a negative value: not stated) and its
     * removal mode ("" if not stated). The same rows as
     * prm/cao2021/paper.csv (tests/analysis/paper_cases checks they agree),
     * kept here so that a run can set its figures beside the paper's.
     */
    struct PaperCase
    {
      double      diameter_um, speed_m_per_s, angle_deg;
      double      depth_simulation_um, width_simulation_um;
      double      depth_experiment_um, width_experiment_um;
      std::string removal_mode, source;
    };

    /** Every case of the paper with a stated figure. */
    const std::vector<PaperCase> &
    paper_cases();

    /**
     * The paper's case of this sphere (diameter in m), speed and angle
     * (within 1%), or nullptr.
     */
    const PaperCase *
    find_paper_case(double diameter_m, double speed_m_per_s, double angle_deg);
  } // namespace analysis
} // namespace crater

#endif
