#include <crater/base/input.h>
#include <crater/material/elastic.h>
#include <crater/material/jh2.h>
#include <crater/material/material.h>

#include <deal.II/base/parameter_handler.h>

#include <iomanip>
#include <sstream>

namespace crater
{
  namespace material
  {
    namespace
    {
      /** A default written so that it parses back to the same double. */
      std::string
      format_number_exact(const double v)
      {
        std::ostringstream o;
        o << std::setprecision(10) << v;
        return o.str();
      }
    } // namespace



    void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Double;
      using dealii::Patterns::Selection;
      prm.enter_subsection("Material");
      prm.declare_entry("Model",
                        "elastic",
                        Selection("elastic|JH-2"),
                        "Material law of the SPH solid. elastic: linear "
                        "hypoelastic (Jaumann rate), p = K (rho/rho0 - 1). "
                        "JH-2: Johnson-Holmquist-2 (subsection JH-2; "
                        "Density is shared).");
      prm.declare_entry("Density",
                        "2530",
                        Double(0),
                        "Reference density rho0 (kg/m^3).");
      prm.declare_entry("Young's modulus",
                        "74.56e9",
                        Double(0),
                        "Young's modulus E (Pa).");
      prm.declare_entry("Poisson's ratio",
                        "0.2263",
                        Double(-1, 0.5),
                        "Poisson's ratio nu (dimensionless, -1 < nu < 0.5).");
      prm.enter_subsection("JH-2");
      {
        // Defaults: K9 glass, Cao et al. 2021, Table 1.
        const JH2Constants k;
        auto e = [&](const char *name, const double v, const char *doc) {
          prm.declare_entry(name, format_number_exact(v), Double(-1e300), doc);
        };
        e("G", k.G, "Shear modulus (Pa).");
        e("A", k.A, "Intact strength coefficient (dimensionless).");
        e("N", k.N, "Intact strength exponent (dimensionless).");
        e("B", k.B, "Fractured strength coefficient (dimensionless).");
        e("M", k.M, "Fractured strength exponent (dimensionless).");
        e("C", k.C, "Strain-rate coefficient (dimensionless).");
        e("EPS0", k.eps0, "Reference strain rate (1/s).");
        e("T", k.T, "Hydrostatic tensile strength (Pa).");
        e("SFMAX", k.SFMAX, "Cap of the normalised fractured strength.");
        e("HEL", k.HEL, "Hugoniot elastic limit (Pa).");
        e("PHEL", k.PHEL, "Pressure at the HEL (Pa).");
        e("D1", k.D1, "Fracture strain coefficient (dimensionless).");
        e("D2", k.D2, "Fracture strain exponent (dimensionless).");
        e("K1", k.K1, "EOS: bulk modulus (Pa).");
        e("K2", k.K2, "EOS: second coefficient (Pa).");
        e("K3", k.K3, "EOS: third coefficient (Pa).");
        e("BETA",
          k.beta,
          "Fraction of the released elastic energy turned into bulking "
          "pressure (0..1). Table 1 gives none; 1 is the usual default.");
        e("Minimum fracture strain",
          k.min_fracture_strain,
          "Floor of eps_f = D1 (P* + T*)^D2 (dimensionless); 0: none.");
      }
      prm.leave_subsection();
      prm.leave_subsection();
    }



    JH2Constants
    parse_jh2(dealii::ParameterHandler &prm)
    {
      JH2Constants k;
      prm.enter_subsection("Material");
      k.rho0 = prm.get_double("Density");
      prm.enter_subsection("JH-2");
      k.G                   = prm.get_double("G");
      k.A                   = prm.get_double("A");
      k.N                   = prm.get_double("N");
      k.B                   = prm.get_double("B");
      k.M                   = prm.get_double("M");
      k.C                   = prm.get_double("C");
      k.eps0                = prm.get_double("EPS0");
      k.T                   = prm.get_double("T");
      k.SFMAX               = prm.get_double("SFMAX");
      k.HEL                 = prm.get_double("HEL");
      k.PHEL                = prm.get_double("PHEL");
      k.D1                  = prm.get_double("D1");
      k.D2                  = prm.get_double("D2");
      k.K1                  = prm.get_double("K1");
      k.K2                  = prm.get_double("K2");
      k.K3                  = prm.get_double("K3");
      k.beta                = prm.get_double("BETA");
      k.min_fracture_strain = prm.get_double("Minimum fracture strain");
      prm.leave_subsection();
      prm.leave_subsection();
      return k;
    }



    std::unique_ptr<Material>
    create(dealii::ParameterHandler &prm, std::ostream &log)
    {
      prm.enter_subsection("Material");
      const std::string model = prm.get("Model");
      const double      rho0  = prm.get_double("Density");
      const double      E     = prm.get_double("Young's modulus");
      const double      nu    = prm.get_double("Poisson's ratio");
      prm.leave_subsection();
      if (model == "JH-2")
        {
          const JH2Constants k = parse_jh2(prm);
          check_jh2_constants(k, log);
          return std::make_unique<JH2>(k);
        }
      return std::make_unique<Elastic>(rho0, E, nu);
    }
  } // namespace material
} // namespace crater
