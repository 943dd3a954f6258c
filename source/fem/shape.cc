#include <crater/base/input.h>
#include <crater/fem/impactor.h>
#include <crater/fem/shape.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace crater
{
  namespace fem
  {
    Eigen::Matrix3d
    euler_rotation(const double alpha, const double beta, const double gamma)
    {
      using Eigen::AngleAxisd;
      using Eigen::Vector3d;
      return (AngleAxisd(alpha, Vector3d::UnitZ())
              * AngleAxisd(beta, Vector3d::UnitX())
              * AngleAxisd(gamma, Vector3d::UnitZ()))
        .toRotationMatrix();
    }



    namespace
    {
      /** Uniform in [0, 1) from the 64-bit engine's raw output (the same
       * numbers from every standard library, unlike its distributions). */
      double
      uniform(std::mt19937_64 &engine)
      {
        return (engine() >> 11) * 0x1.0p-53;
      }

      /** Most distinct vertices a mesh file may give the hull search. */
      constexpr std::size_t max_mesh_file_vertices = 1000;
    } // namespace



    Eigen::Matrix3d
    random_rotation(const unsigned long long seed)
    {
      std::mt19937_64 engine(seed);
      const double    u1 = uniform(engine), u2 = uniform(engine),
                   u3      = uniform(engine);
      const double       a = std::sqrt(1 - u1), b = std::sqrt(u1);
      Eigen::Quaterniond q(a * std::sin(2 * M_PI * u2),
                           a * std::cos(2 * M_PI * u2),
                           b * std::sin(2 * M_PI * u3),
                           b * std::cos(2 * M_PI * u3));
      return q.normalized().toRotationMatrix();
    }



    std::vector<Eigen::Vector3d>
    Shape::core_points(const ImpactorParameters &prm, double *enclosed)
    {
      using V = Eigen::Vector3d;
      std::vector<V>     p;
      const std::string &g = prm.geometry;
      if (g == "cube")
        for (int i = 0; i < 8; ++i)
          p.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
      else if (g == "tetrahedron")
        p = {V(1, 1, 1), V(1, -1, -1), V(-1, 1, -1), V(-1, -1, 1)};
      else if (g == "octahedron")
        for (int d = 0; d < 3; ++d)
          for (const double s : {-1.0, 1.0})
            {
              V x  = V::Zero();
              x[d] = s;
              p.push_back(x);
            }
      else if (g == "random polyhedron")
        {
          // Points uniform on the unit sphere (Marsaglia), stretched to the
          // ellipsoid of the aspect ratios: their hull.
          const std::vector<double> aspect
            = parse_components(prm.aspect_ratios,
                               3,
                               "Impactor/Random polyhedron aspect ratios");
          const double largest
            = *std::max_element(aspect.begin(), aspect.end());
          for (const double a : aspect)
            require(a >= 1e-3 * largest,
                    "Impactor/Random polyhedron aspect ratios",
                    prm.aspect_ratios,
                    "every ratio must be positive and at least 1/1000 of the "
                    "largest (a flatter body is a flake the mesh cannot fill)");
          std::mt19937_64 engine(prm.shape_seed);
          while (p.size() < prm.vertices)
            {
              const double x1 = 2 * uniform(engine) - 1,
                           x2 = 2 * uniform(engine) - 1;
              const double s  = x1 * x1 + x2 * x2;
              if (s >= 1)
                continue;
              const double t = 2 * std::sqrt(1 - s);
              p.emplace_back(aspect[0] * x1 * t,
                             aspect[1] * x2 * t,
                             aspect[2] * (1 - 2 * s));
            }
        }
      else if (g == "mesh file")
        {
          const MeshFileShape file = read_mesh_file(prm.mesh_file);
          V                   lo = file.points[0], hi = lo;
          for (const auto &x : file.points)
            {
              lo = lo.cwiseMin(x);
              hi = hi.cwiseMax(x);
            }
          const V centre = 0.5 * (lo + hi);
          double  scale  = 0;
          for (const auto &x : file.points)
            scale = std::max(scale, (x - centre).norm());
          require(scale > 0,
                  "Impactor/Mesh file",
                  prm.mesh_file,
                  "its vertices all coincide");
          // Distinct points only (a face loop must not repeat a vertex).
          for (const auto &x : file.points)
            {
              const V    y = (x - centre) / scale;
              const bool seen
                = std::any_of(p.begin(), p.end(), [&](const V &q) {
                    return (q - y).norm() < 1e-9;
                  });
              if (!seen)
                p.push_back(y);
            }
          // The hull's search is cubic in the points (a second at 1000).
          require(p.size() <= max_mesh_file_vertices,
                  "Impactor/Mesh file",
                  prm.mesh_file,
                  "it has " + std::to_string(p.size())
                    + " distinct surface vertices, more than "
                    + std::to_string(max_mesh_file_vertices)
                    + ": decimate it (gmsh, MeshLab); the impactor is the "
                      "convex hull, so only the outline counts");
          if (enclosed)
            *enclosed = file.enclosed_volume / (scale * scale * scale);
        }
      return p;
    }



    std::vector<Shape::Face>
    Shape::hull(const std::vector<Eigen::Vector3d> &p)
    {
      // Every plane through three points with all points on one side; the
      // coplanar triples of a regular solid give the same plane, kept once.
      double scale = 0;
      for (const auto &x : p)
        scale = std::max(scale, x.norm());
      const double      tol = 1e-9 * scale;
      std::vector<Face> out;
      const std::size_t n = p.size();
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
          for (std::size_t k = j + 1; k < n; ++k)
            {
              Eigen::Vector3d nn = (p[j] - p[i]).cross(p[k] - p[i]);
              if (nn.norm() < tol * scale)
                continue;
              nn.normalize();
              double h  = nn.dot(p[i]);
              bool   up = false, down = false;
              for (std::size_t m = 0; m < n && !(up && down); ++m)
                {
                  const double s = nn.dot(p[m]) - h;
                  up             = up || s > tol;
                  down           = down || s < -tol;
                }
              if (up && down)
                continue;
              if (up)
                {
                  nn = -nn;
                  h  = -h;
                }
              bool seen = false;
              for (const auto &f : out)
                seen = seen || (f.n - nn).norm() < 1e-9;
              if (seen)
                continue;
              Face                      f{nn, h, {}};
              std::vector<unsigned int> on;
              for (std::size_t m = 0; m < n; ++m)
                if (std::abs(nn.dot(p[m]) - h) <= tol)
                  on.push_back(m);
              // The face's polygon: the 2D hull of the points on its plane
              // (a mesh file's points inside a face or on an edge are no
              // corners), counter-clockwise about the outward normal.
              const Eigen::Vector3d e1 = nn.unitOrthogonal(), e2 = nn.cross(e1);
              const auto            xy = [&](const unsigned int m) {
                return Eigen::Vector2d(p[m].dot(e1), p[m].dot(e2));
              };
              std::sort(on.begin(),
                        on.end(),
                        [&](const unsigned int a, const unsigned int b) {
                          const Eigen::Vector2d pa = xy(a), pb = xy(b);
                          return pa[0] < pb[0]
                                 || (pa[0] == pb[0] && pa[1] < pb[1]);
                        });
              const auto turn = [&](const unsigned int o,
                                    const unsigned int a,
                                    const unsigned int b) {
                const Eigen::Vector2d u = xy(a) - xy(o), w = xy(b) - xy(o);
                return u[0] * w[1] - u[1] * w[0];
              };
              std::vector<unsigned int> &loop = f.loop;
              for (int pass = 0; pass < 2; ++pass)
                {
                  const std::size_t start = loop.size();
                  for (std::size_t q = 0; q < on.size(); ++q)
                    {
                      const unsigned int m
                        = on[pass == 0 ? q : on.size() - 1 - q];
                      while (loop.size() >= start + 2
                             && turn(loop[loop.size() - 2], loop.back(), m)
                                  <= tol * scale)
                        loop.pop_back();
                      loop.push_back(m);
                    }
                  loop.pop_back();
                }
              out.push_back(f);
            }
      return out;
    }



    namespace
    {
      /** Volume, area, centroid and the mean-curvature integral
       * M = sum over edges of length x exterior angle / 2 of a hull. */
      struct HullMeasures
      {
        double          volume = 0, area = 0, curvature = 0;
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      };



      /** Add the hull's area and mean-curvature integral to @p m (each
       * edge once: from the face of the lower index). */
      template <class Faces>
      void
      add_area_and_curvature(const std::vector<Eigen::Vector3d> &v,
                             const Faces                        &faces,
                             HullMeasures                       &m)
      {
        for (std::size_t i = 0; i < faces.size(); ++i)
          {
            const auto &f = faces[i];
            for (std::size_t a = 1; a + 1 < f.loop.size(); ++a)
              m.area += 0.5
                        * (v[f.loop[a]] - v[f.loop[0]])
                            .cross(v[f.loop[a + 1]] - v[f.loop[0]])
                            .norm();
            // Each edge once: from the face of the lower index.
            for (std::size_t a = 0; a < f.loop.size(); ++a)
              {
                const unsigned int e0 = f.loop[a],
                                   e1 = f.loop[(a + 1) % f.loop.size()];
                for (std::size_t j = i + 1; j < faces.size(); ++j)
                  {
                    const auto &g = faces[j].loop;
                    if (std::find(g.begin(), g.end(), e0) != g.end()
                        && std::find(g.begin(), g.end(), e1) != g.end())
                      m.curvature
                        += 0.5 * (v[e0] - v[e1]).norm()
                           * std::acos(
                             std::clamp(f.n.dot(faces[j].n), -1.0, 1.0));
                  }
              }
          }
      }



      /** Drop the points that are no face's corner and renumber the
       * faces' loops. */
      template <class Faces>
      void
      keep_corners(std::vector<Eigen::Vector3d> &v, Faces &faces)
      {
        {
          std::vector<int>             index(v.size(), -1);
          std::vector<Eigen::Vector3d> corners;
          for (auto &f : faces)
            for (auto &m : f.loop)
              {
                if (index[m] < 0)
                  {
                    index[m] = corners.size();
                    corners.push_back(v[m]);
                  }
                m = index[m];
              }
          v = corners;
        }
      }
    } // namespace



    Shape::Shape(const ImpactorParameters &prm)
      : geometry(prm.geometry)
      , sphere(prm.geometry == "sphere")
    {
      const double D           = prm.diameter;
      const double V           = M_PI * D * D * D / 6;
      r                        = prm.edge_radius;
      info.equivalent_diameter = D;
      info.volume              = V;
      info.edge_radius         = sphere ? 0.5 * D : r;
      if (sphere)
        {
          info.surface_area         = M_PI * D * D;
          info.inscribed_radius     = 0.5 * D;
          info.circumscribed_radius = 0.5 * D;
          info.sieve_size           = D;
          return;
        }
      require(r >= 0 && r <= 0.5 * D,
              "Impactor/Edge radius",
              format_number(r),
              "it must lie in [0, Diameter/2] (at Diameter/2 the shape is "
              "the sphere)");
      require(prm.geometry != "random polyhedron" || prm.vertices >= 4,
              "Impactor/Random polyhedron vertices",
              std::to_string(prm.vertices),
              "a polyhedron needs at least 4");
      // Orientation first: the core is built as it strikes.
      if (prm.random_orientation)
        Q = random_rotation(prm.orientation_seed);
      else
        {
          const std::vector<double> e
            = parse_components(prm.euler_angles, 3, "Impactor/Euler angles");
          Q = euler_rotation(e[0] * M_PI / 180,
                             e[1] * M_PI / 180,
                             e[2] * M_PI / 180);
        }
      double enclosed = 0;
      v               = core_points(prm, &enclosed);
      // The entry to name when the points make no solid.
      const bool        from_file = prm.geometry == "mesh file";
      const std::string points_entry
        = from_file ? "Impactor/Mesh file" :
                      "Impactor/Random polyhedron aspect ratios";
      const std::string points_value
        = from_file ? prm.mesh_file : prm.aspect_ratios;
      for (auto &x : v)
        x = Q * x;
      faces = hull(v);
      require(faces.size() >= 4,
              points_entry,
              points_value,
              "the points are flat: no polyhedron");
      // Only the corners stay (a mesh file's points inside a face or on an
      // edge, or inside the hull, are none).
      keep_corners(v, faces);
      // Measures of the unit core; the centroid to the origin.
      HullMeasures m;
      for (const auto &f : faces)
        for (std::size_t a = 1; a + 1 < f.loop.size(); ++a)
          {
            const auto &p0 = v[f.loop[0]], &p1 = v[f.loop[a]],
                       &p2 = v[f.loop[a + 1]];
            const double t = p0.dot(p1.cross(p2)) / 6;
            m.volume += t;
            m.centroid += t * (p0 + p1 + p2) / 4;
          }
      require(m.volume > 1e-6,
              points_entry,
              points_value,
              "the hull of the points has no volume");
      m.centroid /= m.volume;
      if (from_file)
        info.convexity = enclosed / m.volume;
      for (auto &x : v)
        x -= m.centroid;
      for (auto &f : faces)
        f.h -= f.n.dot(m.centroid);
      add_area_and_curvature(v, faces, m);
      // Steiner: V(s) = V1 s^3 + S1 s^2 r + M1 s r^2 + 4/3 pi r^3.
      const auto volume = [&](const double s) {
        return m.volume * s * s * s + m.area * s * s * r
               + m.curvature * s * r * r + 4.0 / 3.0 * M_PI * r * r * r;
      };
      double lo = 0, hi = 1;
      while (volume(hi) < V && hi < 1e6)
        hi *= 2;
      for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it)
        (volume(0.5 * (lo + hi)) < V ? lo : hi) = 0.5 * (lo + hi);
      const double s = 0.5 * (lo + hi);
      for (auto &x : v)
        x *= s;
      for (auto &f : faces)
        f.h *= s;
      info.surface_area
        = m.area * s * s + 2 * m.curvature * s * r + 4 * M_PI * r * r;
      info.sphericity       = M_PI * D * D / info.surface_area;
      info.inscribed_radius = std::numeric_limits<double>::max();
      for (const auto &f : faces)
        info.inscribed_radius = std::min(info.inscribed_radius, f.h + r);
      for (const auto &x : v)
        info.circumscribed_radius
          = std::max(info.circumscribed_radius, x.norm() + r);
      info.sieve_size = sieve_size();
    }


    double
    Shape::sieve_size() const
    {
      // Sieve size: the smallest square a translation passes it through,
      // max(width along e1, width along e2) over directions d and the
      // square's turn about d (a Fibonacci sphere of 800 directions, 90
      // turns over the square's quarter period).
      double     size = std::numeric_limits<double>::max();
      const auto width
        = [&](const Eigen::Vector3d &e) { return support(e) + support(-e); };
      // The aperture of direction (polar th, azimuth ph) and turn t.
      const auto aperture
        = [&](const double th, const double ph, const double t) {
            const Eigen::Vector3d d(std::sin(th) * std::cos(ph),
                                    std::sin(th) * std::sin(ph),
                                    std::cos(th));
            const Eigen::Vector3d a(std::cos(th) * std::cos(ph),
                                    std::cos(th) * std::sin(ph),
                                    -std::sin(th));
            const Eigen::Vector3d b  = d.cross(a);
            const Eigen::Vector3d e1 = std::cos(t) * a + std::sin(t) * b;
            return std::max(width(e1), width(d.cross(e1)));
          };
      double             best[3] = {0, 0, 0};
      const unsigned int n_dir   = 800;
      for (unsigned int i = 0; i < n_dir; ++i)
        {
          const double          z   = 1 - (2 * i + 1.0) / n_dir;
          const double          phi = i * M_PI * (3 - std::sqrt(5.0));
          const Eigen::Vector3d d(std::sqrt(1 - z * z) * std::cos(phi),
                                  std::sqrt(1 - z * z) * std::sin(phi),
                                  z);
          const Eigen::Vector3d a
            = (std::abs(d[0]) < 0.9 ? Eigen::Vector3d::UnitX() :
                                      Eigen::Vector3d::UnitY())
                .cross(d)
                .normalized();
          const Eigen::Vector3d b = d.cross(a);
          for (unsigned int k = 0; k < 90; ++k)
            {
              const double          t  = k * M_PI / 180;
              const Eigen::Vector3d e1 = std::cos(t) * a + std::sin(t) * b,
                                    e2 = d.cross(e1);
              const double w           = std::max(width(e1), width(e2));
              if (w < size)
                {
                  size    = w;
                  best[0] = std::acos(std::clamp(z, -1.0, 1.0));
                  best[1] = std::atan2(d[1], d[0]);
                  // The turn of e1 from the polar frame's first axis.
                  const Eigen::Vector3d a0(std::cos(best[0])
                                             * std::cos(best[1]),
                                           std::cos(best[0])
                                             * std::sin(best[1]),
                                           -std::sin(best[0]));
                  best[2] = std::atan2(e1.dot(d.cross(a0)), e1.dot(a0));
                }
            }
        }
      // Then a compass search about the best sample, to 1e-12 rad.
      for (double step = 0.05; step > 1e-12; step *= 0.5)
        for (bool moved = true; moved;)
          {
            moved = false;
            for (int k = 0; k < 3; ++k)
              for (const double sgn : {-1.0, 1.0})
                {
                  double trial[3] = {best[0], best[1], best[2]};
                  trial[k] += sgn * step;
                  const double w = aperture(trial[0], trial[1], trial[2]);
                  if (w < size * (1 - 1e-15))
                    {
                      size = w;
                      std::copy(trial, trial + 3, best);
                      moved = true;
                    }
                }
          }
      return size;
    }



    double
    Shape::core_distance(const Eigen::Vector3d &x) const
    {
      // Outside a convex polyhedron the closest point lies on a face that
      // sees x: the face itself if x projects inside it, else its rim.
      double best    = std::numeric_limits<double>::max();
      bool   outside = false;
      for (const auto &f : faces)
        {
          const double s = f.n.dot(x) - f.h;
          if (s <= 0)
            continue;
          outside                  = true;
          const Eigen::Vector3d y  = x - s * f.n;
          bool                  in = true;
          for (std::size_t a = 0; a < f.loop.size() && in; ++a)
            {
              const auto &p0 = v[f.loop[a]],
                         &p1 = v[f.loop[(a + 1) % f.loop.size()]];
              in             = (p1 - p0).cross(y - p0).dot(f.n) >= 0;
            }
          if (in)
            best = std::min(best, s);
          else
            for (std::size_t a = 0; a < f.loop.size(); ++a)
              {
                const auto &p0 = v[f.loop[a]],
                           &p1 = v[f.loop[(a + 1) % f.loop.size()]];
                const double t
                  = std::clamp((x - p0).dot(p1 - p0) / (p1 - p0).squaredNorm(),
                               0.0,
                               1.0);
                best = std::min(best, (x - p0 - t * (p1 - p0)).norm());
              }
        }
      return outside ? best : 0.0;
    }



    double
    Shape::radial(const Eigen::Vector3d &u) const
    {
      if (sphere)
        return 0.5 * info.equivalent_diameter;
      // The distance to the core grows along the ray: bisect for r_e.
      double lo = 0, hi = info.circumscribed_radius * 1.01;
      for (int it = 0; it < 100 && hi - lo > 1e-14 * hi; ++it)
        {
          const double t                        = 0.5 * (lo + hi);
          (core_distance(t * u) <= r ? lo : hi) = t;
        }
      return 0.5 * (lo + hi);
    }



    Eigen::Vector3d
    Shape::support_point(const Eigen::Vector3d &u) const
    {
      const Eigen::Vector3d n = u.normalized();
      if (sphere)
        return 0.5 * info.equivalent_diameter * n;
      // The core's farthest vertex (an edge or face ahead: its centre).
      double best = -std::numeric_limits<double>::max();
      for (const auto &x : v)
        best = std::max(best, x.dot(n));
      Eigen::Vector3d c   = Eigen::Vector3d::Zero();
      int             cnt = 0;
      for (const auto &x : v)
        if (x.dot(n) >= best - 1e-9 * info.circumscribed_radius)
          {
            c += x;
            ++cnt;
          }
      return c / cnt + r * n;
    }



    double
    Shape::support(const Eigen::Vector3d &u) const
    {
      return support_point(u).dot(u.normalized());
    }



    bool
    Shape::mirror_symmetric(const int axis) const
    {
      if (sphere)
        return true;
      for (const auto &x : v)
        {
          Eigen::Vector3d y = x;
          y[axis]           = -y[axis];
          bool found        = false;
          for (const auto &z : v)
            found = found || (z - y).norm() < 1e-9 * info.circumscribed_radius;
          if (!found)
            return false;
        }
      return true;
    }
  } // namespace fem
} // namespace crater
