#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/base/summary.h>
#include <crater/material/measured_glass.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>

namespace crater
{
  namespace material
  {
    template <class Entry>
    void
    MeasuredGlassConstants::entries(Entry &&entry)
    {
      using namespace dealii::Patterns;
      entry("Density",
            density,
            Double(0),
            "Reference density rho0 (kg/m^3). Default: N-BK7, Schott data "
            "sheet (2.51 g/cm^3).");
      entry("Young's modulus",
            youngs,
            Double(0),
            "Young's modulus E (Pa). Default: N-BK7, Schott (82 GPa).");
      entry("Poisson's ratio",
            poisson,
            Double(-1, 0.5),
            "Poisson's ratio nu (dimensionless). Default: N-BK7, Schott "
            "(0.206).");
      entry("Strength at zero pressure",
            Y0,
            Double(0),
            "Von Mises yield strength Y0 (Pa) at zero pressure and the floor "
            "of the strength below it, so that intact glass carries tension "
            "until its flaws open. Default: calibrated on the model's own "
            "spherical indentation to the Knoop hardness of N-BK7 (HK0.1 "
            "610, 5.98 GPa) at Tabor's representative contact a/R = 0.4 "
            "(doc/glass.md): the one calibrated constant.");
      entry("Pressure coefficient",
            mu,
            Double(0),
            "Slope dY/dp of the strength at zero pressure (dimensionless; "
            "Lundborg's mu_i): Y = Y0 + mu p / (1 + mu p / (Y_M - Y0)) for p > "
            "0. Default 0: no measured pressure dependence fits the hardness "
            "(doc/glass.md).");
      entry("Limit strength",
            YM,
            Double(0),
            "Strength Y_M (Pa) the Lundborg form approaches at high pressure "
            "(used when the pressure coefficient is positive). Default: the "
            "strength of borosilicate glass at its Hugoniot elastic limit, 7.5 "
            "GPa, with these moduli: 2 G HEL / (K + 4G/3) = 5.55 GPa.");
    }



    MeasuredGlass::MeasuredGlass(const MeasuredGlassConstants &constants)
      : Elastic(constants.density, constants.youngs, constants.poisson)
      , k(constants)
    {}



    double
    MeasuredGlass::strength(const double p) const
    {
      if (p <= 0 || k.mu == 0)
        return k.Y0;
      const double x = k.mu * p;
      return k.Y0 + x / (1 + x / (k.YM - k.Y0));
    }



    std::pair<double, double>
    MeasuredGlass::hugoniot_elastic_limit() const
    {
      // Uniaxial strain: S_eq = 2 G e against Y(K e), sigma_x = (K + 4G/3)
      // e; bisection on the strain (Y grows slower than 2 G e).
      double lo = 0, hi = 1;
      for (int it = 0; it < 200; ++it)
        {
          const double e                          = 0.5 * (lo + hi);
          (2 * G * e > strength(K * e) ? hi : lo) = e;
        }
      const double e = 0.5 * (lo + hi);
      if (!(2 * G * e > strength(K * e) * (1 - 1e-9)))
        return {0.0, 0.0}; // no elastic limit below 100% strain
      return {(K + 4.0 * G / 3.0) * e, e};
    }



    void
    MeasuredGlass::update(PointState            &s,
                          const Eigen::Matrix3d &L,
                          const double           rho,
                          const double           dt) const
    {
      Elastic::update(s, L, rho, dt);
      // Radial return to the strength at the current pressure: the
      // plastic flow is deviatoric (the pressure follows the density).
      const double s_eq = std::sqrt(1.5 * s.S.cwiseProduct(s.S).sum());
      const double s_y  = strength(s.pressure);
      if (s_eq > s_y)
        {
          s.S *= s_y / s_eq;
          s.plastic_strain += (s_eq - s_y) / (3.0 * G);
        }
    }



    void
    MeasuredGlass::describe(Summary &summary, double, double) const
    {
      summary.set("glass_strength_zero_pressure_Pa", k.Y0);
      summary.set("glass_pressure_coefficient", k.mu);
      summary.set("glass_hugoniot_elastic_limit_Pa",
                  hugoniot_elastic_limit().first);
    }



    FlawParameters
    measured_glass_flaw_defaults()
    {
      FlawParameters k;
      k.toughness = 0.82e6; // K9, Vickers (J. Non-Cryst. Solids 526, 2019)
      // Interior: no data for K9; the strength of flaw-free glass (pristine
      // fibres 5.5 GPa, Kurkjian 1999) as the characteristic strength of a
      // cubic micrometre.
      k.weibull_m = 7;
      k.strength  = 5.5e9;
      k.volume    = 1e-18;
      // Surface: ASTM E1300, m = 7, k = 2.86e-53 m^12 N^-7 by area, i.e.
      // sigma_s = k^(-1/7) at 1 m^2.
      k.surface_m        = 7;
      k.surface_strength = std::pow(2.86e-53, -1.0 / 7.0);
      k.surface_area     = 1.0;
      // The deformation zone's flaws open at theta H (Lawn & Evans 1977,
      // theta about 0.2) with H the Knoop hardness of N-BK7, 5.98 GPa.
      k.plastic_strength = 0.2 * 5.98e9;
      return k;
    }



    void
    declare_measured_glass_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("K9");
      MeasuredGlassConstants defaults;
      defaults.entries(EntryDeclarer(prm));
      declare_flaw_parameters(prm, measured_glass_flaw_defaults());
      prm.leave_subsection();
    }



    MeasuredGlassConstants
    parse_measured_glass(dealii::ParameterHandler &prm)
    {
      MeasuredGlassConstants k;
      read_entries(prm, "K9", k);
      require_positive(k.density, "Material/K9/Density");
      require_positive(k.youngs, "Material/K9/Young's modulus");
      require(k.poisson > -1 && k.poisson < 0.5,
              "Material/K9/Poisson's ratio",
              format_number(k.poisson),
              "it must lie in (-1, 0.5)");
      require_positive(k.Y0, "Material/K9/Strength at zero pressure");
      require(k.mu == 0 || k.YM > k.Y0,
              "Material/K9/Limit strength",
              format_number(k.YM),
              "with a positive pressure coefficient it must exceed the "
              "strength at zero pressure ("
                + format_number(k.Y0) + " Pa)");
      return k;
    }



    FlawParameters
    parse_measured_glass_flaws(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("K9");
      const FlawParameters k = parse_flaw_parameters(prm, "Material/K9/Flaws");
      prm.leave_subsection();
      return k;
    }

    template void
    MeasuredGlassConstants::entries<EntryDeclarer>(EntryDeclarer &&);
    template void
    MeasuredGlassConstants::entries<EntryReader>(EntryReader &&);
  } // namespace material
} // namespace crater
