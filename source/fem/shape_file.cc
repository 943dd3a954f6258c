#include <crater/base/input.h>
#include <crater/fem/shape.h>

#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace crater
{
  namespace fem
  {
    namespace
    {
      Eigen::Vector3d
      to_eigen(const dealii::Point<3> &p)
      {
        return Eigen::Vector3d(p[0], p[1], p[2]);
      }



      /** Signed volume enclosed by a triangle, the cone from the origin. */
      double
      cone(const Eigen::Vector3d &a,
           const Eigen::Vector3d &b,
           const Eigen::Vector3d &c)
      {
        return a.dot(b.cross(c)) / 6;
      }



      /** A surface mesh (triangles, or quadrilaterals split in two): its
       * vertices and the volume it encloses (divergence theorem; the
       * magnitude, so either consistent orientation of its cells reads the
       * same). */
      MeshFileShape
      from_surface(const dealii::Triangulation<2, 3> &tria)
      {
        MeshFileShape out;
        for (const auto &x : tria.get_vertices())
          out.points.push_back(to_eigen(x));
        double v = 0;
        for (const auto &cell : tria.active_cell_iterators())
          {
            const auto p
              = [&](const unsigned int k) { return to_eigen(cell->vertex(k)); };
            if (cell->n_vertices() == 3)
              v += cone(p(0), p(1), p(2));
            else // deal.II's quadrilateral: vertices 0, 1, 3, 2 around
              v += cone(p(0), p(1), p(3)) + cone(p(0), p(3), p(2));
          }
        out.enclosed_volume = std::abs(v);
        return out;
      }



      /** A volume mesh: its boundary's vertices and its cells' volume. */
      MeshFileShape
      from_volume(const dealii::Triangulation<3> &tria)
      {
        MeshFileShape          out;
        std::set<unsigned int> boundary;
        for (const auto &cell : tria.active_cell_iterators())
          {
            out.enclosed_volume += cell->measure();
            for (const auto &face : cell->face_iterators())
              if (face->at_boundary())
                for (unsigned int k = 0; k < face->n_vertices(); ++k)
                  boundary.insert(face->vertex_index(k));
          }
        for (const unsigned int k : boundary)
          out.points.push_back(to_eigen(tria.get_vertices()[k]));
        return out;
      }



      /** A Wavefront OBJ surface: its "v" vertices and "f" polygons
       * (indices from 1, negative from the end, "i/t/n" forms; gmsh does
       * not read OBJ), each polygon a fan from its first vertex. */
      MeshFileShape
      from_obj(const std::string &file)
      {
        MeshFileShape                          out;
        std::vector<std::vector<unsigned int>> faces;
        std::ifstream                          in(file);
        std::string                            line;
        while (std::getline(in, line))
          {
            std::istringstream ls(line);
            std::string        key;
            ls >> key;
            if (key == "v")
              {
                Eigen::Vector3d x;
                ls >> x[0] >> x[1] >> x[2];
                if (!ls)
                  throw std::runtime_error("a vertex line without three "
                                           "coordinates: '"
                                           + line + "'");
                out.points.push_back(x);
              }
            else if (key == "f")
              {
                std::vector<unsigned int> face;
                std::string               item;
                while (ls >> item)
                  {
                    const long k = std::stol(item.substr(0, item.find('/')));
                    const long n = out.points.size();
                    const long i = k > 0 ? k - 1 : n + k;
                    if (i < 0 || i >= n)
                      throw std::runtime_error("a face refers to vertex " + item
                                               + " of " + std::to_string(n));
                    face.push_back(i);
                  }
                faces.push_back(face);
              }
          }
        double v = 0;
        for (const auto &f : faces)
          for (std::size_t a = 1; a + 1 < f.size(); ++a)
            v += cone(out.points[f[0]], out.points[f[a]], out.points[f[a + 1]]);
        out.enclosed_volume = std::abs(v);
        return out;
      }
    } // namespace



    MeshFileShape
    read_mesh_file(const std::string &file)
    {
      const std::string entry = "Impactor/Mesh file";
      require(std::ifstream(file).good(),
              entry,
              file,
              "the file cannot be opened (a path relative to the working "
              "directory)");
      std::string ext = file.substr(file.find_last_of('.') + 1);
      std::transform(ext.begin(), ext.end(), ext.begin(), [](const char c) {
        return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      });
      require(ext == "msh" || ext == "stl" || ext == "obj",
              entry,
              file,
              "the formats read are gmsh (.msh: a volume or a surface mesh), "
              "STL and OBJ (surface meshes)");
      MeshFileShape shape;
      std::string   why;
      try
        {
          // deal.II reads .msh and STL through gmsh's API (which opens STL
          // as a discrete surface; GridIn's ASSIMP reader of deal.II 9.4
          // takes quadrilaterals only, not an STL's triangles).
          if (ext == "msh")
            try
              {
                // A volume mesh first; a surface mesh has no 3D cells.
                dealii::Triangulation<3> tria;
                dealii::GridIn<3>        in(tria);
                in.read_msh(file);
                shape = from_volume(tria);
              }
            catch (...)
              {
                shape = MeshFileShape();
              }
          if (ext == "obj")
            shape = from_obj(file);
          else if (shape.points.empty())
            {
              dealii::Triangulation<2, 3> tria;
              dealii::GridIn<2, 3>        in(tria);
              in.read_msh(file);
              shape = from_surface(tria);
            }
        }
      catch (const std::exception &e)
        {
          why = e.what();
        }
      catch (const std::string &e) // gmsh's API throws its messages
        {
          why = e;
        }
      require(why.empty() && shape.points.size() >= 4,
              entry,
              file,
              "deal.II's GridIn could not read a mesh with at least four "
              "vertices from it"
                + (why.empty() ? std::string() : ": " + why.substr(0, 300)));
      return shape;
    }
  } // namespace fem
} // namespace crater
