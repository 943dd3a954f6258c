#ifndef crater_fem_impactor_body_h
#define crater_fem_impactor_body_h

// The inside of fem::Impactor, shared by its source files only (it pulls in
// deal.II's FE headers; nothing outside source/fem includes it):
// - ImpactorBody: the mesh, the FE space with its lumped masses and
//   constraints, the internal force and the contact surface, common to both
//   kinds of impactor;
// - Motion: how the body moves, DeformableMotion (every node, elastic
//   forces) or RigidMotion (translation and rotation of the whole body).

#include <crater/fem/impactor.h>
#include <crater/fem/shape.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <vector>

namespace crater
{
  class Checkpoint;
  namespace fem
  {
    /** Mesh, FE space, masses, internal force and contact surface. */
    template <int dim>
    class ImpactorBody
    {
    public:
      using VectorType = dealii::LinearAlgebra::distributed::Vector<double>;

      ImpactorParameters                     prm;
      dealii::Point<dim>                     centre0;
      std::vector<int>                       sym_axes;
      dealii::Triangulation<dim>             tria;
      std::unique_ptr<dealii::FESystem<dim>> fe;
      dealii::DoFHandler<dim>                dof;
      std::unique_ptr<dealii::MappingQ<dim>> mapping;
      dealii::AffineConstraints<double>      constraints;
      std::vector<dealii::Point<dim>>        X; //< support point of every dof
      // Nodal fields: displacement, velocity, acceleration, force (zero for
      // a rigid body, whose motion lives in RigidMotion), the lumped masses
      // (raw, condensed, inverse) and the last contact traction.
      VectorType u, v, a, f, m_raw, m_cond, m_inv, traction;
      // Support points: the dofs of their components, and the node of an
      // x-component dof.
      std::vector<std::array<unsigned int, dim>> nodes;
      std::vector<unsigned int>                  node_of_xdof;
      std::vector<bool>                          free_dof;
      double lambda = 0, mu = 0, total_mass = 0, h_min = 0;
      /** The meridian half-disc of a sphere about the y axis: 2 pi r in
       * every volume and surface weight, the hoop strain u_r / r. */
      bool axisymmetric = false;
      /** Half the innermost off-axis surface node's radius: the radius
       * contact_mass uses for nodes on the axis. */
      double axis_radius_floor = 0;

      // Per cell: dof of (base b, component c) at [b*dim+c]; per cell and
      // quadrature point: JxW and the reference gradients of the bases.
      unsigned int              n_base = 0, n_q = 0;
      std::vector<unsigned int> cell_dofs;
      std::vector<double>       JxW;    //< times 2 pi R (axisymmetric)
      std::vector<double>       values; //< shape values (axisymmetric hoop)
      std::vector<double> inv_radius;   //< 1 / R at each point (axisymmetric)
      std::vector<dealii::Tensor<1, dim>> grads;
      std::vector<double>                 cell_force; //< work buffer

      /** A polyhedron's shape (null for the sphere): the ball's mesh is
       * mapped onto it along the rays from its centre (MappingQCache). */
      std::unique_ptr<Shape> shape;
      /** Centre of mass and inertia tensor about it (kg m^2) of the whole
       * body in its reference position: closed forms for the sphere, the
       * mesh's quadrature for a polyhedron (products of inertia across a
       * symmetry plane, which the mirror image cancels, are zero). */
      sph::Vec<dim>   mass_centre;
      Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();

      ContactSurface<dim>        surf;
      std::vector<unsigned int>  surf_node; //< node of each surface node
      std::vector<sph::Vec<dim>> surf_X;    //< reference positions

      /** The sphere cut by the symmetry planes, refined toward the contact
       * (impactor_mesh.cc). */
      void
      build_mesh(const sph::Vec<dim> &contact_point,
                 double               element_size,
                 double               radius_refine);
      /** FE space, constraints, lumped masses, quadrature data. */
      void
      setup_fe();
      /** The ball's mesh turns with a polyhedron without symmetry planes
       * (its cells then follow a cube's edges at any orientation); with
       * symmetry planes it keeps their axes. */
      Eigen::Matrix3d
      mesh_rotation() const;
      /** mass_centre and inertia (setup_fe). */
      void
      compute_inertia();
      /** Angular velocity of angular momentum @p L about the mass centre
       * for the body turned by @p Q from its reference position. */
      Eigen::Vector3d
      angular_velocity(const Eigen::Vector3d &L,
                       const Eigen::Matrix3d &Q) const;
      /** The contact surface: nodes and faces on the sphere
       * (contact_surface.cc). */
      void
      setup_surface();
      /** Internal force -K(u) (or -K u when @p linear) into @p out, raw. */
      void
      internal_force(const VectorType &disp, VectorType &out, bool linear);
      double
      strain_energy_and_stress(double &max_vm) const;
      /** The lumped masses m_raw (setup_fe). */
      void
      lump_masses();
      /** Move constrained entries onto the dofs they depend on. */
      void
      condense(VectorType &vec) const;
      /** Zero the rotation components that the symmetry planes forbid. */
      void
      project_rotation(Eigen::Vector3d &w) const;
      /**
       * The mass a contact spring of per-length stiffness k sees at surface
       * node @p k of mass @p m: m itself, or per unit of circumference
       * (axisymmetric: m / (2 pi r), r floored at half the innermost
       * off-axis node's radius).
       */
      double
      contact_mass(unsigned int k, double m) const;
      /** The surface nodes' traction for output, from surf.f. */
      void
      record_traction();

