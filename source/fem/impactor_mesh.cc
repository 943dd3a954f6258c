#include <crater/fem/impactor_body.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace crater
{
  namespace fem
  {
    template <int dim>
    void
    ImpactorBody<dim>::build_mesh(const sph::Vec<dim> &contact_point,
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
      // A polyhedron is the ball mapped along its rays (setup_fe): refine
      // the ball where the contact point comes from, by the stretch there.
      double stretch = 1;
      if (shape)
        {
          Eigen::Vector3d u = Eigen::Vector3d::Zero();
          for (int d = 0; d < dim; ++d)
            u[d] = cp[d] - centre0[d];
          if (u.norm() > 0)
            {
              stretch = u.norm() / R;
              u       = mesh_rotation().transpose() * u;
              for (int d = 0; d < dim; ++d)
                cp[d] = centre0[d] + u[d] / stretch;
            }
        }
      for (unsigned int l = 0; l < prm.local_refinements; ++l)
        {
          bool any = false;
          for (const auto &cell : tria.active_cell_iterators())
            {
              const double size = cell->minimum_vertex_distance();
              const double dist
                = cell->center().distance(cp) - 0.5 * cell->diameter();
              if (dist * stretch < radius_refine
                  && size * stretch > 1.4 * element_size)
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



    template void
    ImpactorBody<2>::build_mesh(const sph::Vec<2> &, double, double);
    template void
    ImpactorBody<3>::build_mesh(const sph::Vec<3> &, double, double);
  } // namespace fem
} // namespace crater
