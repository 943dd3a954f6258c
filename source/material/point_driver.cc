#include <crater/base/input.h>
#include <crater/base/output_files.h>
#include <crater/base/parameters.h>
#include <crater/base/summary.h>
#include <crater/base/time_series.h>
#include <crater/material/material.h>
#include <crater/material/point_driver.h>

#include <deal.II/base/parameter_handler.h>

#include <Eigen/Core>
#include <Eigen/LU>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>

namespace crater
{
  namespace material
  {
    void
    declare_point_driver_parameters(dealii::ParameterHandler &prm)
    {
      declare_parameters(prm);
      declare_point_path_parameters(prm);
    }



    namespace
    {
      /** The entries of the Material point subsection. */
      struct PathParameters
      {
        std::string  path = "uniaxial strain", sequence, directory;
        double       peak = 0.1, rate = 1;
        double       volume = 1e-18; //< m^3
        double       area   = 0;     //< m^2
        bool         unload = false;
        unsigned int steps  = 10000;

        PathParameters()
          : directory("output/material_point")
        {}

        /** Every entry once: name, member (its default), pattern, doc. */
        template <class Entry>
        void
        entries(Entry &&entry)
        {
          using namespace dealii::Patterns;
          entry("Path",
                path,
                Selection("uniaxial strain|hydrostatic|pure shear|sequence"),
                "Strain path from the undeformed state. uniaxial strain: F_xx "
                "= 1 - e; hydrostatic: F = (1 - e) I; pure shear: isochoric, "
                "F_xx = 1 + e, F_yy = 1/(1 + e); sequence: the states of "
                "'Sequence', visited in order with F linear in time.");
          entry("Peak strain",
                peak,
                Double(-0.5, 0.5),
                "The strain e at the end of the loading segment "
                "(dimensionless); uniaxial and hydrostatic: compression "
                "positive.");
          entry("Unload",
                unload,
                Bool(),
                "After the peak, return along the same line to zero strain "
                "(not for 'sequence').");
          entry("Sequence",
                sequence,
                Anything(),
                "For Path = sequence: states separated by ';', each six "
                "displacement-gradient components 'xx, yy, zz, xy, yz, xz' of "
                "F = I + eps (tension positive, dimensionless, symmetric); the "
                "path starts at F = I.");
          entry("Strain rate",
                rate,
                Double(0),
                "Rate of the largest component of F along each segment (1/s). "
                "With JH-2 the rate factor uses the equivalent rate sqrt(2/3 "
                "D:D): 0.816 times this for uniaxial strain.");
          entry("Point volume",
                volume,
                Double(0),
                "Volume of the point (m^3): a flaw model draws its flaws for "
                "it and takes its cube root as the crack band width.");
          entry("Point surface area",
                area,
                Double(0),
                "Free surface the point carries (m^2): a flaw model with "
                "surface flaws draws them on it. 0: an interior point.");
          entry("Steps per segment",
                steps,
                Integer(1, 100000000),
                "Equal strain increments per segment of the path.");
          entry("Output directory",
                directory,
                Anything(),
                "Where point.csv and summary.json go; --output overrides it.");
        }
      };
    } // namespace



    void
    declare_point_path_parameters(dealii::ParameterHandler &prm)
    {
      declare_entries<PathParameters>(prm, "Material point");
    }



    namespace
    {
      using Strain = Eigen::Matrix3d;

      Strain
      from_components(const std::vector<double> &c)
      {
        Strain e;
        e << c[0], c[3], c[5], c[3], c[1], c[4], c[5], c[4], c[2];
        return e;
      }

      double
      equivalent(const Eigen::Matrix3d &S)
      {
        return std::sqrt(1.5 * S.cwiseProduct(S).sum());
      }

      /** The largest strain component a path may reach (dimensionless). */
      constexpr double max_strain_component = 2;