      sph::Vec<dim>
      to_vec(const dealii::Point<dim> &p) const
      {
        sph::Vec<dim> r;
        for (int d = 0; d < dim; ++d)
          r[d] = p[d];
        return r;
      }
      Eigen::Vector3d
      to3(const sph::Vec<dim> &x) const
      {
        Eigen::Vector3d r = Eigen::Vector3d::Zero();
        for (int d = 0; d < dim; ++d)
          r[d] = x[d];
        return r;
      }
    };



    /** How the body moves: one implementation per kind of impactor. */
    template <int dim>
    class Motion
    {
    public:
      using VectorType = typename ImpactorBody<dim>::VectorType;

      explicit Motion(ImpactorBody<dim> &body)
        : body(body)
      {}
      virtual ~Motion() = default;

      /** Uniform initial @p velocity of the sphere centred at @p centre. */
      virtual void
      start(const sph::Vec<dim> &centre, const sph::Vec<dim> &velocity)
        = 0;
      virtual void
      set_angular_velocity(const Eigen::Vector3d &omega)
        = 0;
      /**
       * Start anew (a stream's next impact): the body as built, moved
       * rigidly by @p shift, unstrained and without spin, moving at the
       * uniform @p velocity.
       */
      virtual void
      place(const sph::Vec<dim> &shift, const sph::Vec<dim> &velocity)
        = 0;
      virtual double
      critical_time_step() const = 0;
      virtual double
      min_surface_node_mass() const = 0;
      virtual void
      half_kick(double dt)
        = 0;
      /** x += dt v, and the surface follows. */
      virtual void
      drift(double dt)
        = 0;
      /** Accelerations from the internal forces and body.surf.f. */
      virtual void
      compute_acceleration()
        = 0;
      virtual ImpactorState<dim>
      state(bool with_stress) const = 0;
      /** Nodal displacement and velocity for output. */
      virtual void
      nodal_motion(VectorType &disp, VectorType &vel) const = 0;
      /** The Lame constants of the output's stress (0 for a rigid body). */
      virtual std::pair<double, double>
      output_lame_constants() const = 0;
      /** State of the motion beyond the body's vectors (resumed runs). */
      virtual void
      save(Checkpoint & /*file*/) const
      {}
      virtual void
      load(const Checkpoint & /*file*/)
      {}

    protected:
      ImpactorBody<dim> &body;
    };



    /** Every node moves: total-Lagrangian St. Venant-Kirchhoff elasticity. */
    template <int dim>
    class DeformableMotion : public Motion<dim>
    {
    public:
      using typename Motion<dim>::VectorType;
      using Motion<dim>::Motion;

      void
      start(const sph::Vec<dim> &centre,
            const sph::Vec<dim> &velocity) override;
      void
      set_angular_velocity(const Eigen::Vector3d &omega) override;
      void
      place(const sph::Vec<dim> &shift, const sph::Vec<dim> &velocity) override;
      double
      critical_time_step() const override;
      double
      min_surface_node_mass() const override;
      void
      half_kick(double dt) override;
      void
      drift(double dt) override;
      void
      compute_acceleration() override;
      ImpactorState<dim>
      state(bool with_stress) const override;
      void
      nodal_motion(VectorType &disp, VectorType &vel) const override;
      std::pair<double, double>
      output_lame_constants() const override
      {
        return {this->body.lambda, this->body.mu};
      }

    private:
      void
                    update_surface();
      sph::Vec<dim> c, V; //< initial centre and velocity (symmetry-projected)
    };



    /** The surface moves as one body: translation and rotation. */
    template <int dim>
    class RigidMotion : public Motion<dim>
    {
    public:
      using typename Motion<dim>::VectorType;
      using Motion<dim>::Motion;

      void
      start(const sph::Vec<dim> &centre,
            const sph::Vec<dim> &velocity) override;
      void
      set_angular_velocity(const Eigen::Vector3d &omega) override;
      void
      place(const sph::Vec<dim> &shift, const sph::Vec<dim> &velocity) override;
      double
      critical_time_step() const override;
      double
      min_surface_node_mass() const override;
      void
      half_kick(double dt) override;
      void
      drift(double dt) override;
      void
      compute_acceleration() override;
      ImpactorState<dim>
      state(bool with_stress) const override;
      void
      nodal_motion(VectorType &disp, VectorType &vel) const override;
      std::pair<double, double>
      output_lame_constants() const override
      {
        return {0.0, 0.0};
      }
      void
      save(Checkpoint &file) const override;
      void
      load(const Checkpoint &file) override;

    private:
      void
      update_surface();
      /** Mirror symmetry keeps v.n = 0 and only rotation about n. */
      void
      project();

      // Centre, velocity, acceleration, rotation, angular velocity and
      // acceleration (3D vectors also in 2D, where only z is used).
      sph::Vec<dim>   c, V, A;
      Eigen::Matrix3d Q     = Eigen::Matrix3d::Identity();
      Eigen::Vector3d omega = Eigen::Vector3d::Zero(),
                      alpha = Eigen::Vector3d::Zero();
      double inertia        = 0;
      /** A polyhedron's inertia is a tensor: its motion keeps the angular
       * momentum L (world frame) and the torque tau, and turns by the
       * implicit midpoint rule on the body-frame momentum with a Cayley
       * rotation, which keeps L and the rotational energy exactly in free
       * flight. The sphere keeps omega (exact: its omega is constant). */
      bool            isotropic = true;
      Eigen::Vector3d L         = Eigen::Vector3d::Zero(),
                      tau       = Eigen::Vector3d::Zero();
      /** omega from L and Q. */
      void
      update_omega();
    };
  } // namespace fem
} // namespace crater

#endif
