#include <crater/app/simulation.h>
#include <crater/base/input.h>
#include <crater/base/output_files.h>
#include <crater/fem/impactor.h>

#include <deal.II/base/data_out_base.h>

#include <iomanip>
#include <sstream>

namespace crater
{
  namespace app
  {
    template <int dim>
    void
    Simulation<dim>::prepare_output(const dealii::ParameterHandler &prm)
    {
      // Input accepted: now the output, cleared of an earlier run's files
      // (a resumed run writes on among its own). Rank 0 writes every file;
      // what it meets here every rank hears, so that none runs on alone.
      std::exception_ptr problem;
      bool               input_problem = false;
      if (ranks.is_root())
        try
          {
            const unsigned int removed
              = options.restart_directory.empty() ?
                  prepare_output_directory(run_prm.output_dir,
                                           "Run/Output directory",
                                           options.parameter_file) :
                  0;
            if (removed > 0 && !options.quiet)
              log << "crater: removed " << removed
                  << " file(s) of an earlier run from " << run_prm.output_dir
                  << "\n";
            write_file(run_prm.output_dir + "/parameters.prm",
                       [&](std::ostream &out) {
                         prm.print_parameters(out,
                                              dealii::ParameterHandler::PRM);
                       });
          }
        catch (const InputError &)
          {
            problem       = std::current_exception();
            input_problem = true;
          }
        catch (...)
          {
            problem = std::current_exception();
          }
      const bool any_problem = ranks.broadcast(problem != nullptr);
      input_problem          = ranks.broadcast(input_problem);
      if (problem)
        std::rethrow_exception(problem);
      if (any_problem && input_problem)
        throw InputError("rank 0 refused Run/Output directory");
      if (any_problem)
        throw OutputError("rank 0 could not prepare Run/Output directory");
    }



    template <int dim>
    void
    Simulation<dim>::print_plan() const
    {
      log << "crater: scene '" << run_prm.scene_name << "', " << dim << "D, "
          << ranks.n_global() << " particles (+"
          << ranks.sum(static_cast<unsigned long long>(particles.n_ghost()))
          << " ghosts";
      if (ranks.n_ranks() > 1)
        log << " and halo copies; on " << ranks.n_ranks() << " MPI ranks";
      log << "), dx = " << sph_prm.spacing
          << " m, h = " << sph_prm.smoothing_length() << " m\n"
          << "        time step " << dt0
          << " s (the smallest candidate; SPH CFL " << sph_prm.cfl_number
          << "), end time " << run_prm.end_time << " s (about "
          << static_cast<long>(std::ceil(run_prm.end_time / dt0)) << " steps), "
          << n_threads << " thread(s)\n"
          << step->describe() << std::flush;
    }



    template <int dim>
    void
    Simulation<dim>::write_row(const unsigned long n, const double dt)
    {
      const auto  d   = solver->diagnostics();
      TimeSeries &row = *csv;
      row.add("step", static_cast<long long>(n));
      row.add("time_s", step->time());
      row.add("dt_s", dt);
      row.add("kinetic_energy_J", d.kinetic_energy);
      row.add("internal_energy_J", d.internal_energy);
      row.add("total_energy_J", d.total_energy);
      for (int k = 0; k < dim; ++k)
        row.add(std::string("momentum_") + char('x' + k) + "_kg_m_per_s",
                d.momentum[k]);
      // Failed material: volume of the particles fully damaged or cracked
      // (material::failed; m^3, in 2D per metre of thickness).
      std::vector<double> damaged{0.0};
      for (unsigned int i = 0; i < particles.n_owned; ++i)
        if (material::failed(particles.damage[i], particles.tensile_damage[i]))
          damaged[0] += particles.m[i] / particles.rho[i];
      ranks.sum(damaged);
      row.add("damaged_volume_m3", damaged[0]);
      for (int k = (dim == 2 ? 2 : 0); k < 3; ++k)
        row.add(std::string("angular_momentum_") + char('x' + k)
                  + "_kg_m2_per_s",
                d.angular_momentum[k]);
      // Energy taken out by absorbing faces (included in total_energy_J).
      row.add("absorbed_energy_J", d.absorbed_energy);
      step->add_series(row, d);
      if (ranks.n_ranks() == 1 || !scene->series_use_particles())
        scene->add_series(row, particles);
      else
        {
          const auto &whole = whole_glass();
          if (ranks.is_root())
            scene->add_series(row, whole);
        }
      row.end_row();
    }



