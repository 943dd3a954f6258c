#include <crater/base/input.h>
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
      using namespace dealii::Patterns;
      prm.enter_subsection("Impactor");
      prm.declare_entry("Type",
                        "deformable",
                        Selection("deformable|rigid"),
                        "deformable: deal.II finite-element elastic sphere; "
                        "rigid: the same surface moving as one rigid body.");
      prm.declare_entry("Diameter",
                        "12.8e-6",
                        Double(0),
                        "Sphere diameter (m).");
      prm.declare_entry("Speed", "50", Double(0), "Impact speed (m/s).");
      prm.declare_entry("Angle",
                        "90",
                        Double(0, 90),
                        "Angle between the velocity and the glass surface "
                        "(deg); 90 is a normal impact.");
      prm.declare_entry("Density", "3950", Double(0), "Alumina: kg/m^3.");
      prm.declare_entry("Young's modulus",
                        "350e9",
                        Double(0),
                        "Alumina: Young's modulus of the deformable impactor "
                        "(Pa).");
      prm.declare_entry("Poisson's ratio",
                        "0.22",
                        Double(-1, 0.5),
                        "Alumina: Poisson's ratio (dimensionless, below "
                        "0.5).");
      prm.declare_entry("Element degree",
                        "2",
                        Integer(1, 2),
                        "Polynomial degree p of FE_Q(p) and MappingQ(p): 2 "
                        "gives curved faces; 1 gives equal corner masses.");
      prm.declare_entry("Global refinements",
                        "1",
                        Integer(0, 6),
                        "Uniform refinements of the coarse ball (8 cells per "
                        "octant in 3D, 3 per quadrant in 2D).");
      prm.declare_entry("Local refinements",
                        "4",
                        Integer(0, 12),
                        "Most refinements toward the first-contact point; "
                        "they stop once the cells there reach the element "
                        "size the scene asks for (degree x SPH spacing).");
      prm.declare_entry("Contact element size",
                        "0",
                        Double(0),
                        "Element edge wanted at the contact, in SPH spacings; "
                        "0 takes the element degree (nodes about one spacing "
                        "apart).");
      prm.declare_entry("Refinement radius",
                        "0",
                        Double(0),
                        "Cells closer than this to the first-contact point are "
                        "refined (m); 0 lets the scene choose (about twice "
                        "the expected contact radius).");
      prm.declare_entry("Time step safety",
                        "0.8",
                        Double(0, 1),
                        "The impactor's step candidate is this times "
                        "2/omega_max of the lumped-mass FE system.");
      prm.leave_subsection();
    }



    void
    ImpactorParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Impactor");
      rigid                = prm.get("Type") == "rigid";
      diameter             = prm.get_double("Diameter");
      speed                = prm.get_double("Speed");
      angle                = prm.get_double("Angle");
      density              = prm.get_double("Density");
      youngs_modulus       = prm.get_double("Young's modulus");
      poisson_ratio        = prm.get_double("Poisson's ratio");
      degree               = prm.get_integer("Element degree");
      global_refinements   = prm.get_integer("Global refinements");
      local_refinements    = prm.get_integer("Local refinements");
      refinement_radius    = prm.get_double("Refinement radius");
      contact_element_size = prm.get_double("Contact element size");
      time_step_safety     = prm.get_double("Time step safety");
      prm.leave_subsection();
      require(diameter > 0,
              "Impactor/Diameter",
              format_number(diameter),
              "it must be positive");
      require(density > 0,
              "Impactor/Density",
              format_number(density),
              "it must be positive");
      require(youngs_modulus > 0,
              "Impactor/Young's modulus",
              format_number(youngs_modulus),
              "it must be positive");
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
                            const double              element_size)
      : body(std::make_unique<ImpactorBody<dim>>())
    {
      auto &B    = *body;
      B.prm      = parameters;
      B.sym_axes = symmetry_axes;
      for (int d = 0; d < dim; ++d)
        B.centre0[d] = centre[d];
      const double R             = 0.5 * parameters.diameter;
      const double radius_refine = parameters.refinement_radius > 0 ?
                                     parameters.refinement_radius :
                                     0.3 * R;
      B.build_mesh(contact_point, element_size, radius_refine);
      B.setup_fe();
      B.setup_surface();
      if (parameters.rigid)
        motion = std::make_unique<RigidMotion<dim>>(B);
      else
        motion = std::make_unique<DeformableMotion<dim>>(B);
      motion->start(centre, velocity);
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

    template class Impactor<2>;
    template class Impactor<3>;
  } // namespace fem
} // namespace crater
