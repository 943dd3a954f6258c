#ifndef crater_fem_impactor_h
#define crater_fem_impactor_h

#include <crater/sph/particles.h>

#include <deal.II/base/patterns.h>

#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace crater
{
  class Checkpoint;
  namespace fem
  {
    class Shape;
    template <int dim>
    class ImpactorBody;
    template <int dim>
    class Motion;

    /** The entries of the Impactor subsection (SI units). */
    struct ImpactorParameters
    {
      std::string  type                 = "deformable"; //< or "rigid"
      bool         rigid                = false;        //< type == "rigid"
      std::string  geometry             = "sphere";
      double       diameter             = 12.8e-6;   //< m (equivalent volume)
      double       edge_radius          = 0;         //< m
      std::string  euler_angles         = "0, 0, 0"; //< deg, z-x-z
      bool         random_orientation   = false;
      unsigned int orientation_seed     = 1;
      unsigned int vertices             = 20;
      std::string  aspect_ratios        = "1, 1, 1";
      unsigned int shape_seed           = 1;
      std::string  mesh_file            = "";
      std::string  angular_velocity     = "0, 0, 0"; //< rad/s
      double       speed                = 50;        //< m/s
      double       angle                = 90;    //< deg from the glass surface
      double       density              = 3950;  //< kg/m^3
      double       youngs_modulus       = 350e9; //< Pa
      double       poisson_ratio        = 0.22;
      unsigned int degree               = 2;
      unsigned int global_refinements   = 1;
      unsigned int local_refinements    = 4;
      double       refinement_radius    = 0; //< m; 0: automatic
      double       contact_element_size = 0; //< in SPH spacings; 0: degree
      double       time_step_safety     = 0.8;

      /** The Impactor subsection, declared and read from entries() alone. */
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** Every entry once: name, member (its default), pattern, doc. */
      template <class Entry>
      void
      entries(Entry &&entry)
      {
        using namespace dealii::Patterns;
        entry("Type",
              type,
              Selection("deformable|rigid"),
              "deformable: deal.II finite-element elastic sphere; rigid: the "
              "same surface moving as one rigid body.");
        entry("Geometry",
              geometry,
              Selection("sphere|cube|tetrahedron|octahedron|random polyhedron|"
                        "mesh file"),
              "The abrasive's shape. A polyhedron's edges and corners are "
              "rounded by Edge radius; it runs in 3D, without symmetry planes "
              "unless its orientation is mirror-symmetric about them.");
        entry("Diameter",
              diameter,
              Double(0),
              "Sphere diameter; for another geometry the diameter of the "
              "sphere of the same volume, so the same mass and impact energy "
              "(m). summary.json gives the circumscribed, inscribed and "
              "sieve sizes beside it.");
        entry("Edge radius",
              edge_radius,
              Double(0),
              "Radius r_e of a polyhedron's rounded edges and corners (m): "
              "the shape is its core polyhedron swept by a ball of r_e; at "
              "Diameter/2 it is the sphere. Below the contact element size "
              "the mesh's own faceting is the rounding.");
        entry("Euler angles",
              euler_angles,
              List(Double(), 3, 3),
              "Orientation of a polyhedron: z-x-z Euler angles (deg) turning "
              "its reference position (cube faces and octahedron vertices "
              "on the axes, a tetrahedron vertex toward (1,1,1)).");
        entry("Random orientation",
              random_orientation,
              Bool(),
              "true: a rotation drawn uniformly from Orientation seed "
              "instead of Euler angles.");
        entry("Orientation seed",
              orientation_seed,
              Integer(0),
              "Seed of the uniform random rotation.");
        entry("Random polyhedron vertices",
              vertices,
              Integer(4, 200),
              "Points drawn on the ellipsoid whose convex hull is the random "
              "polyhedron.");
        entry("Random polyhedron aspect ratios",
              aspect_ratios,
              List(Double(0), 3, 3),
              "Semi-axes of that ellipsoid along x, y, z (only their ratios "
              "count: the size is Diameter).");
        entry("Random polyhedron seed",
              shape_seed,
              Integer(0),
              "Seed of the random polyhedron's points.");
        entry("Mesh file",
              mesh_file,
              Anything(),
              "Geometry = mesh file: a gmsh .msh (volume or surface mesh), "
              "STL or OBJ file (path from the working directory). The "
              "impactor is its convex hull, scaled to Diameter (the file's "
              "units do not count), oriented and rounded as the other "
              "polyhedra; at most 1000 distinct surface vertices.");
        entry("Angular velocity",
              angular_velocity,
              List(Double(), 3, 3),
              "Initial spin of the impactor about its centre of mass (rad/s; "
              "x, y, z).");
        entry("Speed", speed, Double(0), "Impact speed (m/s).");
        entry("Angle",
              angle,
              Double(0, 90),
              "Angle between the velocity and the glass surface (deg); 90 is "
              "a normal impact.");
        entry("Density", density, Double(0), "Alumina: kg/m^3.");
        entry("Young's modulus",
              youngs_modulus,
              Double(0),
              "Alumina: Young's modulus of the deformable impactor (Pa).");
        entry("Poisson's ratio",
              poisson_ratio,
              Double(-1, 0.5),
              "Alumina: Poisson's ratio (dimensionless, below 0.5).");
        entry("Element degree",
              degree,
              Integer(1, 2),
              "Polynomial degree p of FE_Q(p) and MappingQ(p): 2 gives curved "
              "faces; 1 gives equal corner masses.");
        entry("Global refinements",
              global_refinements,
              Integer(0, 6),
              "Uniform refinements of the coarse ball (8 cells per octant in "
              "3D, 3 per quadrant in 2D).");
        entry("Local refinements",
              local_refinements,
              Integer(0, 12),
              "Most refinements toward the first-contact point; they stop "
              "once the cells there reach the element size the scene asks for "
              "(degree x SPH spacing).");
        entry("Contact element size",
              contact_element_size,
              Double(0),
              "Element edge wanted at the contact, in SPH spacings; 0 takes "
              "the element degree (nodes about one spacing apart).");
        entry("Refinement radius",
              refinement_radius,
              Double(0),
              "Cells closer than this to the first-contact point are refined "
              "(m); 0 lets the scene choose (about twice the expected contact "
              "radius).");
        entry("Time step safety",
              time_step_safety,
              Double(0, 1),
              "The impactor's step candidate is this times 2/omega_max of the "
              "lumped-mass FE system.");
      }
    };

    /**
     * The master surface of the contact: the impactor's boundary faces that
     * lie on the sphere (not the symmetry cuts), as nodes (the support points
     * of the degree-p element, so the faces are curved) and faces listing
     * their nodes in the order of FE_Q<dim-1>(p). Positions and velocities
     * are current; the contact adds its reactions to f.
     */
    template <int dim>
    struct ContactSurface
    {
      unsigned int               degree         = 1;
      unsigned int               nodes_per_face = 0;
      std::vector<sph::Vec<dim>> x, v, f;
      std::vector<double>        area;       //< lumped reference area
      std::vector<unsigned int>  face_nodes; //< n_faces * nodes_per_face
      std::vector<double>        face_sign;  //< +1: parametric normal out
      /** A polyhedron's faces meet at edges (up to 90 deg and more between
       * their normals): the contact measures the gap as the distance to
       * the closest point, not along that face's normal, which beyond a
       * face's rim reads a particle below the body as touching its side. */
      bool sharp_edges = false;
      unsigned int
      n_faces() const
      {
        return face_sign.size();
      }
      /**
       * Shape values (N) and parametric derivatives (dN, (dim-1) per node) of
       * the face interpolation at @p xi in [0,1]^(dim-1).
       */
      void
      shape(const double *xi, double *N, double *dN) const;
    };

    /** Figures of the impactor for the time series and the summary. */
    template <int dim>
    struct ImpactorState
    {
      double kinetic_energy = 0; //< J
      double spin_energy    = 0; //< J, 1/2 L . omega
      /** About the centre of mass (kg m^2/s). */
      Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();
      double          strain_energy    = 0; //< J
      sph::Vec<dim>   velocity;             //< of the centre of mass (m/s)
      sph::Vec<dim>   centre;               //< the sphere's centre (m)
      Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero(); //< rad/s
      sph::Vec<dim>   momentum;                                   //< kg m/s
      double          max_von_mises = 0;                          //< Pa
    };

    /**
     * The alumina particle: a sphere (a disc in 2D plane strain) meshed with
     * deal.II, cut by the symmetry planes of the scene, either
     * - deformable: FE_Q(p) on Gauss-Lobatto points (diagonal mass, as in
     *   step-48), MappingQ(p) isoparametric geometry, total-Lagrangian
     *   St. Venant-Kirchhoff elasticity (exact under finite rotation),
     *   hanging-node and symmetry constraints; or
     * - rigid: the same surface moving as one body (translation and rotation
     *   of the sphere, mass and inertia of the modelled part).
     * Advanced by the same kick-drift-kick step as the SPH glass.
     */
    template <int dim>
    class Impactor
    {
    public:
      /**
       * @p centre of the sphere, initial @p velocity, @p symmetry_axes: the
       * axes whose coordinate planes through the centre cut the sphere,
       * @p contact_point: where the refinement goes, @p element_size: the
       * wanted element size there (m). @p axisymmetric (2D): the mesh is
       * the meridian half-disc x = r >= 0 of a sphere about the y axis
       * (symmetry_axes must be {0}); masses, forces and energies are the
       * whole sphere's.
       */
      Impactor(const ImpactorParameters &parameters,
               const sph::Vec<dim>      &centre,
               const sph::Vec<dim>      &velocity,
               const std::vector<int>   &symmetry_axes,
               const sph::Vec<dim>      &contact_point,
               double                    element_size,
               bool                      axisymmetric = false);
      ~Impactor();

      /** Set an initial rigid spin (rad/s; 2D uses the z component). */
      void
      set_angular_velocity(const Eigen::Vector3d &omega);

      /**
       * Start anew with the sphere's centre (the shape's reference point)
       * at @p centre, unstrained and without spin, moving at @p velocity:
       * a stream's next impact with the same body.
       */
      void
      place(const sph::Vec<dim> &centre, const sph::Vec<dim> &velocity);

      /** 2 / omega_max of the body (deformable; infinity when rigid) (s). */
      double
      critical_time_step() const;
      /** The smallest surface node mass (the contact's master mass) (kg). */
      double
      min_surface_node_mass() const;

      /** v += dt/2 a. */
      void
      half_kick(double dt);
      /** x += dt v, and the surface follows. */
      void
      drift(double dt);
      /**
       * Accelerations from the internal forces and the reactions in
       * surface().f (which are then cleared).
       */
      void
      compute_acceleration();

      ContactSurface<dim> &
      surface();
      const ContactSurface<dim> &
      surface() const;

      /** Energies, centre, velocities; the strain energy and stress sweep the
       * quadrature points and are skipped unless @p with_stress. */
      ImpactorState<dim>
      state(bool with_stress = true) const;
      bool
      is_rigid() const;
      /** Mass of the modelled part (kg). */
      double
      mass() const;
      double
      radius() const;
      /** A polyhedron's shape; nullptr for the sphere. */
      const Shape *
      shape() const;
      /** Inertia tensor of the modelled part about its centre of mass in
       * the reference position (kg m^2). */
      const Eigen::Matrix3d &
      inertia() const;
      /** Cells, degrees of freedom, surface faces and smallest cell (m). */
      std::string
      describe() const;
      double
      min_cell_size() const;

      /** The body's nodal vectors, its surface and its motion's state
       * (entries impactor/...), for a resumed run. */
      void
      save(Checkpoint &file) const;
      /** Back, into an impactor built from the same parameters. */
      void
      load(const Checkpoint &file);

      /** Write the mesh (displacement, velocity, stress, traction) to VTU. */
      void
      write_vtu(const std::string &file) const;

    private:
      // The mesh, FE space and contact surface, and how they move
      // (include/crater/fem/impactor_body.h).
      std::unique_ptr<ImpactorBody<dim>> body;
      std::unique_ptr<Motion<dim>>       motion;
    };
  } // namespace fem
} // namespace crater

#endif