    template <int dim>
    void
    Simulation<dim>::write_frames(const double t)
    {
      // HDF5 frames on several ranks: each writes its part into the file;
      // otherwise rank 0 writes the whole glass.
      ++frames_written;
      if (vtu->parallel())
        vtu->write(particles, t);
      else
        {
          const auto &whole = whole_glass();
          if (ranks.is_root())
            vtu->write(whole, t);
        }
      if (!ranks.is_root())
        return;
      const fem::Impactor<dim> *body = scene->impactor();
      if (!body)
        return;
      std::ostringstream name;
      name << "impactor_" << std::setw(5) << std::setfill('0')
           << impactor_frames.size() << ".vtu";
      body->write_vtu(run_prm.output_dir + "/" + name.str());
      impactor_frames.emplace_back(t, name.str());
      write_file(run_prm.output_dir + "/impactor.pvd", [&](std::ostream &out) {
        dealii::DataOutBase::write_pvd_record(out, impactor_frames);
      });
    }



    template <int dim>
    void
    Simulation<dim>::report_progress(const unsigned long n, const double dt)
    {
      if (options.quiet || run_prm.progress_every <= 0)
        return;
      const auto   now = Clock::now();
      const double since
        = std::chrono::duration<double>(now - last_report).count();
      if (since < run_prm.progress_every)
        return;
      last_report          = now;
      const double elapsed = std::chrono::duration<double>(now - wall0).count();
      const auto [share, note] = scene->progress(step->time());
      const double frac = share >= 0 ? share : step->time() / run_prm.end_time;
      log << "  step " << std::setw(8) << n << "  t = " << std::scientific
          << std::setprecision(4) << step->time() << " s  dt = " << dt << " s  "
          << std::fixed << std::setprecision(1) << 100 * frac << "%  ETA "
          << format_seconds(elapsed * (1 - frac) / std::max(frac, 1e-9))
          << std::defaultfloat << (note.empty() ? "" : "  " + note) << "\n"
          << std::flush;
    }



    template <int dim>
    Summary
    Simulation<dim>::summarise(const unsigned long n,
                               const double        wall,
                               const bool          complete)
    {
      const auto   d1 = solver->diagnostics();
      const double t  = step->time();
      Summary      summary;
      summary.set("scene", run_prm.scene_name);
      summary.set("dimension", static_cast<long long>(dim));
      summary.set("geometry", run_prm.geometry);
      summary.set("material", material->name());
      summary.set("n_particles", static_cast<long long>(ranks.n_global()));
      summary.set("n_ghost_particles",
                  static_cast<long long>(ranks.sum(
                    static_cast<unsigned long long>(particles.n_ghost()))));
      summary.set("n_steps", static_cast<long long>(n));
      summary.set("simulated_time_s", t);
      summary.set("end_time_s", run_prm.end_time);
      summary.set("wall_time_s", wall);
      summary.set("particle_steps_per_second",
                  wall > 0 ? ranks.n_global() * double(n) / wall : 0.0);
      summary.set("wall_time_per_simulated_second_s", t > 0 ? wall / t : 0.0);
      summary.set("threads", static_cast<long long>(n_threads));
      summary.set("mpi_ranks", static_cast<long long>(ranks.n_ranks()));
      summary.set("particle_spacing_m", sph_prm.spacing);
      material->describe(summary,
                         std::pow(sph_prm.spacing, 3),
                         2 * sph_prm.smoothing_length());
      summary.set("smoothing_length_m", sph_prm.smoothing_length());
      if (const double l = material->damage_length(); l > 0)
        {
          summary.set("damage_length_m", l);
          summary.set("damage_length_spacings", l / sph_prm.spacing);
          if (!damage_length_warning().empty())
            summary.set("warning_damage_length", damage_length_warning());
        }
      summary.set("cfl_number", sph_prm.cfl_number);
      summary.set("time_step_initial_s", dt0);
      summary.set("time_step_min_s", dt_min);
      summary.set("time_step_max_s", dt_max);
      summary.set("neighbour_list_builds", solver->neighbors().n_builds());
      summary.set("neighbour_pairs",
                  static_cast<long long>(
                    ranks.sum(static_cast<unsigned long long>(
                      solver->neighbors().n_pairs()))));
      // With an active zone (or glass carried off): the particles that
      // step at the end, as the solver has them (one rank).
      if (solver->has_active_zone())
        summary.set("stepping_particles", solver->n_active());
      summarise_conservation(summary, d1);
      step->summarise(summary, d1);
      summary.set("output_directory", run_prm.output_dir);
      if (complete)
        {
          const auto &whole = whole_glass();
          if (ranks.is_root())
            scene->finish(whole, *material, summary);
        }
      return summary;
    }



