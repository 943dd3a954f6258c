#include <crater/fem/impactor_body.h>
#include <crater/sph/geometry.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace crater
{
  namespace fem
  {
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
    void
    ImpactorBody<dim>::setup_surface()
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
                  // Axisymmetric: the node's ring of surface (none on the
                  // axis, where the traction output reads 0).
                  surf.area[it->second]
                    += fv.JxW(q)
                       * (axisymmetric ?
                            sph::ring_circumference(fv.quadrature_point(q)[0]) :
                            1.0);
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
      axis_radius_floor = std::numeric_limits<double>::max();
      for (const auto &x : surf_X)
        if (x[0] > 1e-12 * prm.diameter)
          axis_radius_floor = std::min(axis_radius_floor, 0.5 * x[0]);
      surf.sharp_edges = shape != nullptr;
      surf.x           = surf_X;
      surf.v.assign(surf_X.size(), sph::Vec<dim>::Zero());
      surf.f.assign(surf_X.size(), sph::Vec<dim>::Zero());
    }



    template struct ContactSurface<2>;
    template struct ContactSurface<3>;
    template void
    ImpactorBody<2>::setup_surface();
    template void
    ImpactorBody<3>::setup_surface();
  } // namespace fem
} // namespace crater
