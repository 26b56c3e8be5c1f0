#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/data_out.h>

#include <macro/base/exceptions.h>
#include <macro/output/thermal_output.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace hottear::macro
{
  using namespace dealii;

  template <int dim>
  ThermalOutput<dim>::ThermalOutput(const ThermalModel<dim> &model,
                                    const FilePath &file_path,
                                    const bool resume,
                                    const OutputExtension<dim> *extension)
      : file_path(file_path),
        extension(extension),
        is_root(Utilities::MPI::this_mpi_process(model.get_triangulation().get_communicator()) == 0),
        resume(resume)
  {
    if (!is_root)
      return;
    const std::string energy_unit = dim == 2 ? "J_per_m" : "J";
    const auto &parameters        = model.get_parameters();
    std::string header            = "time_s";
    for (unsigned int p = 0; p < parameters.output.probe_points.size(); ++p)
    {
      const std::string probe = ",probe" + std::to_string(p);
      header += probe + "_T_K" + probe + "_gs" + probe + "_cooling_rate_K_per_s" + probe +
                "_gradient_K_per_m" + probe + "_isotherm_velocity_m_per_s";
      if (extension != nullptr)
        header += extension->probe_columns(p);
    }
    if (!parameters.output.probe_points.empty())
    {
      open_csv("probes.csv", header);
      probes = csv_files.back().get();
    }
    if (parameters.geometry.type == "slab")
    {
      open_csv("front.csv", "time_s,front_m");
      front = csv_files.back().get();
    }
    open_csv("statistics.csv", SolverStatistics::csv_header());
    statistics = csv_files.back().get();
    open_csv("energy.csv",
             "time_s,enthalpy_change_" + energy_unit + ",heat_received_" + energy_unit +
                 ",imbalance_" + energy_unit + ",solid_volume_" + (dim == 2 ? "m2" : "m3"));
    energy = csv_files.back().get();
  }

  template <int dim> ThermalOutput<dim>::~ThermalOutput()
  {
    if (finished)
      return;
    for (auto &file : csv_files)
    {
      file->stream.close();
      std::remove((file->path + ".partial").c_str());
    }
  }

  template <int dim>
  void
  ThermalOutput<dim>::open_csv(const std::string &name, const std::string &header)
  {
    auto file  = std::make_unique<CsvFile>();
    file->path = file_path(name);
    if (resume)
    {
      csv_files.push_back(std::move(file));
      return;
    }
    file->stream.open(file->path + ".partial");
    if (!file->stream)
      throw InputError("cannot write " + file->path + ".partial (check the output directory)");
    file->stream << header << '\n';
    file->stream.precision(10);
    csv_files.push_back(std::move(file));
  }

  namespace
  {
    template <typename T>
    void
    put(std::ostream &out, const T &value)
    {
      out.write(reinterpret_cast<const char *>(&value), sizeof(T));
    }
    template <typename T>
    T
    get(std::istream &in)
    {
      T value{};
      in.read(reinterpret_cast<char *>(&value), sizeof(T));
      if (!in)
        throw InputError("output writer state: the file ends early");
      return value;
    }
    void
    put_string(std::ostream &out, const std::string &text)
    {
      put(out, static_cast<std::uint64_t>(text.size()));
      out.write(text.data(), text.size());
    }
    std::string
    get_string(std::istream &in)
    {
      std::string text(get<std::uint64_t>(in), '\0');
      in.read(text.data(), text.size());
      if (!in)
        throw InputError("output writer state: the file ends early");
      return text;
    }
  } // namespace

  template <int dim>
  void
  ThermalOutput<dim>::save(std::ostream &out) const
  {
    put(out, static_cast<std::uint64_t>(step));
    put(out, initial_enthalpy);
    put(out, static_cast<std::uint64_t>(pvd_records.size()));
    for (const auto &[t, name] : pvd_records)
    {
      put(out, t);
      put_string(out, name);
    }
    put(out, static_cast<std::uint64_t>(csv_files.size()));
    for (const auto &file : csv_files)
    {
      // Rows are flushed as they are written, so the file length is the checkpoint's.
      std::error_code ec;
      const std::uint64_t length =
          is_root ? static_cast<std::uint64_t>(
                        std::filesystem::file_size(file->path + ".partial", ec))
                  : std::uint64_t(0);
      if (ec)
        throw SolverError("cannot checkpoint " + file->path + ".partial: " + ec.message());
      put_string(out, file->path);
      put(out, length);
    }
  }

  template <int dim>
  void
  ThermalOutput<dim>::load(std::istream &in)
  {
    namespace fs = std::filesystem;
    step             = get<std::uint64_t>(in);
    initial_enthalpy = get<double>(in);
    pvd_records.resize(get<std::uint64_t>(in));
    for (auto &[t, name] : pvd_records)
    {
      t    = get<double>(in);
      name = get_string(in);
    }
    const auto n_files = get<std::uint64_t>(in);
    if (n_files != csv_files.size())
      throw InputError("output writer state: " + std::to_string(n_files) +
                       " CSV files in the checkpoint, this scene writes " +
                       std::to_string(csv_files.size()));
    for (auto &file : csv_files)
    {
      const std::string path = get_string(in);
      const auto length      = get<std::uint64_t>(in);
      if (fs::path(path).filename() != fs::path(file->path).filename())
        throw InputError("output writer state: the checkpoint has " + path + " where this scene "
                         "writes " + file->path);
      if (!is_root)
        continue;
      const std::string partial = file->path + ".partial";
      std::error_code ec;
      if (!fs::exists(partial) && fs::exists(file->path))
        fs::rename(file->path, partial, ec);
      if (!fs::exists(partial) || fs::file_size(partial) < length)
        throw InputError("cannot resume " + file->path + ": the file is missing or shorter than "
                         "at the checkpoint");
      fs::resize_file(partial, length, ec);
      if (ec)
        throw InputError("cannot truncate " + partial + ": " + ec.message());
      file->stream.close();
      file->stream.clear();
      file->stream.open(partial, std::ios::app);
      if (!file->stream)
        throw InputError("cannot write " + partial + " (check the output directory)");
      file->stream.precision(10);
    }
    resume = false;
  }

  template <int dim>
  void
  ThermalOutput<dim>::write_step(const ThermalModel<dim> &model)
  {
    const double t = model.time();
    if (step == 0)
      initial_enthalpy = model.total_enthalpy();
    // Collective quantities first (every rank must call them).
    const double enthalpy_change = model.total_enthalpy() - initial_enthalpy;
    const double heat            = model.heat_received();
    const double solid           = model.solid_volume();
    const double front_position  = model.front_position();
    const auto probe_values      = model.probe_values();
    const auto extra_values =
        extension != nullptr ? extension->probe_values() : std::vector<std::vector<double>>();
    if (model.get_parameters().output.write_fields)
    {
      std::ostringstream base;
      base << "fields-" << std::setw(5) << std::setfill('0') << step;
      write_fields(model, base.str(), false);
      pvd_records.emplace_back(t, base.str() + ".pvtu");
    }
    if (is_root)
    {
      if (probes != nullptr)
      {
        probes->stream << t;
        for (unsigned int p = 0; p < probe_values.size(); ++p)
        {
          const auto &v = probe_values[p];
          probes->stream << ',' << v.temperature << ',' << v.solid_fraction << ',' << v.cooling_rate
                         << ',' << v.thermal_gradient << ',' << v.isotherm_velocity;
          if (p < extra_values.size())
            for (const double value : extra_values[p])
              probes->stream << ',' << value;
        }
        probes->stream << '\n' << std::flush;
      }
      if (front != nullptr)
        front->stream << t << ',' << front_position << '\n' << std::flush;
      statistics->stream << model.statistics().csv_row() << '\n' << std::flush;
      energy->stream << t << ',' << enthalpy_change << ',' << heat << ',' << enthalpy_change - heat
                     << ',' << solid << '\n'
                     << std::flush;
    }
    ++step;
  }

  template <int dim>
  void
  ThermalOutput<dim>::write_fields(const ThermalModel<dim> &model,
                                   const std::string &base,
                                   const bool final_map)
  {
    const auto &dof_handler     = model.get_dof_handler();
    const auto &tria            = model.get_triangulation();
    const MPI_Comm communicator = tria.get_communicator();
    const unsigned int rank     = Utilities::MPI::this_mpi_process(communicator);
    const unsigned int n_ranks  = Utilities::MPI::n_mpi_processes(communicator);

    // Cell data: thermal gradient and isotherm velocity |dT/dt| / |grad T| at
    // the cell centre; the local solidification time t_solidus - t_liquidus.
    dealii::Vector<float> gradient(tria.n_active_cells()), velocity(tria.n_active_cells()),
        material(tria.n_active_cells()), subdomain(tria.n_active_cells());
    const QGauss<dim> centre(1);
    FEValues<dim> fe_values(dof_handler.get_fe(), centre, update_values | update_gradients);
    std::vector<Tensor<1, dim>> grad(1);
    std::vector<double> rate(1);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
      {
        fe_values.reinit(cell);
        fe_values.get_function_gradients(model.temperature(), grad);
        fe_values.get_function_values(model.temperature_rate(), rate);
        const unsigned int index = cell->active_cell_index();
        gradient(index)          = grad[0].norm();
        velocity(index)          = grad[0].norm() > 1e-12 ? std::abs(rate[0]) / grad[0].norm() : 0.;
        material(index)          = cell->material_id();
        subdomain(index)         = cell->subdomain_id();
      }

    TrilinosWrappers::MPI::Vector cooling(model.temperature_rate());
    cooling *= -1.;
    TrilinosWrappers::MPI::Vector local_time(model.solidification_time(false));
    {
      // Owned entries only, then re-ghost.
      TrilinosWrappers::MPI::Vector owned(dof_handler.locally_owned_dofs(), communicator);
      for (const auto i : dof_handler.locally_owned_dofs())
      {
        const double t_l = model.solidification_time(true)(i);
        const double t_s = model.solidification_time(false)(i);
        owned(i)         = (t_l >= 0. && t_s >= 0.) ? t_s - t_l : -1.;
      }
      owned.compress(VectorOperation::insert);
      local_time = owned;
    }

    DataOut<dim> data_out;
    data_out.attach_dof_handler(dof_handler);
    if (!final_map)
    {
      data_out.add_data_vector(model.temperature(), "temperature_K");
      data_out.add_data_vector(model.solid_fraction(), "solid_fraction");
      data_out.add_data_vector(cooling, "cooling_rate_K_per_s");
      data_out.add_data_vector(gradient, "thermal_gradient_K_per_m", DataOut<dim>::type_cell_data);
      data_out.add_data_vector(velocity, "isotherm_velocity_m_per_s", DataOut<dim>::type_cell_data);
    }
    data_out.add_data_vector(model.solidification_time(true), "liquidus_time_s");
    data_out.add_data_vector(model.solidification_time(false), "solidus_time_s");
    data_out.add_data_vector(local_time, "local_solidification_time_s");
    data_out.add_data_vector(material, "material_id", DataOut<dim>::type_cell_data);
    data_out.add_data_vector(subdomain, "rank", DataOut<dim>::type_cell_data);
    if (extension != nullptr && !final_map)
      extension->add_fields(data_out);
    data_out.build_patches();

    DataOutBase::VtkFlags flags;
    flags.time = model.time();
    data_out.set_flags(flags);
    const std::string piece = base + "." + std::to_string(rank) + ".vtu";
    {
      const std::string path = file_path(piece);
      std::ofstream out(path);
      if (!out)
        throw InputError("cannot write " + path + " (check the output directory)");
      data_out.write_vtu(out);
    }
    if (rank == 0)
    {
      std::vector<std::string> pieces;
      for (unsigned int r = 0; r < n_ranks; ++r)
        pieces.push_back(base + "." + std::to_string(r) + ".vtu");
      std::ofstream out(file_path(base + ".pvtu"));
      data_out.write_pvtu_record(out, pieces);
    }
  }

  template <int dim>
  void
  ThermalOutput<dim>::finish(const ThermalModel<dim> &model)
  {
    write_fields(model, "solidification_time", true);
    if (is_root)
    {
      if (!pvd_records.empty())
      {
        std::ofstream out(file_path("fields.pvd"));
        DataOutBase::write_pvd_record(out, pvd_records);
      }
      for (auto &file : csv_files)
      {
        file->stream.close();
        if (!file->stream ||
            std::rename((file->path + ".partial").c_str(), file->path.c_str()) != 0)
          throw InputError("cannot write " + file->path + " (check the output directory)");
      }
    }
    finished = true;
  }

  template class ThermalOutput<2>;
  template class ThermalOutput<3>;
} // namespace hottear::macro
