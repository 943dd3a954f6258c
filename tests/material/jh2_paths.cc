// The material-point driver files of prm/verification/jh2/ with the K9 glass
// constants (Cao et al. 2021, Table 1); expected values from
// shared/reference/validation-targets.md:
// - uniaxial strain at rate factor 1: yield onset at mu 0.07314, p 2.696 GPa,
//   sigma_eq 4.144 GPa, axial stress 5.459 GPa (+-0.5%);
// - at 1e5 /s the onset is at the HEL, 5.95 GPa (+-0.5%);
// - hydrostatic: the pressure is the EOS at the final mu (1e-10), no damage;
// - hydrostatic tension: failure at -T = -0.15 GPa, no tension afterwards;
// - pure shear at p = 0: onset at A T*^N sigma_HEL = 0.430 GPa, failure
//   after eps_p = D1 T*^D2 = 0.00425, then no strength (B 0^M = 0);
// - compression then shear: onset at the intact strength of the pressure,
//   end at the fractured strength of the final (bulked) pressure.

#include <crater/material/jh2.h>
#include <crater/material/point_driver.h>

#include <cmath>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;

namespace
{
  crater::Summary
  run(const std::string &name)
  {
    std::ostringstream log;
    return crater::material::run_point_file(
      prm_file("verification/jh2/" + name + ".prm"),
      {{"Material point/Output directory", name}},
      log,
      true);
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double                             GPa = 1e9;
  const crater::material::JH2              m{crater::material::JH2Constants()};
  {
    const auto s = run("uniaxial_strain");
    check_relative("uniaxial strain: onset mu = 0.07314",
                   s.number("yield_onset_mu"),
                   0.07314,
                   0.005);
    check_relative("uniaxial strain: onset p = 2.696 GPa",
                   s.number("yield_onset_pressure_Pa"),
                   2.696 * GPa,
                   0.005);
    check_relative("uniaxial strain: onset sigma_eq = 4.144 GPa",
                   s.number("yield_onset_equivalent_stress_Pa"),
                   4.144 * GPa,
                   0.005);
    check_relative("uniaxial strain: onset axial stress = 5.459 GPa",
                   s.number("yield_onset_axial_stress_Pa"),
                   5.459 * GPa,
                   0.005);
    check("uniaxial strain: the point damages fully on to eps = 0.2",
          s.number("final_damage") == 1.0);
  }
  {
    const auto s = run("uniaxial_strain_high_rate");
    check_relative("uniaxial strain at 1e5/s: onset axial stress = HEL",
                   s.number("yield_onset_axial_stress_Pa"),
                   5.95 * GPa,
                   0.005);
  }
  {
    const auto   s  = run("hydrostatic");
    const double mu = 1.0 / std::pow(0.95, 3) - 1; // F = 0.95 I at the peak
    check_relative("hydrostatic: peak pressure is the EOS at mu = 0.1664",
                   s.number("max_pressure_Pa"),
                   m.eos_pressure(mu),
                   1e-10);
    check("hydrostatic: no yield, no damage, back to p = 0",
          !s.flag("yielded") && s.number("final_damage") == 0
            && std::abs(s.number("final_pressure_Pa")) < 1e-3);
  }
  {
    const auto s = run("hydrostatic_tension");
    check_relative("tension: the point fails at p = -T = -0.15 GPa",
                   s.number("min_pressure_Pa"),
                   -0.15 * GPa,
                   0.001);
    check("tension: failed (D = 1), no tension afterwards",
          s.flag("failed") && s.number("final_pressure_Pa") == 0
            && s.number("final_equivalent_stress_Pa") == 0);
  }
  {
    const auto s = run("pure_shear");
    check_relative("pure shear at p = 0: onset at 0.430 GPa",
                   s.number("yield_onset_equivalent_stress_Pa"),
                   0.430 * GPa,
                   0.002);
    check_relative("pure shear: failure after eps_p = 0.00425",
                   s.number("failure_plastic_strain"),
                   0.00425,
                   0.003);
    check("pure shear: no strength left after failure",
          s.number("final_equivalent_stress_Pa") == 0);
  }
  {
    const auto   s    = run("compression_then_shear");
    const double p0   = s.number("yield_onset_pressure_Pa");
    const double pend = s.number("final_pressure_Pa");
    check_relative("compression then shear: onset at the intact strength",
                   s.number("yield_onset_equivalent_stress_Pa"),
                   m.intact_strength(p0),
                   0.001);
    check_relative("compression then shear: ends at the fractured strength",
                   s.number("final_equivalent_stress_Pa"),
                   m.fractured_strength(pend),
                   0.001);
    check("compression then shear: bulking raised the pressure",
          s.number("final_bulking_pressure_Pa") > 0 && pend > p0);
  }
  return finish();
}