      /**
       * The corners of the path as deformation gradients F (between two
       * corners F varies linearly in time), checked.
       */
      std::vector<Strain>
      path_corners(const std::string &path,
                   const double       peak,
                   const bool         unload,
                   const std::string &seq)
      {
        std::vector<Strain> corners{Strain::Identity()};
        if (path == "sequence")
          {
            require(!unload,
                    "Material point/Unload",
                    "true",
                    "a sequence gives its unloading points itself");
            const auto states = split_list(seq, ';');
            require(!states.empty(),
                    "Material point/Sequence",
                    seq,
                    "Path = sequence needs at least one strain state");
            for (const auto &st : states)
              corners.push_back(
                Strain::Identity()
                + from_components(
                  parse_components(st, 6, "Material point/Sequence")));
          }
        else
          {
            require(peak != 0,
                    "Material point/Peak strain",
                    "0",
                    "the path would not move");
            Strain F = Strain::Identity();
            if (path == "uniaxial strain")
              F(0, 0) = 1 - peak;
            else if (path == "hydrostatic")
              F *= 1 - peak;
            else
              {
                // Isochoric pure shear: x stretched by 1 + e, y by 1/(1 + e).
                F(0, 0) = 1 + peak;
                F(1, 1) = 1 / (1 + peak);
              }
            corners.push_back(F);
            if (unload)
              corners.push_back(Strain::Identity());
          }
        const std::string entry
          = "Material point/"
            + std::string(path == "sequence" ? "Sequence" : "Peak strain");
        const std::string value
          = path == "sequence" ? seq : format_number(peak);
        for (std::size_t k = 1; k < corners.size(); ++k)
          {
            // A strain of order one is already far beyond glass's range;
            // 1e300 would overflow the stress to inf in the first step.
            const double largest
              = (corners[k] - Strain::Identity()).cwiseAbs().maxCoeff();
            require(largest <= max_strain_component,
                    entry,
                    value,
                    "state " + std::to_string(k) + " has a component of "
                      + format_number(largest)
                      + ": each strain component must lie within +-"
                      + format_number(max_strain_component));
            const double J = corners[k].determinant();
            require(J > 0.1 && J < 10,
                    entry,
                    value,
                    "state " + std::to_string(k) + " has the volume ratio "
                      + "det(I + eps) = " + format_number(J)
                      + ": it must lie between 0.1 and 10");
            // F is linear between corners, its determinant a cubic: it
            // may dip between two sound corners (-1.2, -2, 0, ... reaches
            // det < 0 half-way). Sampled finely enough for a cubic.
            double J_min = J;
            for (int q = 1; q < 256; ++q)
              J_min = std::min(J_min,
                               (corners[k - 1]
                                + (q / 256.0) * (corners[k] - corners[k - 1]))
                                 .determinant());
            require(J_min > 0.1,
                    entry,
                    value,
                    "the volume ratio det(I + eps) falls to "
                      + format_number(J_min) + " on the way to state "
                      + std::to_string(k)
                      + " (F is linear between states): it must stay above "
                        "0.1; add a state between them");
            require((corners[k] - corners[k - 1]).cwiseAbs().maxCoeff() > 0,
                    "Material point/Sequence",
                    seq,
                    "two consecutive strain states are equal");
          }
        return corners;
      }

      /** One row of point.csv. */
      void
      add_row(TimeSeries        &csv,
              const unsigned int n,
              const double       t,
              const Strain      &F,
              const double       mu,
              const PointState  &s)
      {
        csv.add("step", static_cast<long long>(n));
        csv.add("time_s", t);
        csv.add("strain_xx", F(0, 0) - 1);
        csv.add("strain_yy", F(1, 1) - 1);
        csv.add("strain_zz", F(2, 2) - 1);
        csv.add("strain_xy", F(0, 1));
        csv.add("mu", mu);
        csv.add("pressure_Pa", s.pressure);
        csv.add("equivalent_stress_Pa", equivalent(s.S));
        csv.add("axial_stress_Pa", -(s.S(0, 0) - s.pressure));
        csv.add("shear_stress_xy_Pa", s.S(0, 1));
        csv.add("damage", s.damage);
        csv.add("tensile_damage", s.tensile_damage);
        csv.add("plastic_strain", s.plastic_strain);
        csv.add("bulking_pressure_Pa", s.bulking_pressure);
        csv.end_row();
      }
    } // namespace



