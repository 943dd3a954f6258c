#include <crater/base/input.h>
#include <crater/base/parameter_reference.h>
#include <crater/contact/penalty_contact.h>
#include <crater/fem/impactor.h>
#include <crater/io/particle_output.h>
#include <crater/material/material.h>
#include <crater/material/point_driver.h>
#include <crater/scene/driver.h>
#include <crater/scene/scene.h>
#include <crater/sph/solver.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <omp.h>
#include <sstream>

namespace crater
{
  namespace
  {
    void
    declare_run_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.enter_subsection("Run");
      prm.declare_entry("Scene",
                        "block",
                        Selection(scene::scene_names()),
                        "What to simulate; each scene reads its own "
                        "subsection.");
      prm.declare_entry("Dimension",
                        "3",
                        Integer(2, 3),
                        "2 (plane strain) or 3.");
      prm.declare_entry("End time",
                        "0",
                        Double(0),
                        "Simulated time (s); 0 takes the scene's default.");
      prm.declare_entry("Output directory",
                        "output",
                        Anything(),
                        "Where results go (created if missing); the --output "
                        "option overrides it.");
      prm.declare_entry("Output interval",
                        "0",
                        Double(0),
                        "Simulated time between ParaView frames (s); 0 writes "
                        "only the first and the last.");
      prm.declare_entry("Time series interval",
                        "10",
                        Integer(1),
                        "Steps between rows of time_series.csv.");
      prm.declare_entry("Threads",
                        "0",
                        Integer(0, 1024),
                        "Threads for the particle loops; 0 uses "
                        "OMP_NUM_THREADS or all cores. Results do not depend "
                        "on it.");
      prm.declare_entry("Progress interval",
                        "5",
                        Double(0),
                        "Wall-clock seconds between progress lines.");
      prm.declare_entry("Maximum steps",
                        "0",
                        Integer(0),
                        "Stop after this many steps (0: no limit).");
      prm.leave_subsection();
    }

    std::string
    format_seconds(const double s)
    {
      std::ostringstream o;
      if (s < 120)
        o << std::fixed << std::setprecision(0) << s << " s";
      else if (s < 7200)
        o << std::fixed << std::setprecision(1) << s / 60 << " min";
      else
        o << std::fixed << std::setprecision(1) << s / 3600 << " h";
      return o.str();
    }



