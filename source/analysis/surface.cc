#include <crater/analysis/surface.h>
#include <crater/base/hdf5_image.h>
#include <crater/base/output_files.h>
#include <crater/base/time_series.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <hdf5.h>
#include <iomanip>
#include <limits>
#include <ostream>

namespace crater
{
  namespace analysis
  {
    template <int dim>
    HeightMap
    surface_heights(const sph::ParticleStorage<dim> &p,
                    const std::vector<bool>         &keep,
                    const double                     dx,
                    const double                    *lo,
                    const double                    *hi)
    {
      HeightMap m;
      m.h  = dx;
      m.x0 = lo[0];
      m.y0 = dim == 3 ? lo[1] : 0.0;
      m.nx = std::max<long>(1, std::lround((hi[0] - lo[0]) / dx));
      m.ny
        = dim == 3 ? std::max<long>(1, std::lround((hi[1] - lo[1]) / dx)) : 1;
      m.z.assign(m.nx * m.ny, -std::numeric_limits<double>::infinity());
      for (unsigned int k = 0; k < p.n_owned; ++k)
        {
          if (k < keep.size() && !keep[k])
            continue;
          const long i = std::floor((p.x[k][0] - m.x0) / dx);
          const long j = dim == 3 ? std::floor((p.x[k][1] - m.y0) / dx) : 0;
          if (i < 0 || j < 0 || i >= long(m.nx) || j >= long(m.ny))
            continue;
          double &z = m.z[j * m.nx + i];
          z         = std::max(z, p.x[k][dim - 1] + 0.5 * dx);
        }
      for (double &z : m.z)
        if (std::isinf(z))
          z = std::numeric_limits<double>::quiet_NaN();
      return m;
    }

    template HeightMap
    surface_heights<2>(const sph::ParticleStorage<2> &,
                       const std::vector<bool> &,
                       double,
                       const double *,
                       const double *);
    template HeightMap
    surface_heights<3>(const sph::ParticleStorage<3> &,
                       const std::vector<bool> &,
                       double,
                       const double *,
                       const double *);



    Roughness
    roughness(const HeightMap &m)
    {
      // The least-squares plane z = a + b x + c y (c = 0 for a profile)
      // through the cells' centres, from the normal equations.
      const bool      profile = m.ny == 1;
      const int       n_basis = profile ? 2 : 3;
      Eigen::Matrix3d A       = Eigen::Matrix3d::Zero();
      Eigen::Vector3d b       = Eigen::Vector3d::Zero();
      Roughness       r;
      const auto      centre = [&](const unsigned int i, const unsigned int j) {
        return Eigen::Vector3d(1,
                               m.x0 + (i + 0.5) * m.h,
                               profile ? 0.0 : m.y0 + (j + 0.5) * m.h);
      };
      for (unsigned int j = 0; j < m.ny; ++j)
        for (unsigned int i = 0; i < m.nx; ++i)
          if (const double z = m.z[j * m.nx + i]; !std::isnan(z))
            {
              const Eigen::Vector3d f = centre(i, j);
              A += f * f.transpose();
              b += f * z;
              ++r.n;
            }
      if (r.n < static_cast<unsigned int>(n_basis))
        return r;
      const Eigen::VectorXd plane
        = A.topLeftCorner(n_basis, n_basis).ldlt().solve(b.head(n_basis));
      double peak = -std::numeric_limits<double>::infinity(), pit = -peak;
      for (unsigned int j = 0; j < m.ny; ++j)
        for (unsigned int i = 0; i < m.nx; ++i)
          if (const double z = m.z[j * m.nx + i]; !std::isnan(z))
            {
              const double e = z - centre(i, j).head(n_basis).dot(plane);
              r.Sa += std::abs(e) / r.n;
              r.Sq += e * e / r.n;
              peak = std::max(peak, e);
              pit  = std::min(pit, e);
            }
      r.Sq = std::sqrt(r.Sq);
      r.Sz = peak - pit;
      return r;
    }



