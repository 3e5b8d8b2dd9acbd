#include "scenarios/run_recorder.h"

#include "furrow_version.h"

#include <fstream>
#include <stdexcept>
#include <string>

namespace furrow::scenarios {

RunRecorder::RunRecorder(RecorderSettings settings) : settings_(std::move(settings)) {
  open(nullptr);
}

RunRecorder::RunRecorder(RecorderSettings settings, const dem::StateArchive& resume_from)
    : settings_(std::move(settings)) {
  open(&resume_from);
}

namespace {

// The recorder's cursors, one list for both directions.
template <class V>
void cursor_fields(V& v, double& next_snapshot, double& next_row, double& last_snapshot_time,
                   std::size_t& breaks_written, std::uint64_t& breaks_bytes,
                   io::CsvSeries::Cursor& csv, io::Hdf5Output::Cursor& hdf5) {
  v("next_snapshot", next_snapshot);
  v("next_row", next_row);
  v("last_snapshot_time", last_snapshot_time);
  v("breaks_written", breaks_written);
  v("breaks_bytes", breaks_bytes);
  v("csv", csv);
  v("hdf5", hdf5);
}

}  // namespace

void RunRecorder::save_state(dem::StateArchive& archive) {
  dem::ArchiveWriter w(archive, "output/");
  std::uint64_t breaks_bytes = 0;
  if (breaks_) {
    breaks_->flush();
    breaks_bytes = static_cast<std::uint64_t>(breaks_->tellp());
  }
  io::CsvSeries::Cursor csv;
  if (csv_) csv = csv_->cursor();
  io::Hdf5Output::Cursor h5;
  if (hdf5_) h5 = hdf5_->cursor();
  cursor_fields(w, next_snapshot_, next_row_, last_snapshot_time_, breaks_written_, breaks_bytes,
                csv, h5);
  if (vtp_) w("vtp_times", vtp_->times());
  for (std::size_t b = 0; b < mesh_vtp_.size(); ++b)
    w(("mesh_vtp_times_" + std::to_string(b)).c_str(), mesh_vtp_[b].times());
}

void RunRecorder::open(const dem::StateArchive* resume) {
  std::filesystem::create_directories(settings_.directory);
  std::uint64_t breaks_bytes = 0;
  io::CsvSeries::Cursor csv_at;
  io::Hdf5Output::Cursor h5_at;
  std::vector<double> vtp_times;
  std::vector<std::vector<double>> mesh_times(settings_.meshes.size());
  if (resume) {
    const dem::ArchiveReader r(*resume, "output/");
    cursor_fields(r, next_snapshot_, next_row_, last_snapshot_time_, breaks_written_, breaks_bytes,
                  csv_at, h5_at);
    if (settings_.vtk) {
      r("vtp_times", vtp_times);
      for (std::size_t b = 0; b < mesh_times.size(); ++b)
        r(("mesh_vtp_times_" + std::to_string(b)).c_str(), mesh_times[b]);
    }
  }
  {
    std::ofstream cfg(settings_.directory / "config.yaml");
    cfg << "# furrowsim " << kVersionText << ", resolved configuration\n"
        << settings_.resolved_yaml;
  }
  const std::string version = std::string(kVersionText);
  std::vector<std::pair<std::string, std::string>> cols = {
      {"kinetic_energy", "J"}, {"contacts", "1"}, {"max_relative_overlap", "1"}};
  for (const std::string& w : settings_.wall_names) {
    cols.emplace_back("wall_" + w + "_fx", "N");
    cols.emplace_back("wall_" + w + "_fy", "N");
    cols.emplace_back("wall_" + w + "_fz", "N");
  }
  // Mesh wrenches: force on the body, and torque about its reference point (world frame).
  for (const auto& m : settings_.meshes) {
    for (const char* c : {"fx", "fy", "fz"}) cols.emplace_back("mesh_" + m.name + "_" + c, "N");
    for (const char* c : {"tx", "ty", "tz"}) cols.emplace_back("mesh_" + m.name + "_" + c, "N*m");
  }
  if (settings_.bonds) {
    cols.emplace_back("bonds_intact", "1");
    cols.emplace_back("bonds_broken", "1");
    const auto path = settings_.directory / "bond_breaks.csv";
    if (resume) {
      std::error_code ec;
      if (std::filesystem::file_size(path, ec) < breaks_bytes || ec)
        throw std::runtime_error("cannot resume '" + path.string() +
                                 "': missing or shorter than at the checkpoint");
      std::filesystem::resize_file(path, breaks_bytes);
      breaks_.emplace(path, std::ios::app);
    } else {
      breaks_.emplace(path);
      *breaks_ << "# furrowsim " << kVersionText
               << ": bond breakages; position = bond centre, world frame\n"
               << "time_s,x_m,y_m,z_m,id_i,id_j,mode,normal_stress_pa,shear_stress_pa\n";
      breaks_->flush();
    }
  }
  for (const auto& c : settings_.extra_columns) cols.push_back(c);
  if (settings_.hdf5) {
    if (resume)
      hdf5_.emplace(io::Hdf5Output::resume(settings_.directory / "run.h5", h5_at));
    else
      hdf5_.emplace(settings_.directory / "run.h5", settings_.resolved_yaml, version,
                    settings_.seed);
    for (auto& [name, unit] : cols) hdf5_->add_series(name, unit);
  }
  if (settings_.vtk) {
    if (resume) {
      vtp_.emplace(
          io::VtpSeries::resume(settings_.directory / "particles", "particles", vtp_times));
      for (std::size_t b = 0; b < settings_.meshes.size(); ++b)
        mesh_vtp_.push_back(io::VtpSeries::resume(settings_.directory / "meshes",
                                                  settings_.meshes[b].name, mesh_times[b]));
    } else {
      vtp_.emplace(settings_.directory / "particles", "particles");
      for (const auto& m : settings_.meshes)
        mesh_vtp_.emplace_back(settings_.directory / "meshes", m.name);
    }
  }
  if (settings_.csv) {
    if (resume)
      csv_.emplace(io::CsvSeries::resume(settings_.directory / "series.csv", csv_at));
    else
      csv_.emplace(settings_.directory / "series.csv");
    for (auto& [name, unit] : cols) csv_->add_series(name, unit);
  }
}

void RunRecorder::write_snapshot(const dem::Solver& solver) {
  if (solver.time() == last_snapshot_time_) return;
  last_snapshot_time_ = solver.time();
  if (hdf5_) hdf5_->write_snapshot(solver.time(), solver.state());
  if (vtp_) vtp_->write(solver.time(), solver.state());
  const dem::MeshScene& ms = solver.meshes();
  for (std::size_t b = 0; b < mesh_vtp_.size(); ++b) {
    const auto first_v = ms.world_vertices().begin() + ms.first_vertex(b);
    const std::vector<dem::Vec3> verts(first_v,
                                       ms.world_vertices().begin() + ms.first_vertex(b + 1));
    mesh_vtp_[b].write_mesh(solver.time(), verts, ms.body(b).mesh->triangles,
                            settings_.meshes[b].triangle_forces ? solver.mesh_triangle_forces(b)
                                                                : std::vector<dem::Vec3>{});
  }
}

void RunRecorder::write_row(const dem::Solver& solver, const dem::Solver::Health& h,
                            std::span<const double> extra) {
  std::vector<double> v = {h.kinetic_energy, static_cast<double>(h.contacts.contacts),
                           h.contacts.max_relative_overlap};
  for (std::size_t w = 0; w < settings_.wall_names.size(); ++w) {
    const dem::Vec3 f = solver.wall_force(w);
    v.insert(v.end(), {f.x(), f.y(), f.z()});
  }
  for (std::size_t b = 0; b < settings_.meshes.size(); ++b) {
    const dem::Wrench& w = solver.mesh_wrench(b);
    v.insert(v.end(),
             {w.force.x(), w.force.y(), w.force.z(), w.torque.x(), w.torque.y(), w.torque.z()});
  }
  if (settings_.bonds) {
    const dem::BondSet* b = solver.bonds();
    v.push_back(b ? static_cast<double>(b->intact_count()) : 0.0);
    v.push_back(b ? static_cast<double>(b->broken_count()) : 0.0);
    write_breaks(solver);
  }
  v.insert(v.end(), extra.begin(), extra.end());
  if (hdf5_) hdf5_->append_row(solver.time(), v);
  if (csv_) csv_->append_row(solver.time(), v);
}

void RunRecorder::write_breaks(const dem::Solver& solver) {
  const dem::BondSet* b = solver.bonds();
  if (!breaks_ || b == nullptr) return;
  const auto& br = b->breaks();
  if (breaks_written_ == br.size()) return;
  breaks_->precision(10);
  for (; breaks_written_ < br.size(); ++breaks_written_) {
    const dem::BondBreak& e = br[breaks_written_];
    *breaks_ << e.time << ',' << e.position.x() << ',' << e.position.y() << ',' << e.position.z()
             << ',' << e.id_i << ',' << e.id_j << ','
             << (e.mode == dem::BondBreakMode::kTensionBending ? "tension_bending" : "shear_twist")
             << ',' << e.normal_stress << ',' << e.shear_stress << '\n';
  }
  breaks_->flush();
}

void RunRecorder::record(const dem::Solver& solver) { record(solver, {}); }

void RunRecorder::record(const dem::Solver& solver, std::span<const double> extra) {
  if (extra.size() != settings_.extra_columns.size())
    throw std::invalid_argument("RunRecorder::record: " + std::to_string(extra.size()) +
                                " extra values for " +
                                std::to_string(settings_.extra_columns.size()) + " extra columns");
  const double t = solver.time();
  const double eps = 1e-12;
  if (t + eps >= next_row_) {
    dem::Solver::Health health;
    try {
      health = solver.check_health();
    } catch (...) {
      if (hdf5_) hdf5_->flush();
      if (csv_) csv_->flush();
      write_breaks(solver);
      throw;
    }
    write_row(solver, health, extra);
    next_row_ += settings_.series_interval;
    if (next_row_ < t) next_row_ = t + settings_.series_interval;
  }
  if (t + eps >= next_snapshot_) {
    write_snapshot(solver);
    next_snapshot_ += settings_.snapshot_interval;
    if (next_snapshot_ < t) next_snapshot_ = t + settings_.snapshot_interval;
  }
}

void RunRecorder::finish(const dem::Solver& solver, const std::string& summary_json) {
  write_snapshot(solver);
  {
    std::ofstream js(settings_.directory / "summary.json");
    js << summary_json << "\n";
  }
  if (hdf5_) {
    hdf5_->write_summary_json(summary_json);
    hdf5_->close();
  }
  if (csv_) csv_->flush();
  write_breaks(solver);
}

}  // namespace furrow::scenarios
