#ifndef crater_analysis_hertz_h
#define crater_analysis_hertz_h

#include <crater/fem/impactor.h>

namespace crater
{
  namespace analysis
  {
    /** Hertz's elastic impact of a sphere on a half-space (Johnson ch. 11). */
    struct HertzEstimate
    {
      double effective_modulus = 0; //< E* (Pa)
      double max_approach      = 0; //< d_m (m)
      double max_force         = 0; //< N
      double contact_radius    = 0; //< a (m)
      double contact_time      = 0; //< t_c (s)
      double peak_pressure     = 0; //< p0 (Pa)
    };

    /**
     * @p E_glass, @p nu_glass of the target; the impactor's own constants
     * unless rigid; @p normal_speed (m/s).
     */
    HertzEstimate
    hertz_estimate(const fem::ImpactorParameters &impactor,
                   double                         E_glass,
                   double                         nu_glass,
                   double                         normal_speed);
  } // namespace analysis
} // namespace crater

#endif