    Summary
    run_point_driver(dealii::ParameterHandler &prm,
                     std::ostream             &log,
                     const bool                quiet,
                     const bool                check_only)
    {
      const auto     model = create(prm, log);
      PathParameters entries;
      read_entries(prm, "Material point", entries);
      const std::string &path = entries.path, &seq = entries.sequence,
                        &dir  = entries.directory;
      const double       peak = entries.peak, rate = entries.rate;
      const bool         unload = entries.unload;
      const unsigned int steps  = entries.steps;
      require_positive(rate, "Material point/Strain rate");
      require(!dir.empty(),
              "Material point/Output directory",
              dir,
              "it must name a directory");

      const std::vector<Strain> corners = path_corners(path, peak, unload, seq);
      require_positive(entries.volume, "Material point/Point volume");
      if (check_only)
        {
          std::size_t n_steps = (corners.size() - 1) * std::size_t(steps);
          log << "crater: material point, " << model->name() << ", path '"
              << path << "', " << n_steps
              << " steps\ncrater: the input is valid; nothing was written.\n";
          Summary plan;
          plan.set("status", "checked");
          return plan;
        }

      prepare_output_directory(dir, "Material point/Output directory");
      TimeSeries csv(dir + "/point.csv");

      const double rho0 = model->reference_density();
      PointState   s;
      Strain       F = Strain::Identity();
      double       t = 0;
      unsigned int n = 0;
      Summary      summary;
      bool         yielded = false, failed = false;
      double       max_p = 0, min_p = 0, max_seq = 0, max_axial = 0;
      const auto   row
        = [&](const double rho) { add_row(csv, n, t, F, rho / rho0 - 1, s); };
      s.length             = std::cbrt(entries.volume);
      s.surface_per_volume = entries.area / entries.volume;
      model->initialise_point(s, entries.volume, 0);
      model->update(s, Strain::Zero(), rho0, 0.0);
      row(rho0);
      std::string failure; // why the path stopped early ("" if it did not)
      for (std::size_t k = 1; k < corners.size() && failure.empty(); ++k)
        {
          const Strain dF = (corners[k] - corners[k - 1]) / double(steps);
          const double dt = dF.cwiseAbs().maxCoeff() / rate;
          for (unsigned int i = 0; i < steps; ++i)
            {
              Strain F_new = corners[k - 1] + double(i + 1) * dF;
              if (path == "pure shear")
                F_new(1, 1) = 1 / F_new(0, 0); // isochoric all the way
              // Velocity gradient L = dF/dt F^-1 at the middle of the step,
              // the density from the volume ratio at its end.
              const Strain L
                = ((F_new - F) / dt) * (0.5 * (F + F_new)).inverse();
              F = F_new;
              t += dt;
              ++n;
              const double rho = rho0 / F.determinant();
              model->update(s, L, rho, dt);
              row(rho);
              if (!std::isfinite(s.pressure) || !std::isfinite(s.S.sum())
                  || !std::isfinite(s.damage))
                {
                  failure = "step " + std::to_string(n)
                            + ": the stress turned non-finite (pressure "
                            + format_number(s.pressure)
                            + " Pa, equivalent stress "
                            + format_number(equivalent(s.S)) + " Pa)";
                  break;
                }
              const double mu    = rho / rho0 - 1;
              const double axial = s.pressure - s.S(0, 0);
              max_p              = std::max(max_p, s.pressure);
              min_p              = std::min(min_p, s.pressure);
              max_seq            = std::max(max_seq, equivalent(s.S));
              max_axial          = std::max(max_axial, axial);
              if (!yielded && s.plastic_strain > 0)
                {
                  // The first plastic step ends on the yield surface: its
                  // stress is the onset stress to within one increment.
                  yielded = true;
                  summary.set("yield_onset_mu", mu);
                  summary.set("yield_onset_pressure_Pa", s.pressure);
                  summary.set("yield_onset_equivalent_stress_Pa",
                              equivalent(s.S));
                  summary.set("yield_onset_axial_stress_Pa", axial);
                  summary.set("yield_onset_strain_xx", F(0, 0) - 1);
                }
              if (!failed && s.damage >= 1)
                {
                  failed = true;
                  summary.set("failure_mu", mu);
                  summary.set("failure_pressure_Pa", s.pressure);
                  summary.set("failure_plastic_strain", s.plastic_strain);
                }
            }
        }
      const double rho = rho0 / F.determinant();
      summary.set("material", model->name());
      summary.set("path", path);
      summary.set("n_steps", static_cast<long long>(n));
      summary.set("yielded", yielded);
      summary.set("failed", failed);
      summary.set("max_pressure_Pa", max_p);
      summary.set("min_pressure_Pa", min_p);
      summary.set("max_equivalent_stress_Pa", max_seq);
      summary.set("max_axial_stress_Pa", max_axial);
      summary.set("final_mu", rho / rho0 - 1);
      summary.set("final_pressure_Pa", s.pressure);
      summary.set("final_equivalent_stress_Pa", equivalent(s.S));
      summary.set("final_damage", s.damage);
      summary.set("final_plastic_strain", s.plastic_strain);
      summary.set("final_bulking_pressure_Pa", s.bulking_pressure);
      summary.set("output_directory", dir);
      summary.set("status", failure.empty() ? "completed" : "failed");
      if (!failure.empty())
        summary.set("status_reason", failure);
      csv.close();
      summary.write(dir + "/summary.json");
      if (!failure.empty())
        throw RunFailed(failure
                        + "; point.csv and summary.json (status "
                          "failed) are in "
                        + dir);
      if (!quiet)
        {
          log << "crater: material point, " << model->name() << ", path '"
              << path << "', " << n << " steps\nResults:\n";
          for (const auto &[key, v] : summary.entries())
            {
              log << "  " << std::left << std::setw(36) << key << std::right;
              std::visit([&](const auto &x) { log << x; }, v);
              log << "\n";
            }
          log << "Files: " << dir << "/point.csv, " << dir << "/summary.json\n";
        }
      return summary;
    }



    Summary
    run_point_file(
      const std::string                                      &file,
      const std::vector<std::pair<std::string, std::string>> &overrides,
      std::ostream                                           &log,
      const bool                                              quiet,
      const bool                                              check_only)
    {
      dealii::ParameterHandler prm;
      declare_point_driver_parameters(prm);
      read_parameters(prm, file, overrides);
      return run_point_driver(prm, log, quiet, check_only);
    }
  } // namespace material
} // namespace crater
