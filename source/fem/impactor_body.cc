#include <crater/fem/impactor_body.h>
#include <crater/sph/geometry.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q_cache.h>

#include <algorithm>
#include <cmath>
#include <limits>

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



    template <int dim>
    void
    ImpactorBody<dim>::setup_fe()
    {
      using namespace dealii;
      const unsigned int p = prm.degree;
      fe = std::make_unique<FESystem<dim>>(FE_Q<dim>(QGaussLobatto<1>(p + 1)),
                                           dim);
      if (shape)
        {
          // The ball's support points moved along their rays onto the
          // shape: x -> c + rho(u) |x - c| / R u.
          const double          R     = 0.5 * prm.diameter;
          const Eigen::Matrix3d T     = mesh_rotation();
          auto                  cache = std::make_unique<MappingQCache<dim>>(p);
          cache->initialize(
            MappingQ<dim>(p),
            tria,
            [this, R, T](const typename Triangulation<dim>::cell_iterator &,
                         const Point<dim> &x) {
              Eigen::Vector3d r = Eigen::Vector3d::Zero();
              for (int d = 0; d < dim; ++d)
                r[d] = x[d] - centre0[d];
              const double t = r.norm();
              if (t == 0)
                return x;
              const Eigen::Vector3d w = T * (r / t);
              const Eigen::Vector3d y = shape->radial(w) * (t / R) * w;
              Point<dim>            out;
              for (int d = 0; d < dim; ++d)
                out[d] = centre0[d] + y[d];
              return out;
            },
            false);
          mapping = std::move(cache);
          h_min   = std::numeric_limits<double>::max();
          for (const auto &cell : tria.active_cell_iterators())
            {
              const auto v = mapping->get_vertices(cell);
              for (unsigned int i = 0; i < v.size(); ++i)
                for (unsigned int j = i + 1; j < v.size(); ++j)
                  h_min = std::min(h_min, v[i].distance(v[j]));
            }
        }
      else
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

      n_base = fe->base_element(0).n_dofs_per_cell();
      lump_masses();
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
      compute_inertia();
      m_cond = m_raw;
      condense(m_cond);
      for (unsigned int i = 0; i < n; ++i)
        m_inv(i) = free_dof[i] && m_cond(i) > 0 ? 1.0 / m_cond(i) : 0.0;

      // Quadrature data of the internal force.
      QGauss<dim>   qg(p + 1);
      FEValues<dim> fv(*mapping,
                       *fe,
                       qg,
                       update_gradients | update_values | update_JxW_values
                         | update_quadrature_points);
      n_q                        = qg.size();
      const unsigned int n_cells = tria.n_active_cells();
      cell_dofs.resize(n_cells * n_base * dim);
      JxW.resize(n_cells * n_q);
      grads.resize(n_cells * n_q * n_base);
      if (axisymmetric)
        {
          values.resize(n_cells * n_q * n_base);
          inv_radius.resize(n_cells * n_q);
        }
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
                  {
                    grads[(c_index * n_q + q) * n_base + b]
                      = fv.shape_grad_component(i, q, 0);
                    if (axisymmetric)
                      values[(c_index * n_q + q) * n_base + b]
                        = fv.shape_value_component(i, q, 0);
                  }
            }
          for (unsigned int q = 0; q < n_q; ++q)
            {
              // Gauss points lie off the axis: R > 0.
              const double r = fv.quadrature_point(q)[0];
              JxW[c_index * n_q + q]
                = fv.JxW(q) * (axisymmetric ? sph::ring_circumference(r) : 1);
              if (axisymmetric)
                inv_radius[c_index * n_q + q] = 1.0 / r;
            }
          ++c_index;
        }
    }



    template <int dim>
    void
    ImpactorBody<dim>::compute_inertia()
    {
      using namespace dealii;
      const double R = 0.5 * prm.diameter;
      mass_centre    = to_vec(centre0);
      if (!shape)
        {
          inertia = (dim == 3 ? 0.4 : 0.5) * total_mass * R * R
                    * Eigen::Matrix3d::Identity();
          return;
        }
      // A polyhedron (3D): the moments of its mesh, exact for its mapped
      // geometry up to the quadrature.
      QGauss<dim>     qg(prm.degree + 2);
      FEValues<dim>   fv(*mapping,
                       *fe,
                       qg,
                       update_JxW_values | update_quadrature_points);
      double          m = 0;
      Eigen::Vector3d s = Eigen::Vector3d::Zero();
      Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
      for (const auto &cell : dof.active_cell_iterators())
        {
          fv.reinit(cell);
          for (unsigned int q = 0; q < qg.size(); ++q)
            {
              const Eigen::Vector3d x = to3(to_vec(fv.quadrature_point(q)));
              AssertThrow(fv.JxW(q) > 0,
                          ExcMessage("the impactor's mesh mapped onto its "
                                     "shape has an inverted cell: round its "
                                     "edges (Impactor/Edge radius) or refine "
                                     "it (Impactor/Global refinements)"));
              const double dm = prm.density * fv.JxW(q);
              m += dm;
              s += dm * x;
              S += dm * x * x.transpose();
            }
        }
      Eigen::Vector3d c = s / m;
      for (const int a : sym_axes)
        c[a] = centre0[a];
      for (int d = 0; d < dim; ++d)
        mass_centre[d] = c[d];
      // About c, with the whole body's mirror images: (S - m c c^T) of the
      // part, then I = tr(J) 1 - J.
      const Eigen::Matrix3d J
        = S - s * c.transpose() - c * s.transpose() + m * c * c.transpose();
      inertia = J.trace() * Eigen::Matrix3d::Identity() - J;
      for (const int a : sym_axes)
        for (int d = 0; d < 3; ++d)
          if (d != a)
            inertia(a, d) = inertia(d, a) = 0;
    }



    template <int dim>
    Eigen::Matrix3d
    ImpactorBody<dim>::mesh_rotation() const
    {
      return shape && sym_axes.empty() ? shape->rotation() :
                                         Eigen::Matrix3d::Identity();
    }



    template <int dim>
    Eigen::Vector3d
    ImpactorBody<dim>::angular_velocity(const Eigen::Vector3d &L,
                                        const Eigen::Matrix3d &Q) const
    {
      if (!shape)
        return L / inertia(0, 0);
      return Q * inertia.ldlt().solve(Q.transpose() * L);
    }



    template <int dim>
    void
    ImpactorBody<dim>::lump_masses()
    {
      using namespace dealii;
      const unsigned int p = prm.degree;
      // Lumped mass on Gauss-Lobatto points. Axisymmetric bodies lump by
      // HRZ (each node its share of the cell's mass in proportion to the
      // diagonal of the consistent mass): a Lobatto point on the axis has no
      // ring, and row sums of 2 pi r-weighted Q2 shapes turn negative on
      // the axis.
      if (axisymmetric)
        {
          QGauss<dim>                          qr(p + 2);
          FEValues<dim>                        fv(*mapping,
                           *fe,
                           qr,
                           update_values | update_JxW_values
                             | update_quadrature_points);
          std::vector<types::global_dof_index> dofs(fe->n_dofs_per_cell());
          std::vector<double>                  diagonal(fe->n_dofs_per_cell());
          for (const auto &cell : dof.active_cell_iterators())
            {
              fv.reinit(cell);
              cell->get_dof_indices(dofs);
              double cell_mass = 0;
              for (unsigned int q = 0; q < qr.size(); ++q)
                cell_mass
                  += prm.density
                     * sph::ring_circumference(fv.quadrature_point(q)[0])
                     * fv.JxW(q);
              double sum[3] = {0, 0, 0};
              for (unsigned int i = 0; i < dofs.size(); ++i)
                {
                  const unsigned int comp
                    = fe->system_to_component_index(i).first;
                  diagonal[i] = 0;
                  for (unsigned int q = 0; q < qr.size(); ++q)
                    diagonal[i]
                      += std::pow(fv.shape_value_component(i, q, comp), 2)
                         * sph::ring_circumference(fv.quadrature_point(q)[0])
                         * fv.JxW(q);
                  sum[comp] += diagonal[i];
                }
              for (unsigned int i = 0; i < dofs.size(); ++i)
                m_raw(dofs[i]) += cell_mass * diagonal[i]
                                  / sum[fe->system_to_component_index(i).first];
            }
        }
      else
        {
          QGaussLobatto<dim>                   qgl(p + 1);
          FEValues<dim>                        fv(*mapping,
                           *fe,
                           qgl,
                           update_values | update_JxW_values);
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
    }



    template <int dim>
    void
    ImpactorBody<dim>::condense(VectorType &vec) const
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
    ImpactorBody<dim>::internal_force(const VectorType &disp,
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
              // Axisymmetric: the hoop stretch 1 + u_r / R and its stress
              // P_tt (first Piola), which the in-plane trace includes.
              double hoop = 0, P_tt = 0;
              if (axisymmetric)
                {
                  const double *N = &values[(c * n_q + q) * n_base];
                  for (unsigned int b = 0; b < n_base; ++b)
                    hoop += ue[b * dim] * N[b];
                  hoop *= inv_radius[c * n_q + q];
                }
              Mat P;
              if (linear)
                {
                  const Mat    eps = 0.5 * (H + H.transpose());
                  const double tr  = eps.trace() + hoop;
                  P    = lambda * tr * Mat::Identity() + 2 * mu * eps;
                  P_tt = lambda * tr + 2 * mu * hoop;
                }
              else
                {
                  const Mat    F = Mat::Identity() + H;
                  const Mat    E = 0.5 * (F.transpose() * F - Mat::Identity());
                  const double E_tt = hoop + 0.5 * hoop * hoop;
                  const double tr   = E.trace() + E_tt;
                  const Mat    S = lambda * tr * Mat::Identity() + 2 * mu * E;
                  P              = F * S;
                  P_tt           = (1 + hoop) * (lambda * tr + 2 * mu * E_tt);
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
              if (axisymmetric)
                {
                  // The hoop term P_tt du_r / R of the virtual work.
                  const double *N  = &values[(c * n_q + q) * n_base];
                  const double  wt = w * P_tt * inv_radius[c * n_q + q];
                  for (unsigned int b = 0; b < n_base; ++b)
                    fc[b * dim] -= wt * N[b];
                }
            }
        }
      out = 0;
      for (unsigned int k = 0; k < cell_force.size(); ++k)
        out(cell_dofs[k]) += cell_force[k];
    }



    template <int dim>
    double
    ImpactorBody<dim>::strain_energy_and_stress(double &max_vm) const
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
              double hoop = 0; // u_r / R (axisymmetric)
              if (axisymmetric)
                {
                  for (unsigned int b = 0; b < n_base; ++b)
                    hoop += ue[b * dim] * values[(c * n_q + q) * n_base + b];
                  hoop *= inv_radius[c * n_q + q];
                }
              const Mat    F    = Mat::Identity() + H;
              const Mat    E    = 0.5 * (F.transpose() * F - Mat::Identity());
              const double E_tt = hoop + 0.5 * hoop * hoop;
              const double tr   = E.trace() + E_tt;
              const Mat    S    = lambda * tr * Mat::Identity() + 2 * mu * E;
              energy += (0.5 * lambda * tr * tr
                         + mu * ((E.array() * E.array()).sum() + E_tt * E_tt))
                        * JxW[c * n_q + q];
              // Cauchy stress and its von Mises value (3D tensor in 2D:
              // sigma_zz = (lambda tr(E) + 2 mu E_tt) F_tt^2 / J, E_tt = 0 in
              // plane strain).
              const double    F_tt       = 1 + hoop;
              const double    J          = F.determinant() * F_tt;
              const Mat       sig        = F * S * F.transpose() / J;
              Eigen::Matrix3d s3         = Eigen::Matrix3d::Zero();
              s3.topLeftCorner(dim, dim) = sig;
              if (dim == 2)
                s3(2, 2) = (lambda * tr + 2 * mu * E_tt) * F_tt * F_tt / J;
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
    ImpactorBody<dim>::project_rotation(Eigen::Vector3d &w) const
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
    void
    ImpactorBody<dim>::record_traction()
    {
      for (unsigned int k = 0; k < surf.x.size(); ++k)
        for (int d = 0; d < dim; ++d)
          traction(nodes[surf_node[k]][d])
            = surf.area[k] > 0 ? surf.f[k][d] / surf.area[k] : 0.0;
    }



    template <int dim>
    double
    ImpactorBody<dim>::contact_mass(const unsigned int k, const double m) const
    {
      if (!axisymmetric)
        return m;
      return m
             / sph::ring_circumference(
               std::max(surf_X[k][0], axis_radius_floor));
    }

    template class ImpactorBody<2>;
    template class ImpactorBody<3>;
  } // namespace fem
} // namespace crater
