#include <crater/analysis/hertz.h>

#include <cmath>

namespace crater
{
  namespace analysis
  {
    HertzEstimate
    hertz_estimate(const fem::ImpactorParameters &imp,
                   const double                   E_glass,
                   const double                   nu_glass,
                   const double                   V)
    {
      HertzEstimate h;
      double        inv = (1 - nu_glass * nu_glass) / E_glass;
      if (!imp.rigid)
        inv += (1 - imp.poisson_ratio * imp.poisson_ratio) / imp.youngs_modulus;
      const double R      = 0.5 * imp.diameter;
      const double m      = imp.density * 4.0 / 3.0 * M_PI * R * R * R;
      h.effective_modulus = 1 / inv;
      const double Es     = h.effective_modulus;
      h.max_approach = std::pow(15 * m * V * V / (16 * Es * std::sqrt(R)), 0.4);
      h.max_force
        = 4.0 / 3.0 * Es * std::sqrt(R) * std::pow(h.max_approach, 1.5);
      h.contact_radius = std::sqrt(R * h.max_approach);
      h.contact_time   = V > 0 ? 2.9432 * h.max_approach / V : 0;
      h.peak_pressure
        = 1.5 * h.max_force / (M_PI * h.contact_radius * h.contact_radius);
      return h;
    }
  } // namespace analysis
} // namespace crater
