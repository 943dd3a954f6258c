#include <crater/base/input.h>
#include <crater/fem/impactor.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace crater
{
  namespace fem
  {
    namespace
    {
      /** H = grad u at a quadrature point from the cell's nodal values
       * @p ue (node-major) and the reference shape gradients @p g. */
      template <int dim>
      sph::Mat<dim>
      displacement_gradient(const double                 *ue,
                            const dealii::Tensor<1, dim> *g,
                            const unsigned int            n_base)
      {
        sph::Mat<dim> H = sph::Mat<dim>::Zero();
        for (unsigned int b = 0; b < n_base; ++b)
          for (int i = 0; i < dim; ++i)
            for (int j = 0; j < dim; ++j)
              H(i, j) += ue[b * dim + i] * g[b][j];
        return H;
      }
    } // namespace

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
    void
    ContactSurface<dim>::shape(const double *xi, double *N, double *dN) const
    {
      // Lagrange polynomials on the Gauss-Lobatto nodes of [0,1] (p <= 2).
      const unsigned int n = degree + 1;
      double             l[dim - 1][3], dl[dim - 1][3];
      for (int d = 0; d < dim - 1; ++d)
        {
          const double t = xi[d];
          if (degree == 1)
            {
              l[d][0]  = 1 - t;
              l[d][1]  = t;
              dl[d][0] = -1;
              dl[d][1] = 1;
            }
          else
            {
              l[d][0]  = 2 * (t - 0.5) * (t - 1);
              l[d][1]  = -4 * t * (t - 1);
              l[d][2]  = 2 * t * (t - 0.5);
              dl[d][0] = 4 * t - 3;
              dl[d][1] = -8 * t + 4;
              dl[d][2] = 4 * t - 1;
            }
        }
      if constexpr (dim == 2)
        for (unsigned int i = 0; i < n; ++i)
          {
            N[i]  = l[0][i];
            dN[i] = dl[0][i];
          }
      else
        for (unsigned int j = 0; j < n; ++j)
          for (unsigned int i = 0; i < n; ++i)
            {
              const unsigned int k = i + n * j;
              N[k]                 = l[0][i] * l[1][j];
              dN[2 * k]            = dl[0][i] * l[1][j];
              dN[2 * k + 1]        = l[0][i] * dl[1][j];
            }
    }



    template <int dim>
    class Impactor<dim>::Implementation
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
      VectorType u, v, a, f, m_raw, m_cond, m_inv, traction;
      // Support points: the dofs of their components, and the node of an
      // x-component dof.
      std::vector<std::array<unsigned int, dim>> nodes;
      std::vector<unsigned int>                  node_of_xdof;
      std::vector<bool>                          free_dof;
      double lambda = 0, mu = 0, total_mass = 0, h_min = 0;

      // Per cell: dof of (base b, component c) at [b*dim+c]; per cell and
      // quadrature point: JxW and the reference gradients of the bases.
      unsigned int                        n_base = 0, n_q = 0;
      std::vector<unsigned int>           cell_dofs;
      std::vector<double>                 JxW;
      std::vector<dealii::Tensor<1, dim>> grads;
      std::vector<double>                 cell_force; //< work buffer

      ContactSurface<dim>        surf;
      std::vector<unsigned int>  surf_node; //< node of each surface node
      std::vector<sph::Vec<dim>> surf_X;    //< reference positions

      // Rigid motion: centre, velocity, rotation, angular velocity (3D
      // vectors also in 2D, where only z is used), accelerations.
      sph::Vec<dim>   c, V, A;
      Eigen::Matrix3d Q     = Eigen::Matrix3d::Identity();
      Eigen::Vector3d omega = Eigen::Vector3d::Zero(),
                      alpha = Eigen::Vector3d::Zero();
      double inertia        = 0;

      void
      build_mesh(const sph::Vec<dim> &contact_point,
                 double               element_size,
                 double               radius_refine);
      void
      setup_fe();
      void
      setup_surface();
      /** Internal force -K(u) (or -K u when @p linear) into @p out, raw. */
      void
      internal_force(const VectorType &disp, VectorType &out, bool linear);
      double
      strain_energy_and_stress(double &max_vm) const;
      void
      condense(VectorType &vec) const;
      void
      update_surface();
      void
      project_rigid();
      /** Zero the rotation components that the symmetry planes forbid. */
      void
      project_rotation(Eigen::Vector3d &w) const;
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



    template <int dim>
    void
    Impactor<dim>::Implementation::build_mesh(
      const sph::Vec<dim> &contact_point,
      const double         element_size,
      const double         radius_refine)
    {
      using namespace dealii;
      const double       R = 0.5 * prm.diameter;
      Triangulation<dim> full;
      GridGenerator::hyper_ball_balanced(full, centre0, R);
      std::set<typename Triangulation<dim>::active_cell_iterator> remove;
      for (const auto &cell : full.active_cell_iterators())
        for (const int a : sym_axes)
          if (cell->center()[a] < centre0[a])
            remove.insert(cell);
      GridGenerator::create_triangulation_with_removed_cells(full,
                                                             remove,
                                                             tria);
      // Manifolds: sphere faces (and their edges) spherical, cut planes
      // flat, cell interiors transfinite (as step-65).
      for (const auto &cell : tria.active_cell_iterators())
        cell->set_all_manifold_ids(1);
      std::vector<typename Triangulation<dim>::face_iterator> sphere_faces;
      for (const auto &cell : tria.active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              bool on_sphere = true;
              for (const unsigned int k : face->vertex_indices())
                on_sphere = on_sphere
                            && std::abs(face->vertex(k).distance(centre0) - R)
                                 < 1e-8 * R;
              if (on_sphere)
                {
                  face->set_boundary_id(0);
                  sphere_faces.push_back(face);
                  continue;
                }
              for (const int a : sym_axes)
                {
                  bool on_plane = true;
                  for (const unsigned int k : face->vertex_indices())
                    on_plane
                      = on_plane
                        && std::abs(face->vertex(k)[a] - centre0[a]) < 1e-8 * R;
                  if (on_plane)
                    {
                      face->set_boundary_id(1 + a);
                      face->set_all_manifold_ids(numbers::flat_manifold_id);
                    }
                }
            }
      for (auto &face : sphere_faces)
        face->set_all_manifold_ids(0);
      tria.set_manifold(0, SphericalManifold<dim>(centre0));
      TransfiniteInterpolationManifold<dim> tfi;
      tfi.initialize(tria);
      tria.set_manifold(1, tfi);

      tria.refine_global(prm.global_refinements);
      Point<dim> cp;
      for (int d = 0; d < dim; ++d)
        cp[d] = contact_point[d];
      for (unsigned int l = 0; l < prm.local_refinements; ++l)
        {
          bool any = false;
          for (const auto &cell : tria.active_cell_iterators())
            {
              const double size = cell->minimum_vertex_distance();
              const double dist
                = cell->center().distance(cp) - 0.5 * cell->diameter();
              if (dist < radius_refine && size > 1.4 * element_size)
                {
                  cell->set_refine_flag();
                  any = true;
                }
            }
          if (!any)
            break;
          tria.execute_coarsening_and_refinement();
        }
      h_min = std::numeric_limits<double>::max();
      for (const auto &cell : tria.active_cell_iterators())
        h_min = std::min(h_min, cell->minimum_vertex_distance());
    }



    template <int dim>
    void
    Impactor<dim>::Implementation::setup_fe()
    {
      using namespace dealii;
      const unsigned int p = prm.degree;
      fe = std::make_unique<FESystem<dim>>(FE_Q<dim>(QGaussLobatto<1>(p + 1)),
                                           dim);
      mapping = std::make_unique<MappingQ<dim>>(p);
      dof.reinit(tria);
      dof.distribute_dofs(*fe);
      constraints.clear();
      DoFTools::make_hanging_node_constraints(dof, constraints);
      for (const int axis : sym_axes)
        {
          ComponentMask mask(dim, false);
          mask.set(axis, true);
          DoFTools::make_zero_boundary_constraints(dof,
                                                   1 + axis,
                                                   constraints,
                                                   mask);
        }
      constraints.close();

      const unsigned int n = dof.n_dofs();
      X.resize(n);
      DoFTools::map_dofs_to_support_points(*mapping, dof, X);
      for (auto *vec : {&u, &v, &a, &f, &m_raw, &m_inv, &traction})
        vec->reinit(n);
      free_dof.assign(n, true);
      for (const auto &line : constraints.get_lines())
        free_dof[line.index] = false;

      const double E = prm.youngs_modulus, nu = prm.poisson_ratio;
      lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
      mu     = E / (2 * (1 + nu));
      // In 2D (plane strain) the 3D Lame constants act on the in-plane
      // strain.

      // Lumped mass on Gauss-Lobatto points.
      n_base = fe->base_element(0).n_dofs_per_cell();
      {
        QGaussLobatto<dim> qgl(p + 1);
        FEValues<dim> fv(*mapping, *fe, qgl, update_values | update_JxW_values);
        std::vector<types::global_dof_index> dofs(fe->n_dofs_per_cell());
        for (const auto &cell : dof.active_cell_iterators())
          {
            fv.reinit(cell);
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              {
                const unsigned int comp
                  = fe->system_to_component_index(i).first;
                double mi = 0;
                for (unsigned int q = 0; q < qgl.size(); ++q)
                  mi += prm.density * fv.shape_value_component(i, q, comp)
                        * fv.JxW(q);
                m_raw(dofs[i]) += mi;
              }
          }
      }
      // The support points as nodes: the dofs of their dim components.
      {
        std::vector<bool>                          seen(n, false);
        std::vector<types::global_dof_index>       dofs(fe->n_dofs_per_cell());
        std::vector<std::array<unsigned int, dim>> by_base(n_base);
        node_of_xdof.assign(n, numbers::invalid_unsigned_int);
        for (const auto &cell : dof.active_cell_iterators())
          {
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              {
                const auto [comp, b] = fe->system_to_component_index(i);
                by_base[b][comp]     = dofs[i];
              }
            for (const auto &bb : by_base)
              if (!seen[bb[0]])
                {
                  seen[bb[0]]         = true;
                  node_of_xdof[bb[0]] = nodes.size();
                  nodes.push_back(bb);
                }
          }
      }
      total_mass = 0;
      for (const auto &nd : nodes)
        total_mass += m_raw(nd[0]);
      m_cond = m_raw;
      condense(m_cond);
      for (unsigned int i = 0; i < n; ++i)
        m_inv(i) = free_dof[i] && m_cond(i) > 0 ? 1.0 / m_cond(i) : 0.0;

      // Quadrature data of the internal force.
      QGauss<dim>   qg(p + 1);
      FEValues<dim> fv(*mapping, *fe, qg, update_gradients | update_JxW_values);
      n_q                        = qg.size();
      const unsigned int n_cells = tria.n_active_cells();
      cell_dofs.resize(n_cells * n_base * dim);
      JxW.resize(n_cells * n_q);
      grads.resize(n_cells * n_q * n_base);
      cell_force.resize(n_cells * n_base * dim);
      std::vector<types::global_dof_index> dofs(fe->n_dofs_per_cell());
      unsigned int                         c_index = 0;
      for (const auto &cell : dof.active_cell_iterators())
        {
          fv.reinit(cell);
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            {
              const auto [comp, b] = fe->system_to_component_index(i);
              cell_dofs[(c_index * n_base + b) * dim + comp] = dofs[i];
              if (comp == 0)
                for (unsigned int q = 0; q < n_q; ++q)
                  grads[(c_index * n_q + q) * n_base + b]
                    = fv.shape_grad_component(i, q, 0);
            }
          for (unsigned int q = 0; q < n_q; ++q)
            JxW[c_index * n_q + q] = fv.JxW(q);
          ++c_index;
        }
    }



    template <int dim>
    void
    Impactor<dim>::Implementation::condense(VectorType &vec) const
    {
      // After close() every constraint refers to unconstrained dofs only.
      for (const auto &line : constraints.get_lines())
        {
          const double value = vec(line.index);
          for (const auto &[j, w] : line.entries)
            vec(j) += w * value;
          vec(line.index) = 0;
        }
    }



    template <int dim>
    void
    Impactor<dim>::Implementation::setup_surface()
    {
      using namespace dealii;
      const unsigned int p = prm.degree;
      surf.degree          = p;
      QGaussLobatto<dim - 1> qf(p + 1); // lexicographic, x fastest
      surf.nodes_per_face = qf.size();
      FEFaceValues<dim>                    fv(*mapping,
                           *fe,
                           qf,
                           update_quadrature_points | update_JxW_values
                             | update_normal_vectors);
      std::map<unsigned int, unsigned int> node_of_dof;
      std::vector<types::global_dof_index> face_dofs(fe->n_dofs_per_face());
      for (const auto &cell : dof.active_cell_iterators())
        for (const unsigned int fno : cell->face_indices())
          if (cell->face(fno)->at_boundary()
              && cell->face(fno)->boundary_id() == 0)
            {
              fv.reinit(cell, fno);
              cell->face(fno)->get_dof_indices(face_dofs);
              // x-component dofs of the face and their support points.
              std::vector<unsigned int> xdofs;
              for (unsigned int i = 0; i < face_dofs.size(); ++i)
                if (fe->face_system_to_component_index(i).first == 0)
                  xdofs.push_back(face_dofs[i]);
              AssertThrow(xdofs.size() == qf.size(),
                          ExcMessage("impactor face has an unexpected number "
                                     "of nodes"));
              for (unsigned int q = 0; q < qf.size(); ++q)
                {
                  // The support point at this Gauss-Lobatto point.
                  unsigned int best = 0;
                  double       d2   = std::numeric_limits<double>::max();
                  for (const unsigned int k : xdofs)
                    {
                      const double dd
                        = X[k].distance_square(fv.quadrature_point(q));
                      if (dd < d2)
                        {
                          d2   = dd;
                          best = k;
                        }
                    }
                  AssertThrow(d2 < 1e-16 * prm.diameter * prm.diameter,
                              ExcMessage("impactor face node not found"));
                  auto it = node_of_dof.find(best);
                  if (it == node_of_dof.end())
                    {
                      it = node_of_dof.emplace(best, surf_node.size()).first;
                      surf_node.push_back(node_of_xdof[best]);
                      surf_X.push_back(to_vec(X[best]));
                      surf.area.push_back(0);
                    }
                  surf.face_nodes.push_back(it->second);
                  surf.area[it->second] += fv.JxW(q);
                }
              // Orientation of the parametric normal against deal.II's
              // outward normal at the face centre.
              std::vector<double> N(qf.size()), dN(qf.size() * (dim - 1));
              double              xi[2] = {0.5, 0.5};
              surf.shape(xi, N.data(), dN.data());
              const unsigned int base = surf.face_nodes.size() - qf.size();
              sph::Vec<dim>      t[2];
              for (int d = 0; d < dim - 1; ++d)
                {
                  t[d].setZero();
                  for (unsigned int k = 0; k < qf.size(); ++k)
                    t[d] += dN[k * (dim - 1) + d]
                            * surf_X[surf.face_nodes[base + k]];
                }
              sph::Vec<dim> nrm;
              if constexpr (dim == 2)
                nrm = sph::Vec<dim>(t[0][1], -t[0][0]);
              else
                nrm = t[0].cross(t[1]);
              // Outward normal of deal.II at the node nearest the centre.
              const Tensor<1, dim> out = fv.normal_vector(qf.size() / 2);
              double               dot = 0;
              for (int d = 0; d < dim; ++d)
                dot += out[d] * nrm[d];
              surf.face_sign.push_back(dot >= 0 ? 1.0 : -1.0);
            }
      surf.x = surf_X;
      surf.v.assign(surf_X.size(), sph::Vec<dim>::Zero());
      surf.f.assign(surf_X.size(), sph::Vec<dim>::Zero());
    }



    template <int dim>
    void
    Impactor<dim>::Implementation::internal_force(const VectorType &disp,
                                                  VectorType       &out,
                                                  const bool        linear)
    {
      using Mat                  = sph::Mat<dim>;
      const unsigned int n_cells = tria.n_active_cells();
#pragma omp parallel for schedule(static)
      for (unsigned int c = 0; c < n_cells; ++c)
        {
          double *fc = &cell_force[c * n_base * dim];
          std::fill(fc, fc + n_base * dim, 0.0);
          double ue[27 * 3];
          for (unsigned int b = 0; b < n_base; ++b)
            for (int d = 0; d < dim; ++d)
              ue[b * dim + d] = disp(cell_dofs[(c * n_base + b) * dim + d]);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const dealii::Tensor<1, dim> *g = &grads[(c * n_q + q) * n_base];
              const Mat H = displacement_gradient(ue, g, n_base);
              Mat       P;
              if (linear)
                {
                  const Mat eps = 0.5 * (H + H.transpose());
                  P = lambda * eps.trace() * Mat::Identity() + 2 * mu * eps;
                }
              else
                {
                  const Mat F = Mat::Identity() + H;
                  const Mat E = 0.5 * (F.transpose() * F - Mat::Identity());
                  const Mat S
                    = lambda * E.trace() * Mat::Identity() + 2 * mu * E;
                  P = F * S;
                }
              const double w = JxW[c * n_q + q];
              for (unsigned int b = 0; b < n_base; ++b)
                for (int i = 0; i < dim; ++i)
                  {
                    double s = 0;
                    for (int j = 0; j < dim; ++j)
                      s += P(i, j) * g[b][j];
                    fc[b * dim + i] -= w * s;
                  }
            }
        }
      out = 0;
      for (unsigned int k = 0; k < cell_force.size(); ++k)
        out(cell_dofs[k]) += cell_force[k];
    }



    template <int dim>
    double
    Impactor<dim>::Implementation::strain_energy_and_stress(
      double &max_vm) const
    {
      using Mat                  = sph::Mat<dim>;
      const unsigned int n_cells = tria.n_active_cells();
      double             energy  = 0;
      max_vm                     = 0;
      for (unsigned int c = 0; c < n_cells; ++c)
        {
          double ue[27 * 3];
          for (unsigned int b = 0; b < n_base; ++b)
            for (int d = 0; d < dim; ++d)
              ue[b * dim + d] = u(cell_dofs[(c * n_base + b) * dim + d]);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const Mat H
                = displacement_gradient(ue,
                                        &grads[(c * n_q + q) * n_base],
                                        n_base);
              const Mat    F  = Mat::Identity() + H;
              const Mat    E  = 0.5 * (F.transpose() * F - Mat::Identity());
              const double tr = E.trace();
              const Mat    S  = lambda * tr * Mat::Identity() + 2 * mu * E;
              energy
                += (0.5 * lambda * tr * tr + mu * (E.array() * E.array()).sum())
                   * JxW[c * n_q + q];
              // Cauchy stress and its von Mises value (3D tensor in 2D:
              // plane strain sigma_zz = lambda tr(E) / J).
              const double    J          = F.determinant();
              const Mat       sig        = F * S * F.transpose() / J;
              Eigen::Matrix3d s3         = Eigen::Matrix3d::Zero();
              s3.topLeftCorner(dim, dim) = sig;
              if (dim == 2)
                s3(2, 2) = lambda * tr / J;
              const Eigen::Matrix3d dev
                = s3 - s3.trace() / 3 * Eigen::Matrix3d::Identity();
              max_vm
                = std::max(max_vm,
                           std::sqrt(1.5 * (dev.array() * dev.array()).sum()));
            }
        }
      return energy;
    }



    template <int dim>
    void
    Impactor<dim>::Implementation::update_surface()
    {
      if (prm.rigid)
        {
          const Eigen::Vector3d w = omega;
          for (unsigned int k = 0; k < surf_X.size(); ++k)
            {
              const Eigen::Vector3d r  = Q * to3(surf_X[k] - to_vec(centre0));
              const Eigen::Vector3d vv = to3(V) + w.cross(r);
              for (int d = 0; d < dim; ++d)
                {
                  surf.x[k][d] = c[d] + r[d];
                  surf.v[k][d] = vv[d];
                }
            }
        }
      else
        for (unsigned int k = 0; k < surf_X.size(); ++k)
          for (int d = 0; d < dim; ++d)
            {
              const unsigned int i = nodes[surf_node[k]][d];
              surf.x[k][d]         = surf_X[k][d] + u(i);
              surf.v[k][d]         = v(i);
            }
    }



    template <int dim>
    void
    Impactor<dim>::Implementation::project_rigid()
    {
      // Mirror symmetry about a plane with normal n keeps v.n = 0 and only
      // the angular velocity component along n.
      for (const int axis : sym_axes)
        {
          V[axis] = 0;
          A[axis] = 0;
        }
      project_rotation(omega);
      project_rotation(alpha);
    }



    template <int dim>
    void
    Impactor<dim>::Implementation::project_rotation(Eigen::Vector3d &w) const
    {
      if (dim == 2)
        {
          w[0] = w[1] = 0;
          if (!sym_axes.empty())
            w[2] = 0;
        }
      else if (!sym_axes.empty())
        for (int d = 0; d < 3; ++d)
          {
            bool keep = true;
            for (const int axis : sym_axes)
              keep = keep && axis == d;
            if (!keep)
              w[d] = 0;
          }
    }



    template <int dim>
    Impactor<dim>::Impactor(const ImpactorParameters &parameters,
                            const sph::Vec<dim>      &centre,
                            const sph::Vec<dim>      &velocity,
                            const std::vector<int>   &symmetry_axes,
                            const sph::Vec<dim>      &contact_point,
                            const double              element_size)
      : impl(std::make_unique<Implementation>())
    {
      auto &I    = *impl;
      I.prm      = parameters;
      I.sym_axes = symmetry_axes;
      for (int d = 0; d < dim; ++d)
        I.centre0[d] = centre[d];
      const double R             = 0.5 * parameters.diameter;
      const double radius_refine = parameters.refinement_radius > 0 ?
                                     parameters.refinement_radius :
                                     0.3 * R;
      I.build_mesh(contact_point, element_size, radius_refine);
      I.setup_fe();
      I.setup_surface();
      I.c = centre;
      I.V = velocity;
      I.A.setZero();
      I.inertia = (dim == 3 ? 0.4 : 0.5) * I.total_mass * R * R;
      // Initial velocity of every dof: uniform.
      {
        std::vector<dealii::types::global_dof_index> dofs(
          I.fe->n_dofs_per_cell());
        for (const auto &cell : I.dof.active_cell_iterators())
          {
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              I.v(dofs[i]) = velocity[I.fe->system_to_component_index(i).first];
          }
        I.constraints.distribute(I.v);
      }
      I.project_rigid();
      I.update_surface();
    }



    template <int dim>
    Impactor<dim>::~Impactor() = default;



    template <int dim>
    void
    Impactor<dim>::set_angular_velocity(const Eigen::Vector3d &w)
    {
      auto &I = *impl;
      I.omega = w;
      if (dim == 2)
        I.omega[0] = I.omega[1] = 0;
      I.project_rigid();
      if (!I.prm.rigid)
        {
          for (const auto &nd : I.nodes)
            {
              Eigen::Vector3d r = Eigen::Vector3d::Zero();
              for (int d = 0; d < dim; ++d)
                r[d] = I.X[nd[0]][d] - I.c[d];
              const Eigen::Vector3d vv = I.to3(I.V) + I.omega.cross(r);
              for (int d = 0; d < dim; ++d)
                I.v(nd[d]) = vv[d];
            }
          I.constraints.distribute(I.v);
          I.omega.setZero();
        }
      I.update_surface();
    }



    template <int dim>
    double
    Impactor<dim>::critical_time_step() const
    {
      auto &I = *impl;
      if (I.prm.rigid)
        return std::numeric_limits<double>::infinity();
      // Power iteration on M^-1 K of the constrained, linearised system;
      // the Rayleigh quotient approaches omega_max^2 from below, so the
      // estimate is raised by 2% (the time step safety covers the rest).
      using VectorType = typename Implementation::VectorType;
      VectorType   x(I.u), y(I.u);
      const double R = 0.5 * I.prm.diameter;
      for (unsigned int i = 0; i < x.size(); ++i)
        x(i) = I.free_dof[i] ? 1e-9 * R * std::sin(1.0 + 7.31 * i) : 0.0;
      I.constraints.distribute(x);
      double lambda = 0;
      for (unsigned int it = 0; it < 300; ++it)
        {
          I.internal_force(x, y, true);
          I.condense(y);
          double num = 0, den = 0, norm = 0;
          for (unsigned int i = 0; i < x.size(); ++i)
            if (I.free_dof[i])
              {
                num -= x(i) * y(i);
                den += x(i) * x(i) * I.m_cond(i);
                y(i) *= -I.m_inv(i);
                norm = std::max(norm, std::abs(y(i)));
              }
            else
              y(i) = 0;
          const double next = num / den;
          const bool   done = it > 20 && std::abs(next - lambda) < 1e-5 * next;
          lambda            = next;
          if (done)
            break;
          I.constraints.distribute(y);
          y *= 1e-9 * R / norm;
          x = y;
        }
      return 2.0 / std::sqrt(1.02 * lambda);
    }



    template <int dim>
    double
    Impactor<dim>::min_surface_node_mass() const
    {
      const auto &I = *impl;
      if (I.prm.rigid)
        return I.total_mass;
      double m = std::numeric_limits<double>::max();
      for (const unsigned int k : I.surf_node)
        {
          const unsigned int i = I.nodes[k][dim - 1]; // never a symmetry dof
          if (I.free_dof[i])
            m = std::min(m, I.m_cond(i));
        }
      return m;
    }



    template <int dim>
    void
    Impactor<dim>::half_kick(const double dt)
    {
      auto &I = *impl;
      if (I.prm.rigid)
        {
          I.V += (0.5 * dt) * I.A;
          I.omega += (0.5 * dt) * I.alpha;
          I.project_rigid();
        }
      else
        I.v.add(0.5 * dt, I.a);
    }



    template <int dim>
    void
    Impactor<dim>::drift(const double dt)
    {
      auto &I = *impl;
      if (I.prm.rigid)
        {
          I.c += dt * I.V;
          const double angle = I.omega.norm() * dt;
          if (angle > 0)
            {
              I.Q = Eigen::AngleAxisd(angle, I.omega.normalized())
                      .toRotationMatrix()
                    * I.Q;
              // Keep Q orthogonal against round-off.
              Eigen::JacobiSVD<Eigen::Matrix3d> svd(I.Q,
                                                    Eigen::ComputeFullU
                                                      | Eigen::ComputeFullV);
              I.Q = svd.matrixU() * svd.matrixV().transpose();
            }
        }
      else
        I.u.add(dt, I.v);
      I.update_surface();
    }



    template <int dim>
    void
    Impactor<dim>::compute_acceleration()
    {
      auto &I = *impl;
      auto &S = I.surf;
      for (unsigned int k = 0; k < S.x.size(); ++k)
        for (int d = 0; d < dim; ++d)
          I.traction(I.nodes[I.surf_node[k]][d]) = S.f[k][d] / S.area[k];
      if (I.prm.rigid)
        {
          sph::Vec<dim>   F   = sph::Vec<dim>::Zero();
          Eigen::Vector3d tau = Eigen::Vector3d::Zero();
          for (unsigned int k = 0; k < S.x.size(); ++k)
            {
              F += S.f[k];
              tau += I.to3(S.x[k] - I.c).cross(I.to3(S.f[k]));
            }
          I.A     = F / I.total_mass;
          I.alpha = tau / I.inertia;
          I.project_rigid();
        }
      else
        {
          I.internal_force(I.u, I.f, false);
          for (unsigned int k = 0; k < S.x.size(); ++k)
            for (int d = 0; d < dim; ++d)
              I.f(I.nodes[I.surf_node[k]][d]) += S.f[k][d];
          I.condense(I.f);
          for (unsigned int i = 0; i < I.f.size(); ++i)
            I.a(i) = I.f(i) * I.m_inv(i);
          I.constraints.distribute(I.a);
        }
      for (auto &x : S.f)
        x.setZero();
    }



    template <int dim>
    ContactSurface<dim> &
    Impactor<dim>::surface()
    {
      return impl->surf;
    }
    template <int dim>
    const ContactSurface<dim> &
    Impactor<dim>::surface() const
    {
      return impl->surf;
    }
    template <int dim>
    bool
    Impactor<dim>::is_rigid() const
    {
      return impl->prm.rigid;
    }
    template <int dim>
    double
    Impactor<dim>::mass() const
    {
      return impl->total_mass;
    }
    template <int dim>
    double
    Impactor<dim>::radius() const
    {
      return 0.5 * impl->prm.diameter;
    }
    template <int dim>
    double
    Impactor<dim>::min_cell_size() const
    {
      return impl->h_min;
    }



    template <int dim>
    std::string
    Impactor<dim>::describe() const
    {
      const auto        &I = *impl;
      std::ostringstream o;
      o << (I.prm.rigid ? "rigid" : "deformable")
        << " impactor: " << I.tria.n_active_cells() << " cells of degree "
        << I.prm.degree << ", " << I.dof.n_dofs() << " dofs, "
        << I.surf.n_faces() << " contact faces, smallest cell " << I.h_min
        << " m, mass " << I.total_mass << " kg";
      return o.str();
    }



    template <int dim>
    ImpactorState<dim>
    Impactor<dim>::state(const bool with_stress) const
    {
      const auto        &I = *impl;
      ImpactorState<dim> s;
      s.velocity.setZero();
      s.centre.setZero();
      s.momentum.setZero();
      if (I.prm.rigid)
        {
          s.kinetic_energy = 0.5 * I.total_mass * I.V.squaredNorm()
                             + 0.5 * I.inertia * I.omega.squaredNorm();
          s.velocity         = I.V;
          s.centre           = I.c;
          s.angular_velocity = I.omega;
          s.momentum         = I.total_mass * I.V;
          return s;
        }
      sph::Vec<dim> mass_k = sph::Vec<dim>::Zero();
      for (unsigned int i = 0; i < I.v.size(); ++i)
        if (I.free_dof[i])
          s.kinetic_energy += 0.5 * I.m_cond(i) * I.v(i) * I.v(i);
      for (const auto &nd : I.nodes)
        for (int d = 0; d < dim; ++d)
          {
            if (I.free_dof[nd[d]])
              {
                s.momentum[d] += I.m_cond(nd[d]) * I.v(nd[d]);
                mass_k[d] += I.m_cond(nd[d]);
              }
            s.centre[d] += I.m_raw(nd[0]) * (I.X[nd[0]][d] + I.u(nd[d]));
          }
      s.centre /= I.total_mass;
      for (const int axis : I.sym_axes)
        s.centre[axis] = I.centre0[axis];
      for (int d = 0; d < dim; ++d)
        s.velocity[d] = mass_k[d] > 0 ? s.momentum[d] / mass_k[d] : 0.0;
      // The cut part may bulge across its symmetry planes; the whole body
      // cannot move across them.
      for (const int axis : I.sym_axes)
        s.velocity[axis] = s.momentum[axis] = 0;
      Eigen::Vector3d L = Eigen::Vector3d::Zero();
      for (const auto &nd : I.nodes)
        {
          Eigen::Vector3d r = Eigen::Vector3d::Zero(),
                          w = Eigen::Vector3d::Zero();
          for (int d = 0; d < dim; ++d)
            {
              r[d] = I.X[nd[0]][d] + I.u(nd[d]) - s.centre[d];
              w[d] = I.v(nd[d]);
            }
          L += I.m_raw(nd[0]) * r.cross(w);
        }
      // The cut part's angular momentum about the symmetry line has
      // components its mirror images cancel; keep only what the whole body
      // can have.
      s.angular_velocity = L / I.inertia;
      I.project_rotation(s.angular_velocity);
      if (with_stress)
        s.strain_energy = I.strain_energy_and_stress(s.max_von_mises);
      return s;
    }



    namespace
    {
      /** von Mises stress and pressure of the Cauchy stress (Pa). */
      template <int dim>
      class StressPostprocessor : public dealii::DataPostprocessor<dim>
      {
      public:
        StressPostprocessor(const double lambda, const double mu)
          : lambda(lambda)
          , mu(mu)
        {}
        void
        evaluate_vector_field(
          const dealii::DataPostprocessorInputs::Vector<dim> &in,
          std::vector<dealii::Vector<double>> &out) const override
        {
          using Mat = sph::Mat<dim>;
          for (unsigned int q = 0; q < in.solution_gradients.size(); ++q)
            {
              Mat F = Mat::Identity();
              for (int i = 0; i < dim; ++i)
                for (int j = 0; j < dim; ++j)
                  F(i, j) += in.solution_gradients[q][i][j];
              const Mat    E  = 0.5 * (F.transpose() * F - Mat::Identity());
              const double tr = E.trace();
              const double J  = F.determinant();
              const Mat sig   = F * (lambda * tr * Mat::Identity() + 2 * mu * E)
                              * F.transpose() / J;
              Eigen::Matrix3d s3         = Eigen::Matrix3d::Zero();
              s3.topLeftCorner(dim, dim) = sig;
              if (dim == 2)
                s3(2, 2) = lambda * tr / J;
              const double          p   = -s3.trace() / 3;
              const Eigen::Matrix3d dev = s3 + p * Eigen::Matrix3d::Identity();
              out[q](0) = std::sqrt(1.5 * (dev.array() * dev.array()).sum());
              out[q](1) = p;
            }
        }
        std::vector<std::string>
        get_names() const override
        {
          return {"von_mises_stress_Pa", "pressure_Pa"};
        }
        dealii::UpdateFlags
        get_needed_update_flags() const override
        {
          return dealii::update_gradients;
        }

      private:
        double lambda, mu;
      };
    } // namespace



    template <int dim>
    void
    Impactor<dim>::write_vtu(const std::string &file) const
    {
      using namespace dealii;
      const auto &I    = *impl;
      using VectorType = typename Implementation::VectorType;
      VectorType disp(I.u), vel(I.v);
      if (I.prm.rigid)
        for (const auto &nd : I.nodes)
          {
            Eigen::Vector3d r0 = Eigen::Vector3d::Zero();
            for (int d = 0; d < dim; ++d)
              r0[d] = I.X[nd[0]][d] - I.centre0[d];
            const Eigen::Vector3d r  = I.Q * r0;
            const Eigen::Vector3d vv = I.to3(I.V) + I.omega.cross(r);
            for (int d = 0; d < dim; ++d)
              {
                disp(nd[d]) = I.c[d] + r[d] - I.X[nd[0]][d];
                vel(nd[d])  = vv[d];
              }
          }
      Vector<double> du(disp.size()), dv(disp.size()), dt(disp.size());
      for (unsigned int i = 0; i < disp.size(); ++i)
        {
          du(i) = disp(i);
          dv(i) = vel(i);
          dt(i) = I.traction(i);
        }
      const std::vector<
        DataComponentInterpretation::DataComponentInterpretation>
        vec(dim, DataComponentInterpretation::component_is_part_of_vector);
      StressPostprocessor<dim> stress(I.prm.rigid ? 0.0 : I.lambda,
                                      I.prm.rigid ? 0.0 : I.mu);
      DataOut<dim> out;
      out.attach_dof_handler(I.dof);
      out.add_data_vector(du,
                          std::vector<std::string>(dim, "displacement_m"),
                          DataOut<dim>::type_dof_data,
                          vec);
      out.add_data_vector(dv,
                          std::vector<std::string>(dim, "velocity_m_per_s"),
                          DataOut<dim>::type_dof_data,
                          vec);
      out.add_data_vector(dt,
                          std::vector<std::string>(dim, "contact_traction_Pa"),
                          DataOut<dim>::type_dof_data,
                          vec);
      out.add_data_vector(du, stress);
      out.build_patches(*I.mapping,
                        I.prm.degree,
                        DataOut<dim>::curved_inner_cells);
      std::ofstream os(file);
      out.write_vtu(os);
    }

    template struct ContactSurface<2>;
    template struct ContactSurface<3>;
    template class Impactor<2>;
    template class Impactor<3>;
  } // namespace fem
} // namespace crater