    template <int dim>
    Summary
    run_dim(dealii::ParameterHandler &prm,
            std::ostream             &log,
            const RunOptions         &options)
    {
      using Clock      = std::chrono::steady_clock;
      const auto wall0 = Clock::now();

      prm.enter_subsection("Run");
      const std::string   scene_name = prm.get("Scene");
      double              end_time   = prm.get_double("End time");
      const std::string   output_dir = prm.get("Output directory");
      const double        out_every  = prm.get_double("Output interval");
      const unsigned int  csv_every  = prm.get_integer("Time series interval");
      const unsigned int  threads    = prm.get_integer("Threads");
      const double        progress_every = prm.get_double("Progress interval");
      const unsigned long max_steps      = prm.get_integer("Maximum steps");
      prm.leave_subsection();
      require(!output_dir.empty(),
              "Run/Output directory",
              output_dir,
              "it must name a directory");

      // Everything the user can get wrong is checked here, before any file.
      sph::SolverParameters sph_prm;
      sph_prm.parse_parameters(prm);
      const auto                 material = material::create(prm, log);
      auto                       scene    = scene::create<dim>(scene_name, prm);
      contact::ContactParameters contact_prm;
      contact_prm.parse_parameters(prm);
      scene->adjust_parameters(sph_prm, *material);

      sph::ParticleStorage<dim> particles;
      std::vector<sph::Plane>   planes;
      scene->build(sph_prm, *material, particles, planes);
      require(particles.n_owned > 0,
              "Run/Scene",
              scene_name,
              "the scene made no particles; check its sizes against "
              "SPH/Particle spacing");
      if (end_time == 0)
        end_time = scene->default_end_time(*material);

      if (threads > 0)
        omp_set_num_threads(threads);
      const int n_threads = omp_get_max_threads();

      sph::Solver<dim> solver(sph_prm,
                              *material,
                              particles,
                              sph::SymmetryPlanes<dim>(planes));
      solver.initialise();

      // A contact scene: the impactor, the penalty contact and the three
      // time step candidates (SPH CFL, FE, contact).
      fem::Impactor<dim>                           *body = scene->impactor();
      std::unique_ptr<contact::PenaltyContact<dim>> contact;
      contact::ContactResult<dim>                   contact_now;
      double dt_fe      = std::numeric_limits<double>::infinity(),
             dt_contact = dt_fe;
      bool               stiffness_clamped = false;
      double             friction_work     = 0; // dissipated by friction (J)
      std::ostringstream step_report;
      if (body)
        {
          material::PointState s0;
          const double         rho0 = material->reference_density();
          const double         cl = material->longitudinal_wave_speed(s0, rho0);
          contact
            = std::make_unique<contact::PenaltyContact<dim>>(contact_prm,
                                                             sph_prm.spacing,
                                                             rho0 * cl * cl);
          double m_particle = std::numeric_limits<double>::max();
          for (unsigned int i = 0; i < particles.n_owned; ++i)
            if (!particles.fixed[i])
              m_particle = std::min(m_particle, particles.m[i]);
          const double m_node = body->min_surface_node_mass();
          prm.enter_subsection("Impactor");
          const double fe_safety = prm.get_double("Time step safety");
          prm.leave_subsection();
          dt_fe             = fe_safety * body->critical_time_step();
          const double dt_s = solver.stable_time_step();
          dt_contact        = contact_prm.time_step_safety
                       * contact->critical_time_step(m_particle, m_node);
          const double dt_other = std::min(dt_s, dt_fe);
          if (contact_prm.stiff_policy == "ignore")
            {
              step_report << "        Contact/Stiffness above the step limit "
                             "= ignore: the contact candidate is not used\n";
              dt_contact = std::numeric_limits<double>::infinity();
            }
          step_report << "        time step candidates: SPH " << dt_s
                      << " s, impactor " << dt_fe << " s, contact "
                      << dt_contact << " s (k = " << contact->stiffness()
                      << " N/m)\n";
          if (dt_contact < dt_other && contact_prm.stiff_policy == "clamp")
            {
              // safety 2 sqrt(m*/k) = dt_other.
              const double m_star = m_particle * m_node / (m_particle + m_node);
              const double k_new
                = m_star
                  * std::pow(2 * contact_prm.time_step_safety / dt_other, 2);
              step_report << "        Contact/Penalty scale "
                          << contact_prm.penalty_scale
                          << " gives k = " << contact->stiffness()
                          << " N/m, above the stability limit of the "
                          << dt_other << " s step; clamped to k = " << k_new
                          << " N/m (scale "
                          << contact_prm.penalty_scale * k_new
                               / contact->stiffness()
                          << ")\n";
              contact->set_stiffness(k_new);
              dt_contact        = dt_other;
              stiffness_clamped = true;
            }
          contact_now = contact->apply(particles, body->surface(), 0.0);
          body->compute_acceleration();
        }

      // Input accepted: now create the output.
      std::filesystem::create_directories(output_dir);
      {
        std::ofstream used(output_dir + "/parameters.prm");
        prm.print_parameters(used, dealii::ParameterHandler::PRM);
      }
      io::ParticleOutput<dim> vtu(output_dir, "particles");
      std::ofstream           csv(output_dir + "/time_series.csv");
      csv << "step,time_s,dt_s,kinetic_energy_J,internal_energy_J,"
             "total_energy_J";
      for (int d = 0; d < dim; ++d)
        csv << ",momentum_" << char('x' + d) << "_kg_m_per_s";
      // Material damage: volume of the particles with D >= 0.99 (m^3; in
      // 2D per metre of thickness).
      csv << ",damaged_volume_m3";
      csv << (dim == 2 ? ",angular_momentum_z_kg_m2_per_s" :
                         ",angular_momentum_x_kg_m2_per_s,"
                         "angular_momentum_y_kg_m2_per_s,"
                         "angular_momentum_z_kg_m2_per_s");
      // Energy taken out by absorbing faces (included in total_energy_J).
      csv << ",absorbed_energy_J";
      if (body)
        {
          csv << ",impactor_kinetic_energy_J,impactor_strain_energy_J,"
                 "contact_energy_J,friction_work_J,system_total_energy_J";
          for (int d = 0; d < dim; ++d)
            csv << ",contact_force_" << char('x' + d) << "_N";
          csv << ",max_penetration_m,contact_particles";
          for (int d = 0; d < dim; ++d)
            csv << ",impactor_velocity_" << char('x' + d) << "_m_per_s";
          csv << ",impactor_angular_velocity_x_rad_per_s,"
                 "impactor_angular_velocity_y_rad_per_s,"
                 "impactor_angular_velocity_z_rad_per_s,"
                 "impactor_max_von_mises_Pa";
        }
      for (const auto &c : scene->series_columns())
        csv << "," << c;
      csv << "\n" << std::setprecision(10);
      // Total energy of everything: SPH glass, impactor, penalty springs and
      // what friction dissipated.
      // The impactor's strain energy is a pass over all its cells: callers
      // that already hold its state pass it in.
      auto system_energy = [&](const sph::Diagnostics<dim>   &d,
                               const fem::ImpactorState<dim> *st = nullptr) {
        double e = d.total_energy;
        if (body)
          {
            const auto own = st ? *st : body->state(true);
            e += own.kinetic_energy + own.strain_energy + contact_now.energy
                 + friction_work;
          }
        return e;
      };

      const double dt0 = solver.stable_time_step();
      if (!options.quiet)
        log << "crater: scene '" << scene_name << "', " << dim << "D, "
            << particles.n_owned << " particles (+" << particles.n_ghost()
            << " ghosts), dx = " << sph_prm.spacing
            << " m, h = " << sph_prm.smoothing_length() << " m\n"
            << "        time step " << dt0 << " s (CFL " << sph_prm.cfl_number
            << "), end time " << end_time << " s (about "
            << static_cast<long>(std::ceil(end_time / dt0)) << " steps), "
            << n_threads << " thread(s)\n";
      if (!options.quiet && body)
        log << "        " << body->describe() << "\n" << step_report.str();

      dealii::TimerOutput timer(log,
                                options.quiet ? dealii::TimerOutput::never :
                                                dealii::TimerOutput::summary,
                                dealii::TimerOutput::wall_times);

      const auto d0        = solver.diagnostics();
      auto       write_row = [&](const unsigned long step, const double dt) {
        const auto d = solver.diagnostics();
        csv << step << "," << solver.time() << "," << dt << ","
            << d.kinetic_energy << "," << d.internal_energy << ","
            << d.total_energy;
        for (int k = 0; k < dim; ++k)
          csv << "," << d.momentum[k];
        double damaged = 0;
        for (unsigned int i = 0; i < particles.n_owned; ++i)
          if (particles.damage[i] >= material::full_damage)
            damaged += particles.m[i] / particles.rho[i];
        csv << "," << damaged;
        if (dim == 2)
          csv << "," << d.angular_momentum[2];
        else
          csv << "," << d.angular_momentum[0] << "," << d.angular_momentum[1]
              << "," << d.angular_momentum[2];
        csv << "," << d.absorbed_energy;
        if (body)
          {
            const auto st = body->state(true);
            csv << "," << st.kinetic_energy << "," << st.strain_energy << ","
                << contact_now.energy << "," << friction_work << ","
                << system_energy(d, &st);
            for (int k = 0; k < dim; ++k)
              csv << "," << contact_now.force_on_impactor[k];
            csv << "," << contact_now.max_penetration << ","
                << contact_now.n_active;
            for (int k = 0; k < dim; ++k)
              csv << "," << st.velocity[k];
            for (int k = 0; k < 3; ++k)
              csv << "," << st.angular_velocity[k];
            csv << "," << st.max_von_mises;
          }
        for (const double v : scene->series_values(particles))
          csv << "," << v;
        csv << "\n";
      };
      std::vector<std::pair<double, std::string>> impactor_frames;
      auto write_frames = [&](const double t) {
        vtu.write(particles, t);
        if (!body)
          return;
        std::ostringstream name;
        name << "impactor_" << std::setw(5) << std::setfill('0')
             << impactor_frames.size() << ".vtu";
        body->write_vtu(output_dir + "/" + name.str());
        impactor_frames.emplace_back(t, name.str());
        std::ofstream pvd(output_dir + "/impactor.pvd");
        dealii::DataOutBase::write_pvd_record(pvd, impactor_frames);
      };
      const double e_system0          = system_energy(solver.diagnostics());
      double       impactor_momentum0 = 0, impactor_angular_scale0 = 0;
      if (body)
        {
          impactor_momentum0      = body->state(false).momentum.norm();
          impactor_angular_scale0 = impactor_momentum0 * body->radius();
        }

      scene->observe(0.0, particles);
      if (body)
        scene->observe_contact(0.0, 0.0, contact_now, body->state(false));
      write_row(0, dt0);
      write_frames(0.0);
      double        next_output = out_every > 0 ? out_every : 2 * end_time;
      unsigned long step        = 0;
      auto          last_report = Clock::now();
      double        dt = dt0, dt_min = dt0, dt_max = dt0;
      const std::function<void()> contact_forces = [&]() {
        contact_now = contact->apply(particles, body->surface(), dt);
        body->compute_acceleration();
      };
      while (solver.time() < end_time * (1 - 1e-12)
             && (max_steps == 0 || step < max_steps) && !scene->finished())
        {
          {
            dealii::TimerOutput::Scope t(timer, "SPH step");
            dt = std::min({solver.stable_time_step(),
                           dt_fe,
                           dt_contact,
                           end_time - solver.time()});
            if (!std::isfinite(dt) || dt <= 0)
              throw std::runtime_error("the time step collapsed to "
                                       + std::to_string(dt) + " s at t = "
                                       + std::to_string(solver.time()) + " s");
            if (body)
              {
                body->half_kick(dt);
                body->drift(dt);
                solver.advance(dt, contact_forces);
                body->half_kick(dt);
                friction_work += contact_now.friction_power * dt;
              }
            else
              solver.advance(dt);
            ++step;
            dt_min = std::min(dt_min, dt);
            dt_max = std::max(dt_max, dt);
          }
          {
            dealii::TimerOutput::Scope t(timer, "analysis and output");
            scene->observe(solver.time(), particles);
            if (body)
              scene->observe_contact(solver.time(),
                                     dt,
                                     contact_now,
                                     body->state(false));
            if (step % csv_every == 0)
              write_row(step, dt);
            if (solver.time() >= next_output * (1 - 1e-12))
              {
                write_frames(solver.time());
                next_output += out_every;
              }
          }
          if (!options.quiet && progress_every > 0)
            {
              const auto   now = Clock::now();
              const double since
                = std::chrono::duration<double>(now - last_report).count();
              if (since >= progress_every)
                {
                  last_report = now;
                  const double elapsed
                    = std::chrono::duration<double>(now - wall0).count();
                  const double frac = solver.time() / end_time;
                  log << "  step " << std::setw(8) << step
                      << "  t = " << std::scientific << std::setprecision(4)
                      << solver.time() << " s  dt = " << dt << " s  "
                      << std::fixed << std::setprecision(1) << 100 * frac
                      << "%  ETA "
                      << format_seconds(elapsed * (1 - frac)
                                        / std::max(frac, 1e-9))
                      << std::defaultfloat << "\n"
                      << std::flush;
                }
            }
        }
      if (step % csv_every != 0)
        write_row(step, dt);
      if (vtu.n_frames() < 2 || out_every == 0)
        write_frames(solver.time());

      const double wall
        = std::chrono::duration<double>(Clock::now() - wall0).count();
      const auto d1 = solver.diagnostics();

      Summary summary;
      summary.set("scene", scene_name);
      summary.set("dimension", static_cast<long long>(dim));
      summary.set("material", material->name());
      summary.set("n_particles", particles.n_owned);
      summary.set("n_ghost_particles", particles.n_ghost());
      summary.set("n_steps", static_cast<long long>(step));
      summary.set("simulated_time_s", solver.time());
      summary.set("end_time_s", end_time);
      summary.set("wall_time_s", wall);
      summary.set("particle_steps_per_second",
                  wall > 0 ? particles.n_owned * double(step) / wall : 0.0);
      summary.set("wall_time_per_simulated_second_s",
                  solver.time() > 0 ? wall / solver.time() : 0.0);
      summary.set("threads", static_cast<long long>(n_threads));
      summary.set("particle_spacing_m", sph_prm.spacing);
      summary.set("smoothing_length_m", sph_prm.smoothing_length());
      summary.set("cfl_number", sph_prm.cfl_number);
      summary.set("time_step_initial_s", dt0);
      summary.set("time_step_min_s", dt_min);
      summary.set("time_step_max_s", dt_max);
      summary.set("neighbour_list_builds", solver.neighbors().n_builds());
      summary.set("neighbour_pairs",
                  static_cast<long long>(solver.neighbors().n_pairs()));
      summary.set("initial_total_energy_J", d0.total_energy);
      summary.set("final_total_energy_J", d1.total_energy);
      summary.set("absorbed_energy_J", d1.absorbed_energy);
      summary.set("final_kinetic_energy_J", d1.kinetic_energy);
      summary.set("final_internal_energy_J", d1.internal_energy);
      const double e_scale
        = std::max(std::abs(d0.total_energy), d0.kinetic_energy);
      summary.set("energy_drift_relative",
                  e_scale > 0 ? (d1.total_energy - d0.total_energy) / e_scale :
                                0.0);
      // Glass at rest has no momentum scale of its own: a contact run
      // measures the glass's momentum change against the impactor's.
      const double p_scale
        = std::max({d0.momentum_scale, impactor_momentum0, 1e-300});
      summary.set("momentum_change_relative",
                  (d1.momentum - d0.momentum).norm() / p_scale);
      summary.set("angular_momentum_change_kg_m2_per_s",
                  (d1.angular_momentum - d0.angular_momentum).norm());
      summary.set("angular_momentum_change_relative",
                  (d1.angular_momentum - d0.angular_momentum).norm()
                    / std::max({d0.angular_momentum_scale,
                                impactor_angular_scale0,
                                1e-300}));
      if (body)
        {
          const double e1 = system_energy(d1);
          summary.set("system_initial_energy_J", e_system0);
          summary.set("system_final_energy_J", e1);
          summary.set("energy_error_relative", (e1 - e_system0) / e_system0);
          summary.set("friction_work_J", friction_work);
          summary.set("time_step_impactor_s", dt_fe);
          summary.set("time_step_contact_s", dt_contact);
          summary.set("penalty_stiffness_N_per_m", contact->stiffness());
          summary.set("penalty_stiffness_clamped", stiffness_clamped);
          summary.set("contact_thickness_m", contact->thickness());
        }
      summary.set("output_directory", output_dir);
      scene->finish(particles, *material, summary);
      if (body)
        {
          const double pen = summary.number("max_penetration_m");
          const bool   soft
            = pen > contact_prm.penetration_warning * sph_prm.spacing;
          summary.set("penetration_too_large", soft);
          if (soft)
            summary.set("warning_penetration",
                        "the largest penetration, " + format_number(pen)
                          + " m, exceeds Contact/Penetration warning fraction "
                            "x SPH spacing ("
                          + format_number(contact_prm.penetration_warning
                                          * sph_prm.spacing)
                          + " m): the penalty is too soft; raise "
                            "Contact/Penalty scale");
          summary.set("rebound_gains_energy",
                      summary.entries().count("warning_rebound") > 0);
          const double gain   = summary.number("energy_error_relative");
          const bool   gained = !(gain <= contact_prm.energy_gain_warning);
          summary.set("energy_gained", gained);
          if (gained)
            summary.set("warning_energy_gain",
                        "the total energy grew by " + format_number(gain)
                          + " of its initial value (above Contact/Energy "
                            "gain warning): an unstable contact (penalty "
                            "too stiff for the step) or SPH zero-energy modes "
                            "(raise SPH/Artificial viscosity alpha)");
        }
      summary.write(output_dir + "/summary.json");

      for (const auto &[k, v] : summary.entries())
        if (k.rfind("warning_", 0) == 0)
          log << "crater: warning: " << std::get<std::string>(v) << "\n";
      if (!options.quiet)
        {
          log << "crater: done, " << step << " steps in "
              << format_seconds(wall) << " (" << std::setprecision(3)
              << summary.number("particle_steps_per_second")
              << " particle-steps/s)\n";
          log << "Results:\n";
          for (const auto &[k, v] : summary.entries())
            {
              log << "  " << std::left << std::setw(38) << k << std::right;
              std::visit([&](const auto &x) { log << x; }, v);
              log << "\n";
            }
          log << "Files: " << output_dir << "/summary.json, " << output_dir
              << "/time_series.csv, " << vtu.pvd_file()
              << (body ? ", " + output_dir + "/impactor.pvd" : std::string())
              << " (ParaView)\n";
        }
      return summary;
    }
  } // namespace



  void
  declare_all_parameters(dealii::ParameterHandler &prm)
  {
    declare_run_parameters(prm);
    sph::SolverParameters::declare_parameters(prm);
    contact::ContactParameters::declare_parameters(prm);
    material::declare_parameters(prm);
    scene::declare_parameters(prm);
  }



  Summary
  run_simulation(dealii::ParameterHandler &prm,
                 std::ostream             &log,
                 const RunOptions         &options)
  {
    prm.enter_subsection("Run");
    const int dim = prm.get_integer("Dimension");
    prm.leave_subsection();
    if (dim == 2)
      return run_dim<2>(prm, log, options);
    return run_dim<3>(prm, log, options);
  }



  Summary
  run_file(const std::string                                      &file,
           const std::vector<std::pair<std::string, std::string>> &overrides,
           std::ostream                                           &log,
           const RunOptions                                       &options)
  {
    dealii::ParameterHandler prm;
    declare_all_parameters(prm);
    read_parameters(prm, file, overrides);
    return run_simulation(prm, log, options);
  }



  int
  run_application(const std::vector<std::string> &arguments,
                  std::ostream                   &out,
                  std::ostream                   &err)
  {
    try
      {
        const CommandLine        cl = parse_command_line(arguments);
        dealii::ParameterHandler prm;
        declare_all_parameters(prm);
        if (cl.action == CommandLine::Action::help)
          {
            out << usage_text();
            return 0;
          }
        if (cl.action == CommandLine::Action::print_parameters)
          {
            print_parameter_reference(prm, out);
            dealii::ParameterHandler point;
            material::declare_point_path_parameters(point);
            out << "\n# crater --material-point FILE.prm reads the Material "
                   "subsection above and:\n";
            print_parameter_reference(point, out);
            return 0;
          }
        auto overrides = cl.overrides;
        if (cl.action == CommandLine::Action::material_point)
          {
            if (!cl.output_directory.empty())
              overrides.emplace_back("Material point/Output directory",
                                     cl.output_directory);
            material::run_point_file(cl.parameter_file, overrides, out);
            return 0;
          }
        if (!cl.output_directory.empty())
          overrides.emplace_back("Run/Output directory", cl.output_directory);
        read_parameters(prm, cl.parameter_file, overrides);
        run_simulation(prm, out);
        return 0;
      }
    catch (const InputError &e)
      {
        err << "crater: error: " << e.what() << std::endl;
        return 2;
      }
    catch (const std::exception &e)
      {
        err << "crater: run failed: " << e.what() << std::endl;
        return 1;
      }
  }
} // namespace crater
