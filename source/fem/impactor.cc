#include <crater/base/checkpoint.h>
#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/fem/impactor_body.h>

#include <deal.II/base/parameter_handler.h>

#include <sstream>

namespace crater
{
  namespace fem
  {
    void
    ImpactorParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_entries<ImpactorParameters>(prm, "Impactor");
    }



    void
    ImpactorParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      read_entries(prm, "Impactor", *this);
      rigid = type == "rigid";
      // deal.II's geometry works with absolute tolerances: below a
      // nanometre its curved-manifold fits fail.
      require(diameter >= 1e-9,
              "Impactor/Diameter",
              format_number(diameter),
              "it must be at least 1e-9 m");
      require_positive(density, "Impactor/Density");
      require_positive(youngs_modulus, "Impactor/Young's modulus");
      // nu = 0.5 makes the bulk modulus, and with it the FE step, infinite.
      require(poisson_ratio > -1 && poisson_ratio < 0.5,
              "Impactor/Poisson's ratio",
              format_number(poisson_ratio),
              "it must lie strictly between -1 and 0.5 (at 0.5 the sphere is "
              "incompressible and its explicit step vanishes)");
      require(time_step_safety > 0,
              "Impactor/Time step safety",
              format_number(time_step_safety),
              "it must be in (0, 1]");
    }



    template <int dim>
    Impactor<dim>::Impactor(const ImpactorParameters &parameters,
                            const sph::Vec<dim>      &centre,
                            const sph::Vec<dim>      &velocity,
                            const std::vector<int>   &symmetry_axes,
                            const sph::Vec<dim>      &contact_point,
                            const double              element_size,
                            const bool                axisymmetric)
      : body(std::make_unique<ImpactorBody<dim>>())
    {
      auto &B = *body;
      AssertThrow(!axisymmetric
                    || (dim == 2 && symmetry_axes == std::vector<int>{0}),
                  dealii::ExcMessage("an axisymmetric impactor is the 2D "
                                     "half-disc cut by the axis x = 0"));
      B.prm          = parameters;
      B.sym_axes     = symmetry_axes;
      B.axisymmetric = axisymmetric;
      for (int d = 0; d < dim; ++d)
        B.centre0[d] = centre[d];
      const double R             = 0.5 * parameters.diameter;
      const double radius_refine = parameters.refinement_radius > 0 ?
                                     parameters.refinement_radius :
                                     0.3 * R;
      if (parameters.geometry != "sphere")
        {
          AssertThrow(dim == 3 && !axisymmetric,
                      dealii::ExcMessage("a polyhedral impactor is 3D"));
          B.shape = std::make_unique<Shape>(parameters);
          for (const int a : symmetry_axes)
            AssertThrow(B.shape->mirror_symmetric(a),
                        dealii::ExcMessage("the impactor's shape is not "
                                           "symmetric about a cut plane"));
        }
      B.build_mesh(contact_point, element_size, radius_refine);
      B.setup_fe();
      B.setup_surface();
      if (parameters.rigid)
        motion = std::make_unique<RigidMotion<dim>>(B);
      else
        motion = std::make_unique<DeformableMotion<dim>>(B);
      motion->start(B.mass_centre, velocity);
    }



    template <int dim>
    Impactor<dim>::~Impactor() = default;



    template <int dim>
    void
    Impactor<dim>::set_angular_velocity(const Eigen::Vector3d &omega)
    {
      motion->set_angular_velocity(omega);
    }



    template <int dim>
    void
    Impactor<dim>::place(const sph::Vec<dim> &centre,
                         const sph::Vec<dim> &velocity)
    {
      sph::Vec<dim> shift;
      for (int d = 0; d < dim; ++d)
        shift[d] = centre[d] - body->centre0[d];
      motion->place(shift, velocity);
    }



    template <int dim>
    double
    Impactor<dim>::critical_time_step() const
    {
      return motion->critical_time_step();
    }



    template <int dim>
    double
    Impactor<dim>::min_surface_node_mass() const
    {
      return motion->min_surface_node_mass();
    }



    template <int dim>
    void
    Impactor<dim>::half_kick(const double dt)
    {
      motion->half_kick(dt);
    }



    template <int dim>
    void
    Impactor<dim>::drift(const double dt)
    {
      motion->drift(dt);
    }



    template <int dim>
    void
    Impactor<dim>::compute_acceleration()
    {
      body->record_traction();
      motion->compute_acceleration();
      for (auto &x : body->surf.f)
        x.setZero();
    }



    template <int dim>
    ImpactorState<dim>
    Impactor<dim>::state(const bool with_stress) const
    {
      return motion->state(with_stress);
    }



    template <int dim>
    ContactSurface<dim> &
    Impactor<dim>::surface()
    {
      return body->surf;
    }
    template <int dim>
    const ContactSurface<dim> &
    Impactor<dim>::surface() const
    {
      return body->surf;
    }
    template <int dim>
    bool
    Impactor<dim>::is_rigid() const
    {
      return body->prm.rigid;
    }
    template <int dim>
    double
    Impactor<dim>::mass() const
    {
      return body->total_mass;
    }
    template <int dim>
    double
    Impactor<dim>::radius() const
    {
      return 0.5 * body->prm.diameter;
    }
    template <int dim>
    const Shape *
    Impactor<dim>::shape() const
    {
      return body->shape.get();
    }
    template <int dim>
    const Eigen::Matrix3d &
    Impactor<dim>::inertia() const
    {
      return body->inertia;
    }
    template <int dim>
    double
    Impactor<dim>::min_cell_size() const
    {
      return body->h_min;
    }



    template <int dim>
    std::string
    Impactor<dim>::describe() const
    {
      const auto        &B = *body;
      std::ostringstream o;
      o << (B.prm.rigid ? "rigid" : "deformable")
        << " impactor: " << B.tria.n_active_cells() << " cells of degree "
        << B.prm.degree << ", " << B.dof.n_dofs() << " dofs, "
        << B.surf.n_faces() << " contact faces, smallest cell " << B.h_min
        << " m, mass " << B.total_mass << " kg";
      return o.str();
    }

    namespace
    {
      template <typename VectorType>
      std::vector<double>
      values_of(const VectorType &v)
      {
        return std::vector<double>(v.begin(),
                                   v.begin() + v.locally_owned_size());
      }
      template <typename VectorType>
      void
      set_values(const Checkpoint &file, const std::string &name, VectorType &v)
      {
        file.get(name, v.begin(), v.locally_owned_size());
      }
    } // namespace



    template <int dim>
    void
    Impactor<dim>::save(Checkpoint &file) const
    {
      const ImpactorBody<dim> &B = *body;
      file.put("impactor/u", values_of(B.u));
      file.put("impactor/v", values_of(B.v));
      file.put("impactor/a", values_of(B.a));
      file.put("impactor/f", values_of(B.f));
      file.put("impactor/traction", values_of(B.traction));
      file.put("impactor/surface/x", B.surf.x);
      file.put("impactor/surface/v", B.surf.v);
      file.put("impactor/surface/f", B.surf.f);
      motion->save(file);
    }



    template <int dim>
    void
    Impactor<dim>::load(const Checkpoint &file)
    {
      ImpactorBody<dim> &B = *body;
      set_values(file, "impactor/u", B.u);
      set_values(file, "impactor/v", B.v);
      set_values(file, "impactor/a", B.a);
      set_values(file, "impactor/f", B.f);
      set_values(file, "impactor/traction", B.traction);
      file.get("impactor/surface/x", B.surf.x);
      file.get("impactor/surface/v", B.surf.v);
      file.get("impactor/surface/f", B.surf.f);
      motion->load(file);
    }



    template class Impactor<2>;
    template class Impactor<3>;
  } // namespace fem
} // namespace crater
