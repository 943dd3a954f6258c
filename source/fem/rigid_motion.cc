#include <crater/base/checkpoint.h>
#include <crater/fem/impactor_body.h>

#include <Eigen/SVD>

#include <limits>

namespace crater
{
  namespace fem
  {
    template <int dim>
    void
    RigidMotion<dim>::start(const sph::Vec<dim> &centre,
                            const sph::Vec<dim> &velocity)
    {
      const auto &B = this->body;
      c             = centre;
      V             = velocity;
      A.setZero();
      isotropic = !B.shape;
      inertia   = B.inertia(0, 0);
      project();
      update_surface();
    }



    template <int dim>
    void
    RigidMotion<dim>::place(const sph::Vec<dim> &shift,
                            const sph::Vec<dim> &velocity)
    {
      Q.setIdentity();
      omega.setZero();
      alpha.setZero();
      L.setZero();
      tau.setZero();
      start(this->body.mass_centre + shift, velocity);
    }



    template <int dim>
    void
    RigidMotion<dim>::set_angular_velocity(const Eigen::Vector3d &w)
    {
      omega = w;
      if (dim == 2)
        omega[0] = omega[1] = 0;
      project();
      L = Q * this->body.inertia * Q.transpose() * omega;
      update_surface();
    }



    template <int dim>
    double
    RigidMotion<dim>::critical_time_step() const
    {
      return std::numeric_limits<double>::infinity();
    }



    template <int dim>
    double
    RigidMotion<dim>::min_surface_node_mass() const
    {
      // Axisymmetric: per unit of circumference at the sphere's radius.
      const auto &B = this->body;
      return B.axisymmetric ? B.total_mass / (M_PI * B.prm.diameter) :
                              B.total_mass;
    }



    template <int dim>
    void
    RigidMotion<dim>::half_kick(const double dt)
    {
      V += (0.5 * dt) * A;
      if (isotropic)
        omega += (0.5 * dt) * alpha;
      else
        {
          L += (0.5 * dt) * tau;
          this->body.project_rotation(L);
          update_omega();
        }
      project();
    }



    template <int dim>
    void
    RigidMotion<dim>::drift(const double dt)
    {
      c += dt * V;
      const double angle = omega.norm() * dt;
      if (!isotropic && angle > 0)
        {
          // Free rotation over dt: the implicit midpoint rule on the body
          // frame's momentum, L1 = L0 + dt (Lm x w(Lm)), Lm = (L0 + L1)/2,
          // with Q1 = Q0 cay(dt w(Lm)): cay maps L1 back onto L0, so the
          // world frame's L is kept, and (L1 - L0) . w(Lm) = 0 keeps the
          // energy (fixed point to round-off).
          const Eigen::Matrix3d &I  = this->body.inertia;
          const auto             Ib = I.ldlt();
          const Eigen::Vector3d  L0 = Q.transpose() * L;
          Eigen::Vector3d        L1 = L0, w = Ib.solve(L0);
          for (int it = 0; it < 100; ++it)
            {
              const Eigen::Vector3d Lm   = 0.5 * (L0 + L1);
              w                          = Ib.solve(Lm);
              const Eigen::Vector3d next = L0 + dt * Lm.cross(w);
              const double          move = (next - L1).norm();
              L1                         = next;
              if (move <= 1e-16 * L0.norm())
                break;
            }
          w = Ib.solve(0.5 * (L0 + L1));
          Eigen::Matrix3d W;
          W << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
          const Eigen::Matrix3d one = Eigen::Matrix3d::Identity();
          Q = Q * (one - 0.5 * dt * W).inverse() * (one + 0.5 * dt * W);
          Eigen::JacobiSVD<Eigen::Matrix3d> svd(Q,
                                                Eigen::ComputeFullU
                                                  | Eigen::ComputeFullV);
          Q = svd.matrixU() * svd.matrixV().transpose();
          update_omega();
        }
      else if (angle > 0)
        {
          Q = Eigen::AngleAxisd(angle, omega.normalized()).toRotationMatrix()
              * Q;
          // Keep Q orthogonal against round-off.
          Eigen::JacobiSVD<Eigen::Matrix3d> svd(Q,
                                                Eigen::ComputeFullU
                                                  | Eigen::ComputeFullV);
          Q = svd.matrixU() * svd.matrixV().transpose();
        }
      update_surface();
    }



