// The measured K9 glass (Material/Model = K9, doc/glass.md) at one point:
// - the registry builds it from its defaults, with its own flaws: E 82 GPa,
//   nu 0.206 (Schott N-BK7), K and G from them, and ASTM E1300's surface
//   flaws, sigma_s = k^(-1/7) = 32.1 MPa at 1 m^2 for k = 2.86e-53 m^12 N^-7;
// - the flaw draw with surface and volume flaws: both have m = 7, so the
//   root of H(sigma) = -ln u has the closed form (-ln u / (V/V_w sigma_w^-7 +
//   A/A_s sigma_s^-7))^(1/7) (to 1e-10), -ln u read off the same key's
//   interior draw;
// - a surface point of 1 um^2 (flaw strength below Y0) in slow uniaxial and
//   in equibiaxial tension carries the stress up to its drawn flaw strength
//   and fails there (peak within 0.5% of it, D_t = 1 after); an interior
//   point (flaw strength 5.5 GPa in a cubic micrometre, above Y0) yields at
//   the floor Y0 = 3.0 GPa in both paths (von Mises to 1e-6, sigma_xx within
//   2% at 3.7% strain) and does not crack;
// - a point that has flowed (compressed past its elastic limit) carries the
//   deformation zone's flaws: back in tension it opens at theta H = 0.2 x
//   5.98 GPa (Lawn & Evans 1977) within 0.5%, far below its drawn 6 GPa;
//   2 GPa of tension it saw before the flow does not open them;
// - the strength: Y0 at and below zero pressure; with a pressure
//   coefficient the Lundborg form, to round-off.

#include <crater/material/flaws.h>
#include <crater/material/measured_glass.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <functional>
#include <memory>
#include <sstream>

#include "../tests.h"

using namespace crater_tests;
using crater::material::FlawDamage;
using crater::material::Material;
using crater::material::MeasuredGlass;
using crater::material::MeasuredGlassConstants;
using crater::material::PointState;

namespace
{
  /** Drive the strain path L = rate diag(1, b, c) in steps of @p dt until
   * the point yields or cracks, and 100 steps more; return the xx stress
   * at that onset (and the von Mises stress at a yield): on the yield
   * surface at the first plastic step, or the last undamaged step's before
   * a crack (D_t then scales the stress).
   * Beyond the onset the prescribed strain no longer keeps the stress uni-
   * or equibiaxial. */
  std::pair<double, double>
  drive(const Material &m,
        PointState     &s,
        const double    b,
        const double    c,
        const double    rate,
        const double    dt)
  {
    Eigen::Matrix3d L = Eigen::Matrix3d::Zero();
    L(0, 0)           = rate;
    L(1, 1)           = b * rate;
    L(2, 2)           = c * rate;
    double       J = 1, onset = -1, previous = 0, s_eq = 0;
    unsigned int after = 0;
    for (unsigned int n = 1; n <= 1000000 && after < 100; ++n)
      {
        J *= std::exp(dt * L.trace());
        m.update(s, L, m.reference_density() / J, dt);
        const double sxx = s.S(0, 0) - s.pressure;
        if (onset < 0 && s.tensile_damage > 0)
          onset = previous;
        else if (onset < 0 && s.plastic_strain > 0)
          {
            onset = sxx;
            s_eq  = std::sqrt(1.5 * s.S.squaredNorm());
          }
        if (onset >= 0)
          ++after;
        previous = sxx;
      }
    return {onset, s_eq};
  }
} // namespace

