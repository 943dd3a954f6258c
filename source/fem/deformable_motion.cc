#include <crater/fem/impactor_body.h>

#include <cmath>
#include <limits>

namespace crater
{
  namespace fem
  {
    template <int dim>
    void
    DeformableMotion<dim>::start(const sph::Vec<dim> &centre,
                                 const sph::Vec<dim> &velocity)
    {
      auto &B = this->body;
      c       = centre;
      V       = velocity;
      for (const int axis : B.sym_axes)
        V[axis] = 0;
      // Initial velocity of every dof: uniform.
      std::vector<dealii::types::global_dof_index> dofs(
        B.fe->n_dofs_per_cell());
      for (const auto &cell : B.dof.active_cell_iterators())
        {
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            B.v(dofs[i]) = velocity[B.fe->system_to_component_index(i).first];
        }
      B.constraints.distribute(B.v);
      update_surface();
    }



    template <int dim>
    void
    DeformableMotion<dim>::place(const sph::Vec<dim> &shift,
                                 const sph::Vec<dim> &velocity)
    {
      // A rigid translation: every node's displacement the shift (no
      // strain, no internal force), no acceleration until contact.
      auto &B = this->body;
      for (const auto &nd : B.nodes)
        for (int d = 0; d < dim; ++d)
          B.u(nd[d]) = shift[d];
      B.constraints.distribute(B.u);
      B.a = 0;
      B.f = 0;
      start(B.mass_centre + shift, velocity);
    }



    template <int dim>
    void
    DeformableMotion<dim>::set_angular_velocity(const Eigen::Vector3d &w)
    {
      // Every node gets the rigid velocity V + omega x (X - c).
      auto           &B     = this->body;
      Eigen::Vector3d omega = w;
      if (dim == 2)
        omega[0] = omega[1] = 0;
      B.project_rotation(omega);
      for (const auto &nd : B.nodes)
        {
          Eigen::Vector3d r = Eigen::Vector3d::Zero();
          // From where the node is (a placed body is displaced).
          for (int d = 0; d < dim; ++d)
            r[d] = B.X[nd[0]][d] + B.u(nd[d]) - c[d];
          const Eigen::Vector3d vv = B.to3(V) + omega.cross(r);
          for (int d = 0; d < dim; ++d)
            B.v(nd[d]) = vv[d];
        }
      B.constraints.distribute(B.v);
      update_surface();
    }



    template <int dim>
    double
    DeformableMotion<dim>::critical_time_step() const
    {
      // Power iteration on M^-1 K of the constrained, linearised system;
      // the Rayleigh quotient approaches omega_max^2 from below, so the
      // estimate is raised by 2% (the time step safety covers the rest).
      auto        &B = this->body;
      VectorType   x(B.u), y(B.u);
      const double R = 0.5 * B.prm.diameter;
      for (unsigned int i = 0; i < x.size(); ++i)
        x(i) = B.free_dof[i] ? 1e-9 * R * std::sin(1.0 + 7.31 * i) : 0.0;
      B.constraints.distribute(x);
      double lambda = 0;
      for (unsigned int it = 0; it < 300; ++it)
        {
          B.internal_force(x, y, true);
          B.condense(y);
          double num = 0, den = 0, norm = 0;
          for (unsigned int i = 0; i < x.size(); ++i)
            if (B.free_dof[i])
              {
                num -= x(i) * y(i);
                den += x(i) * x(i) * B.m_cond(i);
                y(i) *= -B.m_inv(i);
                norm = std::max(norm, std::abs(y(i)));
              }
            else
              y(i) = 0;
          const double next = num / den;
          const bool   done = it > 20 && std::abs(next - lambda) < 1e-5 * next;
          lambda            = next;
          if (done)
            break;
          B.constraints.distribute(y);
          y *= 1e-9 * R / norm;
          x = y;
        }
      return 2.0 / std::sqrt(1.02 * lambda);
    }



    template <int dim>
    double
    DeformableMotion<dim>::min_surface_node_mass() const
    {
      const auto &B = this->body;
      double      m = std::numeric_limits<double>::max();
      for (unsigned int k = 0; k < B.surf_node.size(); ++k)
        {
          // The y dof is never a symmetry dof.
          const unsigned int i = B.nodes[B.surf_node[k]][dim - 1];
          if (B.free_dof[i])
            m = std::min(m, B.contact_mass(k, B.m_cond(i)));
        }
      return m;
    }