    template <int dim>
    void
    RigidMotion<dim>::compute_acceleration()
    {
      const auto     &B   = this->body;
      const auto     &S   = B.surf;
      sph::Vec<dim>   F   = sph::Vec<dim>::Zero();
      Eigen::Vector3d tau = Eigen::Vector3d::Zero();
      // About the centre of mass.
      for (unsigned int k = 0; k < S.x.size(); ++k)
        {
          F += S.f[k];
          tau += B.to3(S.x[k] - c).cross(B.to3(S.f[k]));
        }
      A         = F / B.total_mass;
      alpha     = tau / inertia;
      this->tau = tau;
      project();
    }



    template <int dim>
    void
    RigidMotion<dim>::update_surface()
    {
      auto                 &B = this->body;
      const Eigen::Vector3d w = omega;
      for (unsigned int k = 0; k < B.surf_X.size(); ++k)
        {
          const Eigen::Vector3d r  = Q * B.to3(B.surf_X[k] - B.mass_centre);
          const Eigen::Vector3d vv = B.to3(V) + w.cross(r);
          for (int d = 0; d < dim; ++d)
            {
              B.surf.x[k][d] = c[d] + r[d];
              B.surf.v[k][d] = vv[d];
            }
        }
    }



    template <int dim>
    void
    RigidMotion<dim>::project()
    {
      for (const int axis : this->body.sym_axes)
        {
          V[axis] = 0;
          A[axis] = 0;
        }
      this->body.project_rotation(omega);
      this->body.project_rotation(alpha);
    }



    template <int dim>
    ImpactorState<dim>
    RigidMotion<dim>::state(const bool) const
    {
      const double       M = this->body.total_mass;
      ImpactorState<dim> s;
      s.spin_energy
        = isotropic ? 0.5 * inertia * omega.squaredNorm() : 0.5 * L.dot(omega);
      s.kinetic_energy   = 0.5 * M * V.squaredNorm() + s.spin_energy;
      s.angular_momentum = isotropic ? Eigen::Vector3d(inertia * omega) : L;
      s.velocity         = V;
      s.centre           = c;
      s.angular_velocity = omega;
      s.momentum         = M * V;
      return s;
    }



    template <int dim>
    void
    RigidMotion<dim>::nodal_motion(VectorType &disp, VectorType &vel) const
    {
      const auto &B = this->body;
      for (const auto &nd : B.nodes)
        {
          Eigen::Vector3d r0 = Eigen::Vector3d::Zero();
          for (int d = 0; d < dim; ++d)
            r0[d] = B.X[nd[0]][d] - B.mass_centre[d];
          const Eigen::Vector3d r  = Q * r0;
          const Eigen::Vector3d vv = B.to3(V) + omega.cross(r);
          for (int d = 0; d < dim; ++d)
            {
              disp(nd[d]) = c[d] + r[d] - B.X[nd[0]][d];
              vel(nd[d])  = vv[d];
            }
        }
    }

    template <int dim>
    void
    RigidMotion<dim>::save(Checkpoint &file) const
    {
      file.put_eigen("impactor/rigid/centre", c);
      file.put_eigen("impactor/rigid/velocity", V);
      file.put_eigen("impactor/rigid/acceleration", A);
      file.put_eigen("impactor/rigid/rotation", Q);
      file.put_eigen("impactor/rigid/angular_velocity", omega);
      file.put_eigen("impactor/rigid/angular_acceleration", alpha);
      if (!isotropic)
        {
          file.put_eigen("impactor/rigid/angular_momentum", L);
          file.put_eigen("impactor/rigid/torque", tau);
        }
    }



    template <int dim>
    void
    RigidMotion<dim>::load(const Checkpoint &file)
    {
      file.get_eigen("impactor/rigid/centre", c);
      file.get_eigen("impactor/rigid/velocity", V);
      file.get_eigen("impactor/rigid/acceleration", A);
      file.get_eigen("impactor/rigid/rotation", Q);
      file.get_eigen("impactor/rigid/angular_velocity", omega);
      file.get_eigen("impactor/rigid/angular_acceleration", alpha);
      if (!isotropic)
        {
          file.get_eigen("impactor/rigid/angular_momentum", L);
          file.get_eigen("impactor/rigid/torque", tau);
        }
    }



    template <int dim>
    void
    RigidMotion<dim>::update_omega()
    {
      omega = this->body.angular_velocity(L, Q);
    }



    template class RigidMotion<2>;
    template class RigidMotion<3>;
  } // namespace fem
} // namespace crater
