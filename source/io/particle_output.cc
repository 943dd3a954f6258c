#include <crater/io/particle_output.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace crater
{
  namespace io
  {
    namespace
    {
      std::string
      base64(const unsigned char *data, const std::size_t n)
      {
        static const char *t
          = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        std::string out;
        out.reserve(4 * ((n + 2) / 3));
        for (std::size_t i = 0; i < n; i += 3)
          {
            const unsigned int b0 = data[i];
            const unsigned int b1 = i + 1 < n ? data[i + 1] : 0;
            const unsigned int b2 = i + 2 < n ? data[i + 2] : 0;
            const unsigned int v  = (b0 << 16) | (b1 << 8) | b2;
            out += t[(v >> 18) & 63];
            out += t[(v >> 12) & 63];
            out += i + 1 < n ? t[(v >> 6) & 63] : '=';
            out += i + 2 < n ? t[v & 63] : '=';
          }
        return out;
      }

      /** A VTK binary data block: UInt32 byte count, then the data. */
      template <typename T>
      std::string
      encode(const std::vector<T> &values)
      {
        const std::uint32_t        bytes = values.size() * sizeof(T);
        std::vector<unsigned char> buf(sizeof(bytes) + bytes);
        std::memcpy(buf.data(), &bytes, sizeof(bytes));
        if (bytes > 0)
          std::memcpy(buf.data() + sizeof(bytes), values.data(), bytes);
        return base64(buf.data(), buf.size());
      }

      template <typename T>
      void
      data_array(std::ostream         &out,
                 const std::string    &name,
                 const char           *type,
                 const int             components,
                 const std::vector<T> &values)
      {
        out << "        <DataArray type=\"" << type << "\" Name=\"" << name
            << "\" NumberOfComponents=\"" << components
            << "\" format=\"binary\">\n"
            << encode(values) << "\n        </DataArray>\n";
      }
    } // namespace



    template <int dim>
    ParticleOutput<dim>::ParticleOutput(const std::string &directory,
                                        const std::string &base)
      : directory(directory)
      , base(base)
    {}



    template <int dim>
    std::string
    ParticleOutput<dim>::pvd_file() const
    {
      return directory + "/" + base + ".pvd";
    }



    template <int dim>
    void
    ParticleOutput<dim>::write(const sph::ParticleStorage<dim> &P,
                               const double                     time)
    {
      const unsigned int n = P.n_owned;
      char               name[64];
      std::snprintf(name,
                    sizeof(name),
                    "%s_%05u.vtu",
                    base.c_str(),
                    static_cast<unsigned int>(frames.size()));
      const std::string file = directory + "/" + name;

      std::vector<float>        pts(3 * n), vel(3 * n), stress(6 * n);
      std::vector<float>        rho(n), p(n), vm(n), e(n), D(n), eps(n), dP(n);
      std::vector<std::int32_t> fixed(n), id(n), body(n), conn(n), offs(n);
      std::vector<std::uint8_t> types(n, 1); // VTK_VERTEX
      for (unsigned int i = 0; i < n; ++i)
        {
          for (int d = 0; d < 3; ++d)
            {
              pts[3 * i + d] = d < dim ? P.x[i][d] : 0.f;
              vel[3 * i + d] = d < dim ? P.v[i][d] : 0.f;
            }
          // Full 3x3 deviator (plane strain: S_zz = -(S_xx + S_yy)).
          double S[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
          for (int a = 0; a < dim; ++a)
            for (int b = 0; b < dim; ++b)
              S[a][b] = P.S[i](a, b);
          if (dim == 2)
            S[2][2] = -(S[0][0] + S[1][1]);
          // ParaView's symmetric tensor order: XX, YY, ZZ, XY, YZ, XZ.
          const double sig[6] = {S[0][0] - P.p[i],
                                 S[1][1] - P.p[i],
                                 S[2][2] - P.p[i],
                                 S[0][1],
                                 S[1][2],
                                 S[0][2]};
          for (int k = 0; k < 6; ++k)
            stress[6 * i + k] = sig[k];
          double j2 = 0;
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
              j2 += 0.5 * S[a][b] * S[a][b];
          vm[i]    = std::sqrt(3.0 * j2);
          rho[i]   = P.rho[i];
          p[i]     = P.p[i];
          e[i]     = P.e[i];
          D[i]     = P.damage[i];
          eps[i]   = P.plastic_strain[i];
          dP[i]    = P.bulking_pressure[i];
          fixed[i] = P.fixed[i];
          id[i]    = P.id[i];
          body[i]  = P.body[i];
          conn[i]  = i;
          offs[i]  = i + 1;
        }

      std::ofstream out(file);
      if (!out)
        throw std::runtime_error("cannot write " + file);
      out << "<?xml version=\"1.0\"?>\n"
          << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
             "byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
          << "  <UnstructuredGrid>\n"
          << "    <FieldData>\n"
          << "      <DataArray type=\"Float64\" Name=\"TIME\" "
             "NumberOfTuples=\"1\" format=\"ascii\">"
          << std::setprecision(12) << time << "</DataArray>\n"
          << "    </FieldData>\n"
          << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n
          << "\">\n"
          << "      <PointData Vectors=\"velocity_m_per_s\">\n";
      data_array(out, "velocity_m_per_s", "Float32", 3, vel);
      data_array(out, "stress_Pa", "Float32", 6, stress);
      data_array(out, "von_mises_stress_Pa", "Float32", 1, vm);
      data_array(out, "pressure_Pa", "Float32", 1, p);
      data_array(out, "density_kg_per_m3", "Float32", 1, rho);
      data_array(out, "internal_energy_J_per_kg", "Float32", 1, e);
      data_array(out, "damage", "Float32", 1, D);
      data_array(out, "plastic_strain", "Float32", 1, eps);
      data_array(out, "bulking_pressure_Pa", "Float32", 1, dP);
      data_array(out, "fixed", "Int32", 1, fixed);
      data_array(out, "id", "Int32", 1, id);
      data_array(out, "body", "Int32", 1, body);
      out << "      </PointData>\n      <Points>\n";
      data_array(out, "Points", "Float32", 3, pts);
      out << "      </Points>\n      <Cells>\n";
      data_array(out, "connectivity", "Int32", 1, conn);
      data_array(out, "offsets", "Int32", 1, offs);
      data_array(out, "types", "UInt8", 1, types);
      out
        << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
      out.close();

      frames.emplace_back(time, name);
      std::ofstream pvd(pvd_file());
      pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" "
             "version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
      for (const auto &[t, f] : frames)
        pvd << "    <DataSet timestep=\"" << std::setprecision(12) << t
            << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
      pvd << "  </Collection>\n</VTKFile>\n";
    }

    template class ParticleOutput<2>;
    template class ParticleOutput<3>;
  } // namespace io
} // namespace crater