    template <int dim>
    void
    DeformableMotion<dim>::half_kick(const double dt)
    {
      this->body.v.add(0.5 * dt, this->body.a);
    }



    template <int dim>
    void
    DeformableMotion<dim>::drift(const double dt)
    {
      this->body.u.add(dt, this->body.v);
      update_surface();
    }



    template <int dim>
    void
    DeformableMotion<dim>::compute_acceleration()
    {
      auto       &B = this->body;
      const auto &S = B.surf;
      B.internal_force(B.u, B.f, false);
      for (unsigned int k = 0; k < S.x.size(); ++k)
        for (int d = 0; d < dim; ++d)
          B.f(B.nodes[B.surf_node[k]][d]) += S.f[k][d];
      B.condense(B.f);
      for (unsigned int i = 0; i < B.f.size(); ++i)
        B.a(i) = B.f(i) * B.m_inv(i);
      B.constraints.distribute(B.a);
    }



    template <int dim>
    void
    DeformableMotion<dim>::update_surface()
    {
      auto &B = this->body;
      for (unsigned int k = 0; k < B.surf_X.size(); ++k)
        for (int d = 0; d < dim; ++d)
          {
            const unsigned int i = B.nodes[B.surf_node[k]][d];
            B.surf.x[k][d]       = B.surf_X[k][d] + B.u(i);
            B.surf.v[k][d]       = B.v(i);
          }
    }



    template <int dim>
    ImpactorState<dim>
    DeformableMotion<dim>::state(const bool with_stress) const
    {
      const auto        &B = this->body;
      ImpactorState<dim> s;
      s.velocity.setZero();
      s.centre.setZero();
      s.momentum.setZero();
      sph::Vec<dim> mass_k = sph::Vec<dim>::Zero();
      for (unsigned int i = 0; i < B.v.size(); ++i)
        if (B.free_dof[i])
          s.kinetic_energy += 0.5 * B.m_cond(i) * B.v(i) * B.v(i);
      for (const auto &nd : B.nodes)
        for (int d = 0; d < dim; ++d)
          {
            if (B.free_dof[nd[d]])
              {
                s.momentum[d] += B.m_cond(nd[d]) * B.v(nd[d]);
                mass_k[d] += B.m_cond(nd[d]);
              }
            s.centre[d] += B.m_raw(nd[0]) * (B.X[nd[0]][d] + B.u(nd[d]));
          }
      s.centre /= B.total_mass;
      for (const int axis : B.sym_axes)
        s.centre[axis] = B.centre0[axis];
      for (int d = 0; d < dim; ++d)
        s.velocity[d] = mass_k[d] > 0 ? s.momentum[d] / mass_k[d] : 0.0;
      // The cut part may bulge across its symmetry planes; the whole body
      // cannot move across them.
      for (const int axis : B.sym_axes)
        s.velocity[axis] = s.momentum[axis] = 0;
      Eigen::Vector3d L = Eigen::Vector3d::Zero();
      for (const auto &nd : B.nodes)
        {
          Eigen::Vector3d r = Eigen::Vector3d::Zero(),
                          w = Eigen::Vector3d::Zero();
          for (int d = 0; d < dim; ++d)
            {
              r[d] = B.X[nd[0]][d] + B.u(nd[d]) - s.centre[d];
              w[d] = B.v(nd[d]);
            }
          L += B.m_raw(nd[0]) * r.cross(w);
        }
      // The cut part's angular momentum about the symmetry line has
      // components its mirror images cancel; keep only what the whole body
      // can have.
      s.angular_velocity = B.angular_velocity(L, Eigen::Matrix3d::Identity());
      // What the whole body can have (the mirror images cancel the rest);
      // a deformable polyhedron's omega uses its reference inertia.
      B.project_rotation(L);
      s.spin_energy      = 0.5 * L.dot(s.angular_velocity);
      s.angular_momentum = L;
      B.project_rotation(s.angular_velocity);
      if (with_stress)
        s.strain_energy = B.strain_energy_and_stress(s.max_von_mises);
      return s;
    }



    template <int dim>
    void
    DeformableMotion<dim>::nodal_motion(VectorType &disp, VectorType &vel) const
    {
      disp = this->body.u;
      vel  = this->body.v;
    }

    template class DeformableMotion<2>;
    template class DeformableMotion<3>;
  } // namespace fem
} // namespace crater
