// Symmetric plate impact of JH-2 K9 glass (prm/verification/
// plate_impact_jh2.prm, 3D, uniaxial strain):
// - the same column with the elastic model at 200 m/s carries the linear
//   impact stress rho0 c_L V/2 = 1.474 GPa within 2% (it measures +0.65%);
// - at 1200 m/s (above the 839 m/s that reach the HEL) the impact drives the
//   glass beyond the HEL; the largest stress carried by material that has
//   not yielded - the elastic precursor - is the HEL, 5.95 GPa, within 3%
//   (the tolerance; it measures 6.12 GPa, +2.85%: the elastic ramp
//   runs at about 1e7 /s, where the material point yields at 6.15 GPa);
// - the precursor is the material point's uniaxial-strain onset at the
//   strain rate of the precursor layer (summary precursor_strain_rate_per_s,
//   6.9e6 /s at the end) within 1% (it measures -0.17%; 1% is about the
//   stress step between neighbouring layers at the front, the resolution of
//   "the largest unyielded layer");
// - with the rate term off (C = 0) the precursor is the material point's
//   uniaxial-strain onset at rate factor 1, 5.459 GPa (validation-targets.md),
//   within 2% (it measures 5.42 GPa, -0.7%).
// Before the corner ghosts of the lateral planes were fixed the precursor
// read 5.61 GPa (-5.7%): the missing ghosts gave the wave a lateral velocity
// of 1% of the axial one, which yielded the particles early (doc/jh2.md).

#include <crater/app/driver.h>
#include <crater/material/point_driver.h>

#include <sstream>

#include "../tests.h"

using namespace crater_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ostringstream                       log;
  const std::string file = prm_file("verification/plate_impact_jh2.prm");
  {
    const auto s = crater::run_file(file,
                                    {{"Run/Output directory", "elastic"},
                                     {"Run/Output interval", "0"},
                                     {"Material/Model", "elastic"},
                                     {"Plate impact/Impact speed", "200"}},
                                    log,
                                    {true});
    check_relative("elastic, 200 m/s: impact stress rho0 c_L V/2",
                   s.number("peak_axial_stress_Pa"),
                   s.number("theory_elastic_impact_stress_Pa"),
                   0.02);
  }
  {
    const auto s = crater::run_file(file,
                                    {{"Run/Output directory", "jh2"},
                                     {"Run/Output interval", "0"}},
                                    log,
                                    {true});
    check_relative("theory: the HEL is reached at 839 m/s",
                   s.number("theory_hel_impact_speed_m_per_s"),
                   839,
                   0.002);
    const double hel = s.number("theory_hel_Pa");
    check("JH-2, 1200 m/s: the impact drives the glass beyond the HEL",
          s.number("peak_axial_stress_Pa") > 1.2 * hel,
          num(s.number("peak_axial_stress_Pa")));
    check_relative("JH-2, 1200 m/s: elastic precursor at the HEL",
                   s.number("precursor_axial_stress_Pa"),
                   hel,
                   0.03);
    check("JH-2, 1200 m/s: precursor below 70% of the elastic impact stress",
          s.number("precursor_axial_stress_Pa")
            < 0.7 * s.number("theory_elastic_impact_stress_Pa"),
          num(s.number("precursor_axial_stress_Pa")) + " vs "
            + num(s.number("theory_elastic_impact_stress_Pa")));
    std::cout << "precursor relative to the HEL: "
              << s.number("precursor_axial_stress_Pa") / hel - 1 << std::endl;

    // The same glass as one material point in uniaxial strain at the
    // front's strain rate.
    const auto point = crater::material::run_point_file(
      prm_file("verification/jh2/uniaxial_strain_high_rate.prm"),
      {{"Material point/Strain rate",
        num(s.number("precursor_strain_rate_per_s"))},
       {"Material point/Output directory", "point_at_front_rate"}},
      log,
      true);
    check_relative("JH-2, 1200 m/s: precursor = material-point onset at the "
                   "front's strain rate",
                   s.number("precursor_axial_stress_Pa"),
                   point.number("yield_onset_axial_stress_Pa"),
                   0.01);
  }
  {
    // Rate term off: the SPH block against the material point alone.
    const auto   s     = crater::run_file(file,
                                    {{"Run/Output directory", "jh2_rate_off"},
                                           {"Run/Output interval", "0"},
                                           {"Material/JH-2/C", "0"}},
                                    log,
                                    {true});
    const double onset = 5.459e9; // uniaxial strain, rate factor 1
    check_relative("JH-2, C = 0: precursor at the rate-free yield onset",
                   s.number("precursor_axial_stress_Pa"),
                   onset,
                   0.02);
    std::cout << "C = 0 precursor relative to the onset: "
              << s.number("precursor_axial_stress_Pa") / onset - 1 << std::endl;
  }
  return finish();
}
