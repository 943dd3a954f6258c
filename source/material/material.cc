#include <crater/material/elastic.h>
#include <crater/material/material.h>

#include <deal.II/base/parameter_handler.h>

namespace crater
{
  namespace material
  {
    void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Double;
      using dealii::Patterns::Selection;
      prm.enter_subsection("Material");
      prm.declare_entry("Model",
                        "elastic",
                        Selection("elastic"),
                        "Material law of the SPH solid. elastic: linear "
                        "hypoelastic (Jaumann rate), p = K (rho/rho0 - 1).");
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
      prm.leave_subsection();
    }



    std::unique_ptr<Material>
    create(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Material");
      const std::string model = prm.get("Model");
      const double      rho0  = prm.get_double("Density");
      const double      E     = prm.get_double("Young's modulus");
      const double      nu    = prm.get_double("Poisson's ratio");
      prm.leave_subsection();
      (void)model; // only "elastic" so far; JH-2 joins here.
      return std::make_unique<Elastic>(rho0, E, nu);
    }
  } // namespace material
} // namespace crater
