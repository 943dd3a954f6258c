#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/material/elastic.h>
#include <crater/material/flaws.h>
#include <crater/material/jh2.h>
#include <crater/material/material.h>
#include <crater/material/measured_glass.h>

#include <deal.II/base/parameter_handler.h>

#include <iomanip>
#include <sstream>
#include <vector>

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

      /**
       * One JH-2 constant: its entry, the member it sets, the range the
       * pattern accepts (wide physical bounds: a negative modulus or a
       * bulking fraction above 1 is refused when the file is read) and its
       * documentation. Declared and parsed from this one table.
       */
      struct JH2Entry
      {
        const char *name;
        double JH2Constants::*member;
        double                min, max;
        const char           *doc;
      };

      const std::vector<JH2Entry> &
      jh2_entries()
      {
        using K                                    = JH2Constants;
        static const std::vector<JH2Entry> entries = {
          {"G", &K::G, 0, 1e13, "Shear modulus (Pa)."},
          {"A", &K::A, 0, 100, "Intact strength coefficient (dimensionless)."},
          {"N", &K::N, 0, 10, "Intact strength exponent (dimensionless)."},
          {"B",
           &K::B,
           0,
           100,
           "Fractured strength coefficient (dimensionless)."},
          {"M", &K::M, 0, 10, "Fractured strength exponent (dimensionless)."},
          {"C", &K::C, 0, 1, "Strain-rate coefficient (dimensionless)."},
          {"EPS0", &K::eps0, 0, 1e12, "Reference strain rate (1/s)."},
          {"T", &K::T, 0, 1e12, "Hydrostatic tensile strength (Pa)."},
          {"SFMAX",
           &K::SFMAX,
           0,
           1e20,
           "Cap of the normalised fractured strength (dimensionless; 1e20, "
           "LS-DYNA's convention, leaves it uncapped)."},
          {"HEL", &K::HEL, 0, 1e12, "Hugoniot elastic limit (Pa)."},
          {"PHEL", &K::PHEL, 0, 1e12, "Pressure at the HEL (Pa)."},
          {"D1", &K::D1, 0, 10, "Fracture strain coefficient (dimensionless)."},
          {"D2", &K::D2, 0, 10, "Fracture strain exponent (dimensionless)."},
          {"K1", &K::K1, 0, 1e13, "EOS: bulk modulus (Pa)."},
          {"K2", &K::K2, -1e14, 1e14, "EOS: second coefficient (Pa)."},
          {"K3", &K::K3, -1e14, 1e14, "EOS: third coefficient (Pa)."},
          {"BETA",
           &K::beta,
           0,
           1,
           "Fraction of the released elastic energy turned into bulking "
           "pressure (0..1). Table 1 gives none; 1 is the usual default."},
          {"Minimum fracture strain",
           &K::min_fracture_strain,
           0,
           10,
           "Floor of eps_f = D1 (P* + T*)^D2 (dimensionless); 0: none."},
          {"Damage length",
           &K::damage_length,
           0,
           1,
           "Radius l (m) over which the damage of plastic flow is averaged "
           "(nonlocal damage, doc/jh2.md): D follows the weighted mean of "
           "sum d(eps_p)/eps_f over the glass within l of the point's "
           "initial position, so a softening zone cannot narrow below l and "
           "the crater converges with the spacing. Resolve it with l >= 3 "
           "particle spacings. 0: local damage (Table 1's model)."}};
        return entries;
      }

      /** One material model: its Material/Model name and its factory. */
      struct Registration
      {
        const char *name;
        /** The model from its subsection; the last argument false: without
         * the model's own tensile failure rule (a tensile failure model
         * wraps it, or there is none). */
        std::unique_ptr<Material> (*create)(dealii::ParameterHandler &,
                                            std::ostream &,
                                            bool);
      };

      /** The entries of the Material subsection shared by every model. */
      struct MaterialEntries
      {
        std::string model   = "elastic";
        std::string tensile = "model";
        double      density = 2530, youngs = 74.56e9, poisson = 0.2263;

        /** Every entry once: name, member (its default), pattern, doc. */
        template <class Entry>
        void
        entries(Entry &&entry);
      };

      /** The one list of models: add a model here and nowhere else. */
      const std::vector<Registration> &
      registry()
      {
        static const std::vector<Registration> models
          = {{"elastic",
              [](dealii::ParameterHandler &prm, std::ostream &, bool)
                -> std::unique_ptr<Material> {
                prm.enter_subsection("Material");
                const double rho0 = prm.get_double("Density");
                const double E    = prm.get_double("Young's modulus");
                const double nu   = prm.get_double("Poisson's ratio");
                prm.leave_subsection();
                return std::make_unique<Elastic>(rho0, E, nu);
              }},
             {"JH-2",
              [](dealii::ParameterHandler &prm,
                 std::ostream             &log,
                 const bool own_tensile_failure) -> std::unique_ptr<Material> {
                JH2Constants k = parse_jh2(prm);
                check_jh2_constants(k, log);
                k.tensile_cutoff = own_tensile_failure;
                return std::make_unique<JH2>(k);
              }},
             {"K9",
              [](dealii::ParameterHandler &prm,
                 std::ostream &,
                 const bool own_tensile_failure) -> std::unique_ptr<Material> {
                // Its own tensile rule is its flaws (Material/K9/Flaws).
                prm.enter_subsection("Material");
                const MeasuredGlassConstants k = parse_measured_glass(prm);
                const FlawParameters f = parse_measured_glass_flaws(prm);
                prm.leave_subsection();
                auto glass = std::make_unique<MeasuredGlass>(k);
                if (!own_tensile_failure)
                  return glass;
                return std::make_unique<FlawDamage>(std::move(glass), f);
              }}};
        return models;
      }

      std::string
      model_names()
      {
        std::string names;
        for (const auto &r : registry())
          names += (names.empty() ? "" : "|") + std::string(r.name);
        return names;
      }

      template <class Entry>
      void
      MaterialEntries::entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Model",
              model,
              Selection(model_names()),
              "Material law of the SPH solid. elastic: linear hypoelastic "
              "(Jaumann rate), p = K (rho/rho0 - 1). JH-2: Johnson-Holmquist-2 "
              "with the paper's Table 1 (subsection JH-2; Density is shared). "
              "K9: the glass from measured K9 / N-BK7 properties (subsection "
              "K9 with its own density, moduli and flaws; Material/Density, "
              "Young's modulus, Poisson's ratio and, unless Tensile failure = "
              "flaws, Material/Flaws are not read; doc/glass.md).");
        entry("Tensile failure",
              tensile,
              Selection("model|flaws|none"),
              "How tension opens cracks. model: the model's own rule (JH-2: "
              "a point fails when the pressure reaches -T (1 - D); K9: its "
              "surface and volume flaws, subsection K9/Flaws; elastic: "
              "never). flaws: Weibull flaws with crack growth and a crack "
              "band dissipating G_c (subsection Flaws, doc/fracture.md); "
              "JH-2 keeps its strength, compressive damage and bulking. "
              "none: no tensile failure at all (the intact law alone).");
        entry("Density",
              density,
              Double(0),
              "Reference density rho0 (kg/m^3).");
        entry("Young's modulus", youngs, Double(0), "Young's modulus E (Pa).");
        entry("Poisson's ratio",
              poisson,
              Double(-1, 0.5),
              "Poisson's ratio nu (dimensionless, -1 < nu < 0.5).");
      }
    } // namespace



    void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Double;
      prm.enter_subsection("Material");
      MaterialEntries defaults;
      defaults.entries(EntryDeclarer(prm));
      prm.enter_subsection("JH-2");
      const JH2Constants k; // defaults: K9 glass, Cao et al. 2021, Table 1
      for (const auto &e : jh2_entries())
        prm.declare_entry(e.name,
                          format_number_exact(k.*e.member),
                          Double(e.min, e.max),
                          e.doc);
      prm.leave_subsection();
      declare_measured_glass_parameters(prm);
      declare_flaw_parameters(prm);
      prm.leave_subsection();
    }



    JH2Constants
    parse_jh2(dealii::ParameterHandler &prm)
    {
      JH2Constants k;
      prm.enter_subsection("Material");
      k.rho0 = prm.get_double("Density");
      prm.enter_subsection("JH-2");
      for (const auto &e : jh2_entries())
        k.*e.member = prm.get_double(e.name);
      prm.leave_subsection();
      prm.leave_subsection();
      return k;
    }



    std::unique_ptr<Material>
    create(dealii::ParameterHandler &prm, std::ostream &log)
    {
      prm.enter_subsection("Material");
      const std::string    model   = prm.get("Model");
      const std::string    tensile = prm.get("Tensile failure");
      const bool           flaws   = tensile == "flaws";
      const FlawParameters fk
        = flaws ? parse_flaw_parameters(prm) : FlawParameters();
      prm.leave_subsection();
      for (const auto &r : registry())
        if (model == r.name)
          {
            // Under the flaw model the intact law keeps no tensile rule.
            std::unique_ptr<Material> m
              = r.create(prm, log, tensile == "model");
            if (!flaws)
              return m;
            return std::make_unique<FlawDamage>(std::move(m), fk);
          }
      throw InputError("unknown Material/Model '" + model
                       + "'; allowed: " + model_names() + ".");
    }
  } // namespace material
} // namespace crater