    template <int dim>
    void
    Simulation<dim>::summarise_conservation(
      Summary                     &summary,
      const sph::Diagnostics<dim> &d1) const
    {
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
      const double p_scale = std::max(
        {d0.momentum_scale, step->initial_impactor_momentum(), 1e-300});
      if (sph_prm.axisymmetric())
        {
          // Rings have momentum along the axis only (their radial sum is no
          // conserved quantity) and no angular momentum in the meridian.
          summary.set("momentum_change_relative",
                      std::abs(d1.momentum[1] - d0.momentum[1]) / p_scale);
        }
      else
        {
          const double dL = (d1.angular_momentum - d0.angular_momentum).norm();
          summary.set("momentum_change_relative",
                      (d1.momentum - d0.momentum).norm() / p_scale);
          summary.set("angular_momentum_change_kg_m2_per_s", dL);
          summary.set("angular_momentum_change_relative",
                      dL
                        / std::max({d0.angular_momentum_scale,
                                    step->initial_impactor_angular_scale(),
                                    1e-300}));
        }
    }



    template <int dim>
    void
    Simulation<dim>::print_results(const Summary      &summary,
                                   const unsigned long n)
    {
      for (const auto &[k, v] : summary.entries())
        if (k.rfind("warning_", 0) == 0)
          log << "crater: warning: " << std::get<std::string>(v) << "\n";
      // The scene's figures are rank 0's (its finish() ran there alone).
      if (options.quiet || !ranks.is_root())
        return;
      const std::string &dir = run_prm.output_dir;
      const std::string  stopped
        = summary.has("stopped_by") ?
            std::get<std::string>(summary.entries().at("stopped_by")) :
            std::string();
      log << "crater: done (status "
          << std::get<std::string>(summary.entries().at("status"))
          << (stopped.empty() ? "" : ", stopped by " + stopped) << "), " << n
          << " steps in " << format_seconds(summary.number("wall_time_s"))
          << " (" << std::setprecision(3)
          << summary.number("particle_steps_per_second")
          << " particle-steps/s)\n";
      if (options.verbose)
        {
          log << "Results:\n";
          for (const auto &[k, v] : summary.entries())
            {
              log << "  " << std::left << std::setw(38) << k << std::right;
              std::visit([&](const auto &x) { log << x; }, v);
              log << "\n";
            }
        }
      else
        {
          // The headline: what the scene's user came for; every figure is
          // in summary.json (and printed with --verbose).
          for (const auto &[label, text] : scene->headline(summary))
            log << "  " << std::left << std::setw(9) << label << std::right
                << text << "\n";
        }
      log << "  " << std::left << std::setw(9) << "files" << std::right << dir
          << "/: summary.json (every figure), time_series.csv, "
          << vtu->pvd_file().substr(dir.size() + 1)
          << (scene->impactor() ? ", impactor.pvd" : "") << " (ParaView)\n";
      if (scene->impactor())
        log << "  " << std::left << std::setw(9) << "pictures" << std::right
            << "scripts/report " << dir << " (PNG and report.md in " << dir
            << "/report)\n";
      log << std::flush;
    }



    template void
    Simulation<2>::prepare_output(const dealii::ParameterHandler &);
    template void
    Simulation<2>::print_plan() const;
    template void
    Simulation<2>::write_row(unsigned long, double);
    template void
    Simulation<2>::write_frames(double);
    template void
    Simulation<2>::report_progress(unsigned long, double);
    template Summary
    Simulation<2>::summarise(unsigned long, double, bool);
    template void
    Simulation<2>::summarise_conservation(Summary &,
                                          const sph::Diagnostics<2> &) const;
    template void
    Simulation<2>::print_results(const Summary &, unsigned long);
    template void
    Simulation<3>::prepare_output(const dealii::ParameterHandler &);
    template void
    Simulation<3>::print_plan() const;
    template void
    Simulation<3>::write_row(unsigned long, double);
    template void
    Simulation<3>::write_frames(double);
    template void
    Simulation<3>::report_progress(unsigned long, double);
    template Summary
    Simulation<3>::summarise(unsigned long, double, bool);
    template void
    Simulation<3>::summarise_conservation(Summary &,
                                          const sph::Diagnostics<3> &) const;
    template void
    Simulation<3>::print_results(const Summary &, unsigned long);
  } // namespace app
} // namespace crater