int
main()
{
  dealii::ParameterHandler prm;
  crater::material::declare_parameters(prm);
  prm.enter_subsection("Material");
  prm.set("Model", "K9");
  prm.leave_subsection();
  std::ostringstream              log;
  const std::unique_ptr<Material> model = crater::material::create(prm, log);
  const auto *flaws = dynamic_cast<const FlawDamage *>(model.get());
  check("Model = K9 builds the measured glass with its own flaws",
        flaws != nullptr && model->name() == "K9 with flaws",
        model->name());
  const auto   moduli = model->reference_moduli();
  const double E = 82e9, nu = 0.206;
  check_relative("E (Schott N-BK7)", moduli.youngs, E, 1e-12);
  check_relative("nu", moduli.poisson, nu, 1e-12);
  check_relative("K = E / (3 (1 - 2 nu))",
                 moduli.bulk,
                 E / (3 * (1 - 2 * nu)),
                 1e-12);
  check_relative("density 2510 kg/m^3", model->reference_density(), 2510, 0);

  const auto k = crater::material::measured_glass_flaw_defaults();
  check_relative("E1300 surface scale k^(-1/7) = 32.1 MPa at 1 m^2",
                 k.surface_strength,
                 32.1e6,
                 0.005);

  // The flaw draw of a surface point: V = 1 um^3, A = 1 um^2.
  const double V = 1e-18, A = 1e-12, w = 1e-6;
  PointState   interior, surface;
  interior.length = surface.length = w;
  surface.surface_per_volume       = A / V;
  model->initialise_point(interior, V, 42);
  model->initialise_point(surface, V, 42);
  const double sigma_v = E * interior.flaw_strain;
  const double c = V / k.volume * std::pow(sigma_v / k.strength, k.weibull_m);
  const double expected
    = std::pow(c
                 / (V / k.volume * std::pow(k.strength, -7.0)
                    + A / k.surface_area * std::pow(k.surface_strength, -7.0)),
               1.0 / 7.0);
  out() << "flaw strengths of the key's interior and surface points: "
        << num(sigma_v) << ", " << num(E * surface.flaw_strain) << " Pa"
        << std::endl;
  check_relative("surface + volume draw = closed form (both m = 7)",
                 E * surface.flaw_strain,
                 expected,
                 1e-10);
  check_relative("expected flaws at the drawn strength = -ln u",
                 model->expected_flaws(
                   [&] {
                     PointState s         = surface;
                     s.tensile_strain_max = surface.flaw_strain;
                     return s;
                   }(),
                   V),
                 c,
                 1e-9);

  // Slow paths (1e4 /s, strain steps of 1e-6).
  const double rate = 1e4, dt = 1e-10;
  const double Y0 = 3.0e9;
  struct Path
  {
    const char *name;
    double      b, c;
  };
  for (const Path p : {Path{"uniaxial", -nu, -nu},
                       Path{"equibiaxial", 1.0, -2 * nu / (1 - nu)}})
    {
      const std::string name(p.name);
      {
        PointState   s    = surface;
        const double sf   = E * s.flaw_strain;
        const double peak = drive(*model, s, p.b, p.c, rate, dt).first;
        check_relative(name + " tension, surface point: peak = flaw strength",
                       peak,
                       sf,
                       0.005);
        check(name + " tension, surface point: fails (D_t = 1)",
              s.tensile_damage == 1.0,
              num(s.tensile_damage));
        check(name + " tension, surface point: no plastic flow first",
              s.plastic_strain == 0,
              num(s.plastic_strain));
      }
      {
        PointState s     = interior;
        const auto onset = drive(*model, s, p.b, p.c, rate, dt);
        check_relative(name
                         + " tension, interior point: yields at Y0 "
                           "(von Mises)",
                       onset.second,
                       Y0,
                       1e-6);
        // The xx stress is Y0 in small strain; at the 3.7% strain of the
        // onset the hypoelastic path leaves a small third stress.
        check_relative(name + " tension, interior point: sigma_xx at yield",
                       onset.first,
                       Y0,
                       0.02);
        check(name + " tension, interior point: no crack",
              s.tensile_damage == 0 && s.plastic_strain > 0,
              num(s.tensile_damage) + ", " + num(s.plastic_strain));
      }
    }

  // The deformation zone's flaws: an interior point compressed in uniaxial
  // strain past its elastic limit (4.05 GPa) flows; pulled back into
  // uniaxial tension it opens at theta H = 0.2 x 5.98 GPa at the latest.
  {
    check_relative("deformation flaw strength theta H = 1.196 GPa",
                   k.plastic_strength,
                   1.196e9,
                   1e-12);
    PointState      s = interior;
    Eigen::Matrix3d L = Eigen::Matrix3d::Zero();
    double          J = 1;
    // First 2 GPa of uniaxial tension before any flow, and back: tension
    // the deformation zone's flaws, made only by the flow, never see.
    L(0, 0) = rate;
    L(1, 1) = L(2, 2) = -nu * rate;
    for (int n = 0; n < 24400; ++n)
      {
        J *= std::exp(dt * L.trace());
        model->update(s, L, model->reference_density() / J, dt);
      }
    out() << "tension before the flow: " << num(E * s.tensile_strain_max)
          << " Pa" << std::endl;
    L = -L;
    for (int n = 0; n < 24400; ++n)
      {
        J *= std::exp(dt * L.trace());
        model->update(s, L, model->reference_density() / J, dt);
      }
    L       = Eigen::Matrix3d::Zero();
    L(0, 0) = -rate;
    for (int n = 0; n < 60000; ++n) // 6% compression
      {
        J *= std::exp(dt * L.trace());
        model->update(s, L, model->reference_density() / J, dt);
      }
    check("2 GPa of tension, then compressed past the HEL: flowed beyond "
          "0.1%, not cracked (the earlier tension does not load the "
          "deformation flaws)",
          E * s.tensile_strain_max > 1.9e9 && s.plastic_strain > 1e-3
            && s.tensile_damage == 0,
          num(s.plastic_strain) + ", D_t " + num(s.tensile_damage));
    // Pulled back (uniaxial tension) until it cracks.
    L(0, 0) = rate;
    L(1, 1) = L(2, 2) = -nu * rate;
    for (int n = 0; n < 200000 && s.tensile_damage < 1; ++n)
      {
        J *= std::exp(dt * L.trace());
        model->update(s, L, model->reference_density() / J, dt);
      }
    // The tension the flaws saw when the crack opened.
    check_relative("flowed point opens at theta H (largest sigma_1 seen "
                   "since the flow)",
                   E * s.flow_tension_max,
                   k.plastic_strength,
                   0.005);
    check("flowed point in tension: cracked (D_t = 1)",
          s.tensile_damage == 1.0,
          num(s.tensile_damage));
  }

  // The strength law.
  MeasuredGlassConstants kc;
  kc.mu = 1.2;
  kc.YM = 5.55e9;
  const MeasuredGlass lundborg(kc);
  const MeasuredGlass flat{MeasuredGlassConstants()};
  check("Y(p) = Y0 at and below zero pressure, and flat by default",
        lundborg.strength(-2e9) == Y0 && lundborg.strength(0) == Y0
          && flat.strength(4e9) == Y0);
  const double x = 1.2 * 2e9;
  check_relative("Lundborg form Y0 + mu p / (1 + mu p / (Y_M - Y0))",
                 lundborg.strength(2e9),
                 Y0 + x / (1 + x / (5.55e9 - Y0)),
                 1e-14);
  const double K = moduli.bulk, G = moduli.shear;
  check_relative("uniaxial-strain elastic limit Y0 (K + 4G/3) / (2G)",
                 flat.hugoniot_elastic_limit().first,
                 Y0 * (K + 4 * G / 3) / (2 * G),
                 1e-9);
  return finish();
}
