// Spherical contact on the measured K9 glass (doc/glass.md), axisymmetric,
// intact glass (Material/Tensile failure = none):
// - elastic: a rigid 12.8 um alumina sphere at 3 m/s
//   (prm/verification/hertz_rigid_axisymmetric.prm): Hertz's peak pressure
//   p0 = 3.79 GPa lies below the closed-form onset of yield, p0 = Y0 /
//   max_z |sigma_r - sigma_z| / p0 on the axis (0.664 at z = 0.45 a for nu =
//   0.206: 4.52 GPa for Y0 = 3.0 GPa; the contact edge, 0.339 p0, yields
//   later); the peak force and the largest approach within 2% of Hertz, and
//   no ring flows but the two nearest the axis (the axis rings' stress is
//   20-30% above Hertz's there);
// - full plasticity: a heavy rigid sphere pressed to a contact radius of
//   half its own (prm/verification/indentation_k9.prm, a/dx = 16 at a/R =
//   0.4): the mean contact pressure F / (pi a^2) at Tabor's representative
//   contact a/R = 0.4 (a line fitted to the loading branch for 0.3 <= a/R <=
//   0.5) within 10% of the Knoop hardness of N-BK7, HK0.1 610 = 5.98 GPa,
//   the value Y0 was calibrated to (measured 6.03 GPa here; 6.26 GPa at
//   a/dx 16 and 23 for Y0 = 3.15 GPa: converged to 0.2%).

#include <crater/app/driver.h>

#include <cmath>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  const double                             Y0 = 3.0e9, nu = 0.206;

  // The closed-form onset of yield on the axis (Johnson, Contact
  // Mechanics, eq. 3.45).
  double worst = 0;
  for (int k = 1; k < 30000; ++k)
    {
      const double z  = k * 1e-4;
      const double sz = -1 / (1 + z * z);
      const double sr
        = -(1 + nu) * (1 - z * std::atan(1 / z)) + 0.5 / (1 + z * z);
      worst = std::max(worst, std::abs(sr - sz));
    }
  const double p0_onset = Y0 / worst;
  check_relative("axis: max von Mises / p0 for nu = 0.206",
                 worst,
                 0.6644,
                 1e-3);
  check("the contact edge yields later: sqrt(3) (1 - 2 nu) / 3 < axis",
        std::sqrt(3.0) * (1 - 2 * nu) / 3 < worst);

  {
    const auto s
      = crater::run_file(prm_file("verification/hertz_rigid_axisymmetric.prm"),
                         {{"Run/Output directory", "elastic"},
                          {"Material/Model", "K9"},
                          {"Material/Tensile failure", "none"},
                          {"Impactor/Speed", "3"}},
                         log,
                         {true});
    const double F  = s.number("theory_hertz_max_force_N");
    const double a  = s.number("theory_hertz_contact_radius_m");
    const double p0 = 1.5 * F / (M_PI * a * a);
    check("3 m/s: Hertz p0 below the onset of yield",
          p0 < p0_onset,
          num(p0) + " < " + num(p0_onset) + " Pa");
    check_relative("3 m/s: peak force vs Hertz",
                   s.number("max_contact_force_N"),
                   F,
                   0.02);
    check_relative("3 m/s: max approach vs Hertz",
                   s.number("max_approach_m"),
                   s.number("theory_hertz_max_approach_m"),
                   0.02);
    // The rings nearest the axis carry 20-30% more von Mises stress than
    // Hertz's field there (2.9-3.0 against 1.7-2.4 GPa at r = dx/2, 0.1-0.4
    // a deep): the axis rings of the discretisation, not the glass. They
    // may flow a little (1.0% and 0.27% measured); no other ring may.
    const double dx = s.number("particle_spacing_m");
    check("3 m/s: plastic flow at most in the two rings nearest the axis",
          s.number("plastic_volume_m3") <= 4 * M_PI * dx * dx * dx * 1.0001,
          num(s.number("plastic_volume_m3") / (4 * M_PI * dx * dx * dx))
            + " of their volume; max plastic strain "
            + num(s.number("max_plastic_strain")));
  }

  {
    const auto s = crater::run_file(prm_file("verification/indentation_k9.prm"),
                                    {{"Run/Output directory", "plastic"}},
                                    log,
                                    {true});
    const double R  = 6.4e-6;
    const auto   ts = time_series("plastic");
    const auto  &F  = ts.at("normal_contact_force_N");
    const auto  &a  = ts.at("contact_radius_m");
    // The loading branch: up to the peak force; a line pm(a/R) through it.
    std::size_t peak = 0;
    for (std::size_t i = 0; i < F.size(); ++i)
      if (F[i] > F[peak])
        peak = i;
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
    for (std::size_t i = 0; i <= peak; ++i)
      {
        const double x = a[i] / R;
        if (x < 0.3 || x > 0.5)
          continue;
        const double y = F[i] / (M_PI * a[i] * a[i]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        n += 1;
      }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double pm    = (sy - slope * sx) / n + slope * 0.4;
    check("the sphere reached a/R = 0.5",
          s.number("contact_radius_at_peak_force_m") > 0.5 * R,
          num(s.number("contact_radius_at_peak_force_m") / R));
    check_relative("mean pressure at a/R = 0.4 vs N-BK7 hardness 5.98 GPa",
                   pm,
                   5.98e9,
                   0.10);
    out() << "pm(a/R = 0.4) / Y0 = " << num(pm / Y0) << std::endl;
    check("the glass flowed and kept a dent",
          s.number("max_plastic_strain") > 0.1
            && s.number("crater_depth_m") > 0,
          num(s.number("max_plastic_strain")));
  }
  return finish();
}
