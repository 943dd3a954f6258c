#include <crater/base/checkpoint.h>
#include <crater/base/input.h>
#include <crater/base/parameters.h>
#include <crater/material/material.h>
#include <crater/sph/artificial_stress.h>
#include <crater/sph/solver.h>

#include <deal.II/base/parameter_handler.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <type_traits>

namespace crater
{
  namespace sph
  {
    void
    SolverParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      declare_entries<SolverParameters>(prm, "SPH");
    }



    void
    SolverParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      read_entries(prm, "SPH", *this);
      require_positive(spacing, "SPH/Particle spacing");
      require_positive(cfl_number, "SPH/CFL number");
    }



    template <int dim>
    Solver<dim>::Solver(const SolverParameters    &parameters,
                        const material::Material  &material,
                        ParticleStorage<dim>      &particles,
                        const SymmetryPlanes<dim> &symmetry,
                        Domain<dim>               *domain)
      : prm(parameters)
      , material(material)
      , P(particles)
      , symmetry(symmetry)
      , domain(domain ? domain : &one_rank)
      , W(parameters.smoothing_length())
    {
      // One rank without a Domain: it owns everything (counts for the
      // checkpoints).
      if (!domain && P.n_ghost() == 0)
        one_rank.distribute(P);
      w_dp = W.value(prm.spacing);
      // A crack cannot be narrower than the kernel's support: the strain of
      // an opening layer spreads over 2h, the crack band's width.
      band_width = 2 * prm.smoothing_length();
    }



    namespace
    {
      /**
       * The components of a force or of a tensor's column as one SIMD
       * register (GCC vector extension; 3D pads a fourth lane): the pair
       * loop's 3x3 algebra in a few vector operations, each lane computing
       * exactly the scalar expression, so the results are the same to the
       * bit.
       */
      typedef double v2d __attribute__((vector_size(16)));
      typedef double v4d __attribute__((vector_size(32)));
      template <int dim>
      using Lanes = std::conditional_t<dim == 3, v4d, v2d>;

      /** Column b of the column-major dim x dim tensor at @p t, read in
       * whole vectors and never past the tensor: in 3D the padding lane
       * holds another entry (never used). */
      template <int dim>
      inline Lanes<dim>
      column(const double *t, const int b)
      {
        Lanes<dim> c;
        if constexpr (dim == 2)
          std::memcpy(&c, t + 2 * b, sizeof(c));
        else if (b < 2)
          std::memcpy(&c, t + 3 * b, sizeof(c));
        else
          {
            // Entries 5..8, moved down one lane.
            std::memcpy(&c, t + 5, sizeof(c));
            typedef long long v4i __attribute__((vector_size(32)));
            c = __builtin_shuffle(c, v4i{1, 2, 3, 3});
          }
        return c;
      }

      /** List entries a pair loop takes at a time (its kernel values on the
       * stack). */
      constexpr unsigned int pair_chunk = 128;

      /**
       * Call body(j, r, r2, w, F) for each neighbour j of a particle at @p xi
       * within the kernel's support, in the list's order (entries [begin,
       * end) of @p nbr): r = x_i - x_j, r2 = |r|^2, w = W(|r|), F = W'/|r|.
       * The kernel values come in chunks from one vectorised pass; they are
       * not kept per pair, which would cost 16 bytes a pair written and read
       * back from memory every step.
       */
      template <int dim, typename Body>
      inline void
      for_each_pair(const CubicSplineKernel<dim> &W,
                    const double                  r2max,
                    const double                 *xi,
                    const Vec<dim>               *x,
                    const unsigned int           *nbr,
                    const unsigned int            begin,
                    const unsigned int            end,
                    Body                        &&body)
      {
        for (unsigned int k0 = begin; k0 < end; k0 += pair_chunk)
          {
            const unsigned int nk = std::min(pair_chunk, end - k0);
            double             r2s[pair_chunk], w[pair_chunk], F[pair_chunk];
            for (unsigned int l = 0; l < nk; ++l)
              {
                const unsigned int j = nbr[k0 + l];
                r2s[l]               = 0;
                for (int a = 0; a < dim; ++a)
                  r2s[l] += (xi[a] - x[j][a]) * (xi[a] - x[j][a]);
              }
            W.values_and_gradient_factors(nk, r2s, w, F);
            for (unsigned int l = 0; l < nk; ++l)
              {
                if (r2s[l] >= r2max)
                  continue;
                const unsigned int j = nbr[k0 + l];
                double             r[dim];
                for (int a = 0; a < dim; ++a)
                  r[a] = xi[a] - x[j][a];
                body(j, r, r2s[l], w[l], F[l]);
              }
          }
      }

      template <int dim>
      inline Eigen::Matrix3d
      embed(const Mat<dim> &m)
      {
        Eigen::Matrix3d M                    = Eigen::Matrix3d::Zero();
        M.template topLeftCorner<dim, dim>() = m;
        return M;
      }

      /** 3x3 deviatoric stress of particle i (plane strain: S_zz). */
      template <int dim>
      inline Eigen::Matrix3d
      deviator3(const Mat<dim> &s)
      {
        Eigen::Matrix3d S = embed<dim>(s);
        if (dim == 2)
          S(2, 2) = -(s(0, 0) + s(1, 1));
        return S;
      }
    } // namespace



    template <int dim>
    void
    Solver<dim>::refresh_neighbors(const double max_displacement)
    {
      const double skin = prm.skin_factor * W.smoothing_length();
      if (list.n_builds() == 0 || max_displacement > 0.5 * skin)
        rebuild_lists();
      else
        {
          domain->update_halo_kinematics(P);
          SymmetryPlanes<dim>::update_kinematics(P);
        }
    }



    template <int dim>
    void
    Solver<dim>::rebuild_lists(const bool zone_neighbours_only)
    {
      const double skin   = prm.skin_factor * W.smoothing_length();
      const double radius = W.support_radius() + skin;
      P.clear_ghosts();
      domain->make_halo(P, radius, symmetry.get_planes());
      symmetry.make_ghosts(P, radius);
      list.build(P,
                 radius,
                 zone_mask.empty() ? nullptr : zone_mask.data(),
                 zone_neighbours_only);
    }



    template <int dim>
    material::PointState
    Solver<dim>::load_state(const unsigned int i) const
    {
      material::PointState s;
      s.S                  = deviator3<dim>(P.S[i]);
      s.pressure           = P.p[i];
      s.damage             = P.damage[i];
      s.plastic_strain     = P.plastic_strain[i];
      s.bulking_pressure   = P.bulking_pressure[i];
      s.tensile_damage     = P.tensile_damage[i];
      s.flaw_strain        = P.flaw_strain[i];
      s.tensile_strain_max = P.tensile_strain_max[i];
      s.flow_tension_max   = P.flow_tension_max[i];
      s.fracture_energy    = P.fracture_energy[i];
      s.damage_driver      = P.damage_driver[i];
      s.nonlocal_driver    = nonlocal ? nonlocal_driver[i] : 0.0;
      s.length             = band_width;
      // A surface particle carries dx^(dim-1) of the surface (a ring 2 pi r
      // dx): its volume over dx.
      s.surface_per_volume = P.surface[i] ? 1 / prm.spacing : 0.0;
      return s;
    }



    template <int dim>
    void
    Solver<dim>::store_state(const unsigned int          i,
                             const material::PointState &s)
    {
      P.S[i]                  = s.S.template topLeftCorner<dim, dim>();
      P.p[i]                  = s.pressure;
      P.damage[i]             = s.damage;
      P.plastic_strain[i]     = s.plastic_strain;
      P.bulking_pressure[i]   = s.bulking_pressure;
      P.tensile_damage[i]     = s.tensile_damage;
      P.tensile_strain_max[i] = s.tensile_strain_max;
      P.flow_tension_max[i]   = s.flow_tension_max;
      P.fracture_energy[i]    = s.fracture_energy;
      P.damage_driver[i]      = s.damage_driver;
    }



    template <int dim>
    void
    Solver<dim>::initialise()
    {
      // The history every point starts with (flaws), from its volume and
      // stable number: plane strain counts one spacing of thickness. Fixed
      // particles (clamps, grips) move as prescribed and draw none.
      const double rho0 = material.reference_density();
      for (unsigned int i = 0; i < P.n_owned; ++i)
        {
          if (P.fixed[i])
            continue;
          material::PointState s = load_state(i);
          // A plane-strain particle is one spacing thick; an axisymmetric
          // one is its whole ring.
          const double thickness
            = prm.geometry == Geometry::plane_strain ? prm.spacing : 1.0;
          material.initialise_point(s, P.m[i] / rho0 * thickness, P.id[i]);
          P.flaw_strain[i] = s.flaw_strain;
          store_state(i, s);
        }
      if (material.damage_length() > 0)
        {
          nonlocal
            = std::make_unique<NonlocalAverage<dim>>(P,
                                                     material.damage_length(),
                                                     prm.geometry,
                                                     symmetry.get_planes(),
                                                     rho0);
          nonlocal_driver.assign(P.n_owned, 0.0);
        }
      refresh_neighbors(1e300);
      compute_rates_and_stress(0.0);
      domain->update_halo_stress(P);
      SymmetryPlanes<dim>::update_stress(P);
      compute_accelerations(0.0);
      // The dashpots exist from the start (at rest: no force), so that a
      // checkpoint written before the first step holds every one of them.
      absorbing_da.assign(P.absorbing.size(), Vec<dim>::Zero());
    }



    template <int dim>
    double
    Solver<dim>::signal_speed() const
    {
      double             smax = 0, sall = 0;
      const unsigned int n = n_active();
#pragma omp parallel for schedule(static) reduction(max : smax, sall)
      for (unsigned int k = 0; k < n; ++k)
        {
          const unsigned int i = active_index(k);
          const double       c = wave_speed(i);
          smax = std::max(smax, (has_neighbours(i) ? c : 0.0) + P.v[i].norm());
          sall = std::max(sall, c + P.v[i].norm());
        }
      return combined_signal_speed(smax, sall);
    }



    template <int dim>
    double
    Solver<dim>::wave_speed(const unsigned int i) const
    {
      material::PointState s;
      s.damage = P.damage[i];
      return material.longitudinal_wave_speed(s, P.rho[i]);
    }



    template <int dim>
    double
    Solver<dim>::combined_signal_speed(const double with_neighbours,
                                       const double all) const
    {
      // Everything isolated (a lone particle): the plain rule.
      const double s = domain->max(with_neighbours);
      return s > 0 ? s : domain->max(all);
    }



    template <int dim>
    double
    Solver<dim>::stable_time_step() const
    {
      const double s
        = cached_signal_speed >= 0 ? cached_signal_speed : signal_speed();
      return prm.cfl_number * W.smoothing_length() / s;
    }



    template <int dim>
    double
    Solver<dim>::ring_radius(const unsigned int i) const
    {
      return std::max(std::abs(P.x[i][0]), 0.25 * W.smoothing_length());
    }



    template <int dim>
    const double *
    Solver<dim>::pair_masses()
    {
      if (!prm.axisymmetric())
        return P.m.data();
      // A ring's mass per unit length of circumference, rho dA: the plane
      // sums of the meridian weigh each neighbour with it (ghosts too: a
      // mirror across the axis is the same ring).
      area_mass.resize(P.size());
      for (unsigned int k = 0; k < P.size(); ++k)
        area_mass[k] = P.m[k] / (2 * M_PI * ring_radius(k));
      return area_mass.data();
    }



    template <int dim>
    void
    Solver<dim>::compute_rates_and_stress(const double dt)
    {
      const unsigned int  n       = P.n_owned;
      const unsigned int  n_steps = n_active();
      const unsigned int *nbr     = list.data();
      const Vec<dim>     *x       = P.x.data();
      const Vec<dim>     *v       = P.v.data();
      const double       *m       = pair_masses();
      const double       *rho     = P.rho.data();
      const double        r2max   = W.support_radius() * W.support_radius();
      const bool          correct = prm.kernel_gradient_correction;
      const bool          axisym  = prm.axisymmetric();
      const bool          xsph    = prm.xsph_eps > 0;
      const bool          art     = prm.artificial_stress;
      rho_next.resize(n);
      if (nonlocal && dt > 0)
        nonlocal->average(P.damage_driver.data(), nonlocal_driver.data());

#pragma omp parallel for schedule(static)
      for (unsigned int k = 0; k < n_steps; ++k)
        {
          const unsigned int i = active_index(k);
          // G = sum m_j (v_j - v_i) gradW^T, M = sum m_j F r r^T, column
          // by column in SIMD lanes (each lane the scalar sum).
          Lanes<dim> Gc[dim] = {}, Mc[dim] = {}, xsv = {};
          double     xi[dim], vi[dim];
          for (int a = 0; a < dim; ++a)
            {
              xi[a] = x[i][a];
              vi[a] = v[i][a];
            }
          for_each_pair<dim>(W,
                             r2max,
                             xi,
                             x,
                             nbr,
                             list.begin(i),
                             list.end(i),
                             [&](const unsigned int j,
                                 const double      *r,
                                 const double,
                                 const double w,
                                 const double F) {
                               const double mF = m[j] * F;
                               double       g[dim];
                               Lanes<dim>   gv = {}, dv = {};
                               for (int a = 0; a < dim; ++a)
                                 {
                                   g[a]  = mF * r[a];
                                   gv[a] = g[a];
                                   dv[a] = v[j][a] - vi[a];
                                 }
                               for (int b = 0; b < dim; ++b)
                                 Gc[b] += dv * g[b];
                               if (correct)
                                 for (int b = 0; b < dim; ++b)
                                   Mc[b] += gv * r[b];
                               if (xsph)
                                 {
                                   const double s
                                     = 2.0 * m[j] / (rho[i] + rho[j]) * w;
                                   xsv += s * dv;
                                 }
                             });

          // Correction C = [sum (m_j/rho_i) gradW (x_j - x_i)^T]^-1, which is
          // -M/rho_i; fall back to none where it is near singular
          // (isolated particles).
          Mat<dim> C = Mat<dim>::Identity();
          if (correct)
            {
              Mat<dim> A;
              for (int a = 0; a < dim; ++a)
                for (int b = 0; b < dim; ++b)
                  A(a, b) = -Mc[b][a] / rho[i];
              const double det = A.determinant();
              if (std::abs(det) > 1e-3)
                C = A.inverse();
            }
          Mat<dim> Gm;
          for (int a = 0; a < dim; ++a)
            {
              P.xsph[i][a] = xsv[a];
              for (int b = 0; b < dim; ++b)
                Gm(a, b) = Gc[b][a];
            }
          const Mat<dim> L = (Gm * C.transpose()) / rho[i];
          P.L[i]           = L;

          if (dt > 0)
            {
              // The material's 3D gradient: a ring also stretches around
              // the axis at v_r / r.
              Eigen::Matrix3d L3 = embed<dim>(L);
              if (axisym)
                L3(2, 2) = vi[0] / ring_radius(i);
              // Continuity with the half-step velocity.
              const double rho_new = rho[i] * (1.0 - dt * L3.trace());

              material::PointState  s = load_state(i);
              const Eigen::Matrix3d sigma_old
                = s.S - s.pressure * Eigen::Matrix3d::Identity();
              material.update(s, L3, rho_new, dt);
              const Eigen::Matrix3d sigma_new
                = s.S - s.pressure * Eigen::Matrix3d::Identity();

              // Stress power with the trapezoidal stress: exact strain energy
              // of a linear elastic step.
              const Eigen::Matrix3d D = 0.5 * (L3 + L3.transpose());
              const double          w
                = 0.5 * ((sigma_old + sigma_new).cwiseProduct(D)).sum();
              P.e[i] += dt * w * 2.0 / (rho[i] + rho_new);

              rho_next[i] = rho_new;
              store_state(i, s);
            }
          else
            {
              // Start-up: pressure from the initial density, no step.
              material::PointState s = load_state(i);
              material.update(s, Eigen::Matrix3d::Zero(), rho[i], 0.0);
              P.p[i]      = s.pressure;
              rho_next[i] = rho[i];
            }

          material::PointState s;
          s.damage = P.damage[i];
          P.c[i]   = material.bulk_sound_speed(s, rho_next[i]);

          const Mat<dim> sigma    = P.S[i] - P.p[i] * Mat<dim>::Identity();
          const double   inv_rho2 = 1.0 / (rho_next[i] * rho_next[i]);
          P.B[i]                  = (sigma * inv_rho2) * C;
          P.R[i]
            = art ?
                artificial_stress<dim>(sigma,
                                       prm.artificial_stress_eps,
                                       prm.artificial_stress_eps_compression,
                                       rho_next[i]) :
                Mat<dim>::Zero();
        }
      // Densities are read as neighbour values above (XSPH): commit them
      // only now, so no thread sees another's half-updated state.
      if (zone_mask.empty())
        std::copy(rho_next.begin(), rho_next.begin() + n, P.rho.begin());
      else
        for (const unsigned int i : zone_list)
          P.rho[i] = rho_next[i];
    }



    template <int dim>
    void
    Solver<dim>::compute_accelerations(const double dt)
    {
      if (prm.axisymmetric())
        accelerations<true>(dt);
      else
        accelerations<false>(dt);
    }



    template <int dim>
    template <bool rings>
    void
    Solver<dim>::accelerations(const double dt)
    {
      const unsigned int  n   = n_active();
      const unsigned int *nbr = list.data();
      const Vec<dim>     *x   = P.x.data();
      const Vec<dim>     *v   = P.v.data();
      // The masses compute_rates_and_stress used at these positions.
      const double   *m      = rings ? area_mass.data() : P.m.data();
      const double   *rho    = P.rho.data();
      const double   *c      = P.c.data();
      const Mat<dim> *B      = P.B.data();
      const Mat<dim> *R      = P.R.data();
      const double    h      = W.smoothing_length();
      const double    r2max  = W.support_radius() * W.support_radius();
      const double    eta2h2 = prm.av_eta * prm.av_eta * h * h;
      const double    alpha = prm.av_alpha, beta = prm.av_beta;
      const bool      art     = prm.artificial_stress;
      const double    inv_wdp = 1.0 / w_dp;
      const double    n_exp   = prm.artificial_stress_n;
      const bool      int_exp = (n_exp == 4.0);

#pragma omp parallel for schedule(static)
      for (unsigned int k = 0; k < n; ++k)
        {
          const unsigned int i = active_index(k);
          // Plain fixed-size arithmetic, the force components and the
          // tensors' columns in SIMD lanes: Eigen's expression templates do
          // not always inline in this loop, and it is most of the run time.
          Lanes<dim> accv = {};
          double     heat = 0;
          double     xi[dim], vi[dim];
          Lanes<dim> Bc[dim], Rc[dim]; // columns of B_i and R_i
          for (int a = 0; a < dim; ++a)
            {
              xi[a] = x[i][a];
              vi[a] = v[i][a];
              Bc[a] = column<dim>(B[i].data(), a);
              Rc[a] = column<dim>(R[i].data(), a);
            }
          const double ci = c[i], rhoi = rho[i];
          // Rings: the force is the adjoint of the velocity gradient and
          // hoop rate (doc/theory.md): neighbour j's stress weighs r_j /
          // r_i (a mirror across the axis with its radius |x|, capped as
          // in the masses, so that r_j / r_i = m_j mu_i / (m_i mu_j)), and
          // the hoop stress pulls toward the axis.
          const double inv_ri = rings ? 1.0 / ring_radius(i) : 0.0;
          for_each_pair<dim>(
            W,
            r2max,
            xi,
            x,
            nbr,
            list.begin(i),
            list.end(i),
            [&](const unsigned int j,
                const double      *r,
                const double       r2,
                const double       w,
                const double       F) {
              double     g[dim], vij[dim];
              Lanes<dim> gv = {};
              double     vr = 0;
              for (int a = 0; a < dim; ++a)
                {
                  g[a]   = F * r[a]; // grad_i W_ij
                  gv[a]  = g[a];
                  vij[a] = vi[a] - v[j][a];
                  vr += vij[a] * r[a];
                }
              // f = (B_i + B_j) g, column by column (B column major).
              const double                 *Bj = B[j].data();
              [[maybe_unused]] const double ratio
                = rings ? ring_radius(j) * inv_ri : 1.0;
              Lanes<dim> fv = {};
              for (int b = 0; b < dim; ++b)
                if constexpr (rings)
                  fv += (Bc[b] + ratio * column<dim>(Bj, b)) * g[b];
                else
                  fv += (Bc[b] + column<dim>(Bj, b)) * g[b];
              if (art)
                {
                  const double  q  = w * inv_wdp;
                  const double  q2 = q * q;
                  const double  fn = int_exp ? q2 * q2 : std::pow(q, n_exp);
                  const double *Rj = R[j].data();
                  Lanes<dim>    uv = {};
                  for (int b = 0; b < dim; ++b)
                    if constexpr (rings)
                      uv += (Rc[b] + ratio * column<dim>(Rj, b)) * g[b];
                    else
                      uv += (Rc[b] + column<dim>(Rj, b)) * g[b];
                  fv += fn * uv;
                  double vu = 0;
                  for (int a = 0; a < dim; ++a)
                    vu += vij[a] * uv[a];
                  heat -= 0.5 * m[j] * fn * vu;
                }
              {
                // Monaghan viscosity, branch-free: mu = 0 (so Pi = 0) for
                // separating pairs.
                // One division for 1/(r^2 + eta^2 h^2) and 2/(rho_i +
                // rho_j).
                const double den  = r2 + eta2h2;
                const double rsum = rhoi + rho[j];
                const double d    = 1.0 / (den * rsum);
                const double mu   = h * std::min(vr, 0.0) * (d * rsum);
                double Pi = (-alpha * 0.5 * (ci + c[j]) * mu + beta * mu * mu)
                            * 2.0 * (d * den);
                if constexpr (rings)
                  Pi *= 0.5 * (1 + ratio); // the pair's mean ring
                fv -= Pi * gv;
                double vg = 0;
                for (int a = 0; a < dim; ++a)
                  vg += vij[a] * g[a];
                heat += 0.5 * m[j] * Pi * vg;
              }
              accv += m[j] * fv;
            });
          double acc[dim];
          for (int a = 0; a < dim; ++a)
            acc[a] = accv[a];
          if constexpr (rings)
            {
              // The hoop stress sigma_tt = S_tt - p, S_tt = -(S_rr + S_zz),
              // pulls the ring toward the axis: -sigma_tt / (rho r).
              const Mat<dim> &S = P.S[i];
              acc[0] += (S(0, 0) + S(1, 1) + P.p[i]) * inv_ri / rhoi;
            }
          // A fixed particle keeps the glass's force on it (the kicks skip
          // it): its support's reaction is the glass's external impulse.
          for (int a = 0; a < dim; ++a)
            P.a[i][a] = acc[a];
          P.e_dot[i] = heat;
          if (dt > 0)
            P.e[i] += dt * heat;
        }
    }



    template <int dim>
    void
    Solver<dim>::kick_and_drift(const double dt)
    {
      const unsigned int n    = n_active();
      const double       xeps = prm.xsph_eps;
      const Vec<dim>    *x0   = list.positions_at_build();
      double             d2   = 0; // largest squared move since the build
      // The dashpots' share of this half-kick (their force is part of a).
      absorbed_energy += absorbed_work(0.5 * dt);
      add_external_impulse(0.5 * dt);
#pragma omp parallel for schedule(static) reduction(max : d2)
      for (unsigned int k = 0; k < n; ++k)
        {
          const unsigned int i = active_index(k);
          if (!P.fixed[i])
            {
              P.v[i] += (0.5 * dt) * P.a[i];
              P.x[i] += dt * (P.v[i] + xeps * P.xsph[i]);
            }
          else
            P.x[i] += dt * P.v[i]; // prescribed motion
          d2 = std::max(d2, (P.x[i] - x0[i]).squaredNorm());
        }
      refresh_neighbors(std::sqrt(domain->max(d2)));
    }



    template <int dim>
    void
    Solver<dim>::compute_forces(const double dt)
    {
      compute_rates_and_stress(dt);
      domain->update_halo_stress(P);
      SymmetryPlanes<dim>::update_stress(P);
      compute_accelerations(dt);
      // Absorbing faces: dashpots on the half-step velocity.
      add_boundary_accelerations();
    }



    template <int dim>
    void
    Solver<dim>::add_boundary_accelerations()
    {
      const auto dashpot = [&](const auto &b) {
        const Vec<dim> &v  = P.v[b.i];
        Vec<dim>        da = -b.shear_rate * v;
        da[b.axis]         = -b.normal_rate * v[b.axis];
        return da;
      };
      absorbing_da.resize(P.absorbing.size());
      for (unsigned int k = 0; k < P.absorbing.size(); ++k)
        {
          const auto &b = P.absorbing[k];
          // A frozen particle (outside an active zone) feels none.
          absorbing_da[k] = zone_mask.empty() || zone_mask[b.i] == 1 ?
                              dashpot(b) :
                              Vec<dim>::Zero();
          P.a[b.i] += absorbing_da[k];
        }
      zone_da.resize(zone_absorbing.size());
      for (unsigned int k = 0; k < zone_absorbing.size(); ++k)
        {
          const auto    &b = zone_absorbing[k];
          const Vec<dim> u = P.x[b.i] - zone_anchor[k];
          Vec<dim>       s = -zone_spring[k][1] * u;
          s[b.axis]        = -zone_spring[k][0] * u[b.axis];
          zone_da[k]       = dashpot(b) + s;
          P.a[b.i] += zone_da[k];
        }
      for (unsigned int k = 0; k < support_i.size(); ++k)
        P.a[support_i[k]] += support_a[k];
    }



    template <int dim>
    void
    Solver<dim>::kick(const double dt)
    {
      const unsigned int n = n_active();
      absorbed_energy += absorbed_work(0.5 * dt);
      add_external_impulse(0.5 * dt);
      // Second half-kick, and the signal speed for the next step's dt.
      double smax = 0, sall = 0;
#pragma omp parallel for schedule(static) reduction(max : smax, sall)
      for (unsigned int k = 0; k < n; ++k)
        {
          const unsigned int i = active_index(k);
          if (!P.fixed[i])
            P.v[i] += (0.5 * dt) * P.a[i];
          const double c = wave_speed(i);
          smax = std::max(smax, (has_neighbours(i) ? c : 0.0) + P.v[i].norm());
          sall = std::max(sall, c + P.v[i].norm());
        }
      cached_signal_speed = combined_signal_speed(smax, sall);
      current_time += dt;
    }



    template <int dim>
    void
    Solver<dim>::advance(const double dt)
    {
      kick_and_drift(dt);
      compute_forces(dt);
      kick(dt);
    }



    template <int dim>
    void
    Solver<dim>::restart_accelerations()
    {
      compute_accelerations(0.0);
      add_boundary_accelerations();
    }



    template <int dim>
    void
    Solver<dim>::set_active_zone(const Vec<dim>          &lo,
                                 const Vec<dim>          &hi,
                                 const Vec<dim>          &source,
                                 const std::vector<bool> *carried_off)
    {
      AssertThrow(domain->n_ranks() == 1 && symmetry.empty()
                    && !prm.axisymmetric(),
                  dealii::ExcMessage(
                    "an active zone runs on one rank, without symmetry "
                    "planes, in 3D or plane strain"));
      const unsigned int n = P.n_owned;
      forget_zone();
      zone_lo = lo;
      zone_hi = hi;
      zone_mask.assign(n, 0);
      for (unsigned int i = 0; i < n; ++i)
        {
          bool inside = true;
          for (int d = 0; d < dim; ++d)
            inside = inside && P.x[i][d] >= lo[d] && P.x[i][d] <= hi[d];
          if (carried_off && i < carried_off->size() && (*carried_off)[i])
            zone_mask[i] = 2; // gone: no neighbour, no support
          else if (inside)
            {
              zone_mask[i] = 1;
              zone_list.push_back(i);
            }
        }

      // Frozen glass about the zone: its cut faces and its support, from
      // the lists with every neighbour but the glass carried off. None (an
      // unbounded zone: only glass carried off) gives neither.
      if (std::find(zone_mask.begin(), zone_mask.end(), 0) != zone_mask.end())
        {
          rebuild_lists(false);
          add_cut_faces(lo, hi, source);
          add_frozen_support();
        }
      else
        rebuild_lists(true);
      // The accelerations of the next half-kick, at the present velocities.
      compute_accelerations(0.0);
      add_boundary_accelerations();
      cached_signal_speed = signal_speed();
    }



    template <int dim>
    void
    Solver<dim>::add_cut_faces(const Vec<dim> &lo,
                               const Vec<dim> &hi,
                               const Vec<dim> &source)
    {
      // Which faces are cut: a frozen neighbour of a zone particle lies
      // beyond them (debris beyond the block's own side is no neighbour).
      const unsigned int n           = P.n_owned;
      const double       dx          = prm.spacing;
      const double       r2          = W.support_radius() * W.support_radius();
      bool               cut[dim][2] = {};
      for (const unsigned int i : zone_list)
        for (unsigned int k = list.begin(i); k < list.end(i); ++k)
          if (const unsigned int j = list.data()[k];
              j < n && zone_mask[j] == 0
              && (P.x[i] - P.x[j]).squaredNorm() < r2)
            for (int d = 0; d < dim; ++d)
              {
                cut[d][0] = cut[d][0] || P.x[j][d] < lo[d];
                cut[d][1] = cut[d][1] || P.x[j][d] > hi[d];
              }

      // On each cut face's outermost layer, a spacing deep: dashpots of the
      // reference wave speeds (as an absorbing face of the block) and
      // springs alpha G / R per unit area (K / m = alpha c_S^2 / (R dx)) to
      // the particles' places now.
      material::PointState s0;
      const double         rho0 = material.reference_density();
      const double         cl   = material.longitudinal_wave_speed(s0, rho0);
      const double         cb   = material.bulk_sound_speed(s0, rho0);
      const double cs = std::sqrt(std::max(0.75 * (cl * cl - cb * cb), 0.0));
      const double alpha_n = dim == 3 ? 4.0 / 3.0 : 1.0,
                   alpha_t = dim == 3 ? 2.0 / 3.0 : 0.5;
      for (int d = 0; d < dim; ++d)
        for (const bool high : {false, true})
          if (cut[d][high])
            for (const unsigned int i : zone_list)
              if (!P.fixed[i]
                  && (high ? P.x[i][d] > hi[d] - dx : P.x[i][d] < lo[d] + dx))
                {
                  const double R
                    = std::max((P.x[i] - source).norm(), prm.spacing);
                  zone_absorbing.push_back({i, d, cl / dx, cs / dx});
                  zone_spring.push_back({alpha_n * cs * cs / (R * dx),
                                         alpha_t * cs * cs / (R * dx)});
                  zone_anchor.push_back(P.x[i]);
                }
    }



    template <int dim>
    void
    Solver<dim>::add_frozen_support()
    {
      // The frozen glass's support: the zone particles' accelerations with
      // every neighbour less those with the zone's alone, at this state and
      // at rest (the viscosity of a still ringing glass is no support; a
      // fixed particle's force is its clamp's).
      const unsigned int    n = P.n_owned;
      std::vector<Vec<dim>> v_now(P.v.begin(), P.v.begin() + n), a_whole;
      std::fill(P.v.begin(), P.v.begin() + n, Vec<dim>::Zero());
      compute_accelerations(0.0);
      for (const unsigned int i : zone_list)
        a_whole.push_back(P.a[i]);
      rebuild_lists(true);
      compute_accelerations(0.0);
      for (unsigned int k = 0; k < zone_list.size(); ++k)
        if (const unsigned int i = zone_list[k];
            !P.fixed[i] && a_whole[k] != P.a[i])
          {
            support_i.push_back(i);
            support_a.push_back(a_whole[k] - P.a[i]);
          }
      std::copy(v_now.begin(), v_now.end(), P.v.begin());
    }



    template <int dim>
    void
    Solver<dim>::forget_zone()
    {
      zone_mask.clear();
      zone_list.clear();
      zone_absorbing.clear();
      zone_da.clear();
      zone_spring.clear();
      zone_anchor.clear();
      support_i.clear();
      support_a.clear();
    }



    template <int dim>
    void
    Solver<dim>::clear_active_zone()
    {
      forget_zone();
      rebuild_lists();
      restart_accelerations();
      cached_signal_speed = signal_speed();
    }



    template <int dim>
    double
    Solver<dim>::absorbed_work(const double half_dt) const
    {
      // A kick v -> v + h a changes the kinetic energy by the work of each
      // force over the mean velocity: the dashpots' part is what leaves.
      // An active zone's cut faces take out their dashpots' work as well,
      // and the frozen glass's support puts its own in.
      double     w    = 0;
      const auto work = [&](const unsigned int i, const Vec<dim> &da) {
        const Vec<dim> v_mean = P.v[i] + (0.5 * half_dt) * P.a[i];
        return P.m[i] * half_dt * da.dot(v_mean);
      };
      for (unsigned int k = 0; k < absorbing_da.size(); ++k)
        w -= work(P.absorbing[k].i, absorbing_da[k]);
      for (unsigned int k = 0; k < zone_da.size(); ++k)
        w -= work(zone_absorbing[k].i, zone_da[k]);
      for (unsigned int k = 0; k < support_i.size(); ++k)
        w -= work(support_i[k], support_a[k]);
      return w;
    }



    template <int dim>
    void
    Solver<dim>::add_external_impulse(const double half_dt)
    {
      const auto add = [&](const unsigned int i, const Vec<dim> &force) {
        external_impulse += half_dt * force;
        Eigen::Vector3d x3      = Eigen::Vector3d::Zero(),
                        f3      = Eigen::Vector3d::Zero();
        x3.template head<dim>() = P.x[i];
        f3.template head<dim>() = force;
        external_angular_impulse += half_dt * x3.cross(f3);
      };
      for (unsigned int k = 0; k < n_active(); ++k)
        if (const unsigned int i = active_index(k); P.fixed[i])
          add(i, -P.m[i] * P.a[i]);
      for (unsigned int k = 0; k < absorbing_da.size(); ++k)
        add(P.absorbing[k].i, P.m[P.absorbing[k].i] * absorbing_da[k]);
      for (unsigned int k = 0; k < zone_da.size(); ++k)
        add(zone_absorbing[k].i, P.m[zone_absorbing[k].i] * zone_da[k]);
      for (unsigned int k = 0; k < support_i.size(); ++k)
        add(support_i[k], P.m[support_i[k]] * support_a[k]);
    }



    template <int dim>
    Diagnostics<dim>
    Solver<dim>::diagnostics() const
    {
      Diagnostics<dim> d;
      for (unsigned int i = 0; i < P.n_owned; ++i)
        {
          d.kinetic_energy += 0.5 * P.m[i] * P.v[i].squaredNorm();
          d.internal_energy += P.m[i] * P.e[i];
          d.momentum += P.m[i] * P.v[i];
          d.momentum_scale += P.m[i] * P.v[i].norm();
          Eigen::Vector3d x3      = Eigen::Vector3d::Zero(),
                          v3      = Eigen::Vector3d::Zero();
          x3.template head<dim>() = P.x[i];
          v3.template head<dim>() = P.v[i];
          d.angular_momentum += P.m[i] * x3.cross(v3);
          d.angular_momentum_scale += P.m[i] * x3.norm() * v3.norm();
        }
      // Over the ranks (in one sum: one message).
      std::vector<double> sums{d.kinetic_energy,
                               d.internal_energy,
                               absorbed_energy,
                               d.momentum_scale,
                               d.angular_momentum_scale};
      for (int k = 0; k < dim; ++k)
        sums.push_back(d.momentum[k]);
      for (int k = 0; k < 3; ++k)
        sums.push_back(d.angular_momentum[k]);
      for (int k = 0; k < dim; ++k)
        sums.push_back(external_impulse[k]);
      for (int k = 0; k < 3; ++k)
        sums.push_back(external_angular_impulse[k]);
      domain->sum(sums);
      d.kinetic_energy         = sums[0];
      d.internal_energy        = sums[1];
      d.absorbed_energy        = sums[2];
      d.momentum_scale         = sums[3];
      d.angular_momentum_scale = sums[4];
      for (int k = 0; k < dim; ++k)
        d.momentum[k] = sums[5 + k];
      for (int k = 0; k < 3; ++k)
        d.angular_momentum[k] = sums[5 + dim + k];
      for (int k = 0; k < dim; ++k)
        d.external_impulse[k] = sums[8 + dim + k];
      for (int k = 0; k < 3; ++k)
        d.external_angular_impulse[k] = sums[8 + 2 * dim + k];
      d.total_energy = d.kinetic_energy + d.internal_energy + d.absorbed_energy;
      return d;
    }

    template <int dim>
    void
    Solver<dim>::save_zone(Checkpoint &file) const
    {
      if (zone_mask.empty())
        return;
      // The active zone (one rank): its box, its particles, its cut
      // faces' nodes (stable number, axis, dashpot and spring rates,
      // anchor, last acceleration) and the frozen glass's support (number,
      // acceleration).
      std::vector<double> box(zone_lo.data(), zone_lo.data() + dim);
      box.insert(box.end(), zone_hi.data(), zone_hi.data() + dim);
      file.put("sph/zone_box", box);
      std::vector<double> ids, dashpots, support;
      for (const unsigned int i : zone_list)
        ids.push_back(P.id[i]);
      for (unsigned int k = 0; k < zone_absorbing.size(); ++k)
        {
          const auto &b = zone_absorbing[k];
          dashpots.insert(dashpots.end(),
                          {double(P.id[b.i]),
                           double(b.axis),
                           b.normal_rate,
                           b.shear_rate,
                           zone_spring[k][0],
                           zone_spring[k][1]});
          for (int d = 0; d < dim; ++d)
            dashpots.push_back(zone_anchor[k][d]);
          for (int d = 0; d < dim; ++d)
            dashpots.push_back(zone_da[k][d]);
        }
      for (unsigned int k = 0; k < support_i.size(); ++k)
        {
          support.push_back(P.id[support_i[k]]);
          for (int d = 0; d < dim; ++d)
            support.push_back(support_a[k][d]);
        }
      file.put("sph/zone_particles", ids);
      file.put("sph/zone_dashpots", dashpots);
      file.put("sph/zone_support", support);
    }



    template <int dim>
    void
    Solver<dim>::load_zone(const Checkpoint &file)
    {
      const unsigned int n = P.n_owned;
      // The active zone, if one was set (one rank: by stable number).
      forget_zone();
      if (file.has("sph/zone_box"))
        {
          std::vector<double> box, ids, dashpots, support;
          file.get("sph/zone_box", box);
          file.get("sph/zone_particles", ids);
          file.get("sph/zone_dashpots", dashpots);
          file.get("sph/zone_support", support);
          std::vector<unsigned int> index(domain->n_global(), n);
          for (unsigned int i = 0; i < n; ++i)
            index[P.id[i]] = i;
          const auto at = [&](const double id) {
            const unsigned int i
              = id >= 0 && id < index.size() ? index[std::size_t(id)] : n;
            if (i >= n || domain->n_ranks() != 1)
              throw InputError("the checkpoint " + file.file()
                               + " has an active zone of another problem "
                                 "(or of one rank)");
            return i;
          };
          for (int d = 0; d < dim; ++d)
            {
              zone_lo[d] = box[d];
              zone_hi[d] = box[dim + d];
            }
          zone_mask.assign(n, 0);
          for (const double id : ids)
            zone_mask[at(id)] = 1;
          for (unsigned int i = 0; i < n; ++i)
            if (zone_mask[i])
              zone_list.push_back(i);
          constexpr std::size_t record = 6 + 2 * dim;
          for (std::size_t k = 0; k + record <= dashpots.size(); k += record)
            {
              zone_absorbing.push_back({at(dashpots[k]),
                                        static_cast<int>(dashpots[k + 1]),
                                        dashpots[k + 2],
                                        dashpots[k + 3]});
              zone_spring.push_back({dashpots[k + 4], dashpots[k + 5]});
              Vec<dim> anchor, da;
              for (int d = 0; d < dim; ++d)
                {
                  anchor[d] = dashpots[k + 6 + d];
                  da[d]     = dashpots[k + 6 + dim + d];
                }
              zone_anchor.push_back(anchor);
              zone_da.push_back(da);
            }
          for (std::size_t k = 0; k + 1 + dim <= support.size(); k += 1 + dim)
            {
              support_i.push_back(at(support[k]));
              Vec<dim> a;
              for (int d = 0; d < dim; ++d)
                a[d] = support[k + 1 + d];
              support_a.push_back(a);
            }
        }
    }



    template <int dim>
    void
    Solver<dim>::save(Checkpoint &file) const
    {
      // One layout for any rank count: owned particles in the order of
      // their stable numbers (gathered on rank 0, which alone writes).
      const unsigned int n = P.n_owned;
      if (domain->n_ranks() == 1)
        P.save(file, "particles/");
      else
        {
          ParticleStorage<dim> whole;
          domain->gather(P, whole);
          whole.save(file, "particles/");
        }
      const Vec<dim> *x0 = list.positions_at_build();
      file.put("sph/x_at_build",
               domain->gather_owned(std::vector<Vec<dim>>(x0, x0 + n), n));
      // The dashpots' last accelerations: (stable number, face axis, da)
      // of every rank's dashpots (a corner particle has one per face),
      // sorted, so that any rank count reads them alike.
      constexpr int       record = 2 + dim;
      std::vector<double> mine;
      for (unsigned int k = 0; k < absorbing_da.size(); ++k)
        {
          mine.push_back(P.id[P.absorbing[k].i]);
          mine.push_back(P.absorbing[k].axis);
          for (int d = 0; d < dim; ++d)
            mine.push_back(absorbing_da[k][d]);
        }
      const std::vector<double>               all = domain->all_gather(mine);
      std::vector<std::array<double, record>> dashpots(all.size() / record);
      for (std::size_t k = 0; k < dashpots.size(); ++k)
        std::copy(&all[k * record],
                  &all[k * record] + record,
                  dashpots[k].begin());
      std::sort(dashpots.begin(), dashpots.end());
      std::vector<double> sorted;
      for (const auto &r : dashpots)
        sorted.insert(sorted.end(), r.begin(), r.end());
      file.put("sph/absorbing_da", sorted);
      std::vector<double> absorbed{absorbed_energy};
      domain->sum(absorbed);
      file.put("sph/absorbed_energy", absorbed[0]);
      std::vector<double> impulse(external_impulse.data(),
                                  external_impulse.data() + dim);
      impulse.insert(impulse.end(),
                     external_angular_impulse.data(),
                     external_angular_impulse.data() + 3);
      domain->sum(impulse);
      file.put("sph/external_impulse", impulse);
      file.put("sph/time", current_time);
      file.put("sph/signal_speed", cached_signal_speed);
      file.put("sph/list_builds", static_cast<long long>(list.n_builds()));
      save_zone(file);
    }



    template <int dim>
    void
    Solver<dim>::load(const Checkpoint &file)
    {
      P.load(file, "particles/", domain->n_global());
      const unsigned int n = P.n_owned;
      // Per-particle entries of the whole glass: this rank's by number.
      const auto pick = [&](const std::string &name) {
        std::vector<Vec<dim>> whole, mine(n);
        file.get(name, whole);
        if (whole.size() != domain->n_global())
          throw InputError("the checkpoint " + file.file() + " has "
                           + std::to_string(whole.size()) + " entries of '"
                           + name + "', not "
                           + std::to_string(domain->n_global()));
        for (unsigned int i = 0; i < n; ++i)
          mine[i] = whole[P.id[i]];
        return mine;
      };
      std::vector<Vec<dim>> x_build = pick("sph/x_at_build");
      std::vector<double>   dashpots;
      file.get("sph/absorbing_da", dashpots);
      std::map<std::pair<unsigned int, int>, Vec<dim>> da;
      for (std::size_t k = 0; k + dim + 2 <= dashpots.size(); k += dim + 2)
        for (int d = 0; d < dim; ++d)
          da[{static_cast<unsigned int>(dashpots[k]),
              static_cast<int>(dashpots[k + 1])}][d]
            = dashpots[k + 2 + d];
      absorbing_da.assign(P.absorbing.size(), Vec<dim>::Zero());
      bool missing = false;
      for (unsigned int k = 0; k < P.absorbing.size(); ++k)
        {
          const auto it
            = da.find({P.id[P.absorbing[k].i], P.absorbing[k].axis});
          missing = missing || it == da.end();
          if (it != da.end())
            absorbing_da[k] = it->second;
        }
      // Every rank hears it (a rank alone leaving would leave the others
      // waiting).
      if (domain->any(missing))
        throw InputError("the checkpoint " + file.file()
                         + " lacks dashpots of this problem's absorbing "
                           "faces: it was written for another problem");
      current_time = file.get_double("sph/time");
      // The energy the faces took out, held once (by rank 0).
      absorbed_energy
        = domain->is_root() ? file.get_double("sph/absorbed_energy") : 0.0;
      // Held once as well (a checkpoint without it restarts from zero).
      external_impulse.setZero();
      external_angular_impulse.setZero();
      if (domain->is_root() && file.has("sph/external_impulse"))
        {
          std::vector<double> impulse;
          file.get("sph/external_impulse", impulse);
          for (int k = 0; k < dim; ++k)
            external_impulse[k] = impulse[k];
          for (int k = 0; k < 3; ++k)
            external_angular_impulse[k] = impulse[dim + k];
        }
      cached_signal_speed = file.get_double("sph/signal_speed");

      load_zone(file);

      // The ghosts and lists as the run built them: at the positions of
      // that build (the same pairs, and the halo of the same boxes), then
      // every ghost refreshed from its parent's present state.
      for (unsigned int i = 0; i < n; ++i)
        std::swap(P.x[i], x_build[i]);
      list.restore_builds(0);
      refresh_neighbors(1e300);
      for (unsigned int i = 0; i < n; ++i)
        std::swap(P.x[i], x_build[i]);
      domain->update_halo_kinematics(P);
      SymmetryPlanes<dim>::update_kinematics(P);
      domain->update_halo_stress(P);
      SymmetryPlanes<dim>::update_stress(P);
      list.restore_builds(
        static_cast<unsigned int>(file.get_integer("sph/list_builds")));
    }



    template void
    Solver<2>::accelerations<true>(double);
    template void
    Solver<2>::accelerations<false>(double);
    template void
    Solver<3>::accelerations<true>(double);
    template void
    Solver<3>::accelerations<false>(double);
    template class Solver<2>;
    template class Solver<3>;
  } // namespace sph
} // namespace crater