    void
    write_height_map(const HeightMap &m, const std::string &file)
    {
      TimeSeries csv(file);
      for (unsigned int j = 0; j < m.ny; ++j)
        for (unsigned int i = 0; i < m.nx; ++i)
          if (const double z = m.z[j * m.nx + i]; !std::isnan(z))
            {
              csv.add("x_m", m.x0 + (i + 0.5) * m.h);
              csv.add("y_m", m.ny > 1 ? m.y0 + (j + 0.5) * m.h : 0.0);
              csv.add("z_m", z);
              csv.end_row();
            }
      csv.close();
    }



    void
    write_height_map_hdf5(const HeightMap &m, const std::string &file)
    {
      const std::size_t n      = std::size_t(m.nx) * m.ny;
      double            lowest = std::numeric_limits<double>::infinity();
      for (const double z : m.z)
        if (!std::isnan(z))
          lowest = std::min(lowest, z);
      if (!std::isfinite(lowest))
        lowest = 0;
      std::vector<double> points(3 * n);
      for (unsigned int j = 0; j < m.ny; ++j)
        for (unsigned int i = 0; i < m.nx; ++i)
          {
            const std::size_t c = std::size_t(j) * m.nx + i;
            // A profile (one row: plane strain) in the x-y plane, the
            // height as y, as the particles' frames have it.
            const double height = std::isnan(m.z[c]) ? lowest : m.z[c];
            points[3 * c]       = m.x0 + (i + 0.5) * m.h;
            points[3 * c + 1]   = m.ny > 1 ? m.y0 + (j + 0.5) * m.h : height;
            points[3 * c + 2]   = m.ny > 1 ? height : 0.0;
          }
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      const hid_t h5 = create_hdf5_image();
      bool        ok = h5 >= 0;
      const auto  put =
        [&](const char *name, const double *data, const hsize_t columns) {
          const hsize_t dims[2] = {n, columns};
          const hid_t   space   = H5Screate_simple(2, dims, nullptr);
          const hid_t   set     = H5Dcreate2(h5,
                                       name,
                                       H5T_NATIVE_DOUBLE,
                                       space,
                                       H5P_DEFAULT,
                                       H5P_DEFAULT,
                                       H5P_DEFAULT);
          ok                    = ok && set >= 0
               && H5Dwrite(
                    set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data)
                    >= 0;
          if (set >= 0)
            H5Dclose(set);
          H5Sclose(space);
        };
      if (ok && n > 0)
        {
          put("points_m", points.data(), 3);
          put("height_m", m.z.data(), 1);
        }
      if (!ok)
        {
          if (h5 >= 0)
            H5Fclose(h5);
          throw OutputError("writing '" + file
                            + "' failed: HDF5 could not build it in memory");
        }
      write_hdf5_image(h5, file, false);
    }



    void
    write_height_map_xdmf(
      const std::vector<std::pair<unsigned int, std::string>> &frames,
      const unsigned int                                       nx,
      const unsigned int                                       ny,
      const std::string                                       &file)
    {
      const std::size_t n = std::size_t(nx) * ny;
      write_file(file, [&](std::ostream &out) {
        out << "<?xml version=\"1.0\" ?>\n"
            << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
            << "<Xdmf Version=\"3.0\">\n  <Domain>\n"
            << "    <Grid Name=\"height maps\" GridType=\"Collection\" "
               "CollectionType=\"Temporal\">\n";
        for (const auto &[k, f] : frames)
          out
            << "      <Grid Name=\"after " << k
            << " impacts\" GridType=\"Uniform\">\n"
            << "        <Time Value=\"" << k << "\"/>\n"
            << "        <Topology TopologyType=\"2DSMesh\" Dimensions=\"" << ny
            << " " << nx << "\"/>\n"
            << "        <Geometry GeometryType=\"XYZ\">\n"
            << "          <DataItem Dimensions=\"" << n
            << " 3\" NumberType=\"Float\" Precision=\"8\" "
               "Format=\"HDF\">"
            << f << ":/points_m</DataItem>\n"
            << "        </Geometry>\n"
            << "        <Attribute Name=\"height_m\" AttributeType=\"Scalar\" "
               "Center=\"Node\">\n"
            << "          <DataItem Dimensions=\"" << n
            << " 1\" NumberType=\"Float\" Precision=\"8\" "
               "Format=\"HDF\">"
            << f << ":/height_m</DataItem>\n"
            << "        </Attribute>\n"
            << "      </Grid>\n";
        out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
      });
    }
  } // namespace analysis
} // namespace crater
