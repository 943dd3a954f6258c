#ifndef crater_material_point_driver_h
#define crater_material_point_driver_h

#include <crater/base/summary.h>

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace crater
{
  namespace material
  {
    /**
     * The material-point driver (`crater --material-point FILE.prm`): one
     * point of any material model driven through a prescribed strain path,
     * with no SPH around it, so a model's response can be checked against
     * closed-form values and plotted. The path prescribes the deformation
     * gradient F = I + eps (eps: displacement-gradient components, tension
     * positive), linear in time between corners; the point sees
     * L = dF/dt F^-1 and rho = rho0 / det F, the kinematics of an SPH
     * particle.
     * Subsections: Material (as in a simulation) and Material point.
     */
    void
    declare_point_driver_parameters(dealii::ParameterHandler &prm);

    /** Only the subsection Material point (for the parameter reference). */
    void
    declare_point_path_parameters(dealii::ParameterHandler &prm);

    /**
     * Run the path in @p prm (already read): writes point.csv and
     * summary.json into the output directory and returns the summary. Bad
     * input throws InputError before any file is written; @p check_only
     * stops after the checks (--check: nothing written). A state that turns
     * non-finite on the way throws RunFailed after writing what it has
     * (status failed).
     */
    Summary
    run_point_driver(dealii::ParameterHandler &prm,
                     std::ostream             &log,
                     bool                      quiet      = false,
                     bool                      check_only = false);

    /** Read @p file with @p overrides and run it (tests, scripts). */
    Summary
    run_point_file(
      const std::string                                      &file,
      const std::vector<std::pair<std::string, std::string>> &overrides,
      std::ostream                                           &log,
      bool                                                    quiet = false,
      bool check_only                                               = false);
  } // namespace material
} // namespace crater

#endif
