#include <H5Cpp.h>
#include <hdf5_hl.h>
#include <libdeflate.h>

#include "gearilc/integrate/signals.hpp"
#include "gearilc/io/trace_h5.hpp"

#include "gearilc/metrics/metrics.hpp"
#include "gearilc/metrics/orders.hpp"
#include "gearilc/version.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace gearilc::io {

namespace {

std::atomic<bool> g_file_left_open{false};

void StringAttribute(H5::H5Object& obj, const std::string& name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  H5::Attribute a = obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  a.write(type, value);
}

void Describe(H5::DataSet& ds, const std::string& units, const std::string& long_name) {
  StringAttribute(ds, "units", units);
  StringAttribute(ds, "long_name", long_name);
}

// a chunk filtered by our own code before HDF5 stores it (H5Dwrite_chunk): shuffled, then
// deflated by libdeflate into the zlib stream HDF5's deflate filter reads, so a reader needs
// no plugin; a chunk deflate does not shrink is stored shuffled only (its filter mask says so)
struct PendingChunk {
  H5::DataSet ds;                  // holds the dataset open until the chunk is written
  hsize_t offset[2] = {0, 0};
  std::size_t element = 8;         // bytes per value
  std::vector<unsigned char> raw;  // the chunk's values, padded to the whole chunk
  std::vector<unsigned char> out;  // what is stored
  std::uint32_t mask = 0;          // bit 1: the deflate filter skipped
};

void FilterChunk(libdeflate_compressor* c, PendingChunk* p) {
  const std::size_t n = p->raw.size() / p->element;
  std::vector<unsigned char> shuffled(p->raw.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t b = 0; b < p->element; ++b) shuffled[b * n + i] = p->raw[i * p->element + b];
  p->out.resize(libdeflate_zlib_compress_bound(c, shuffled.size()));
  const std::size_t size = libdeflate_zlib_compress(c, shuffled.data(), shuffled.size(), p->out.data(), p->out.size());
  if (size == 0 || size >= shuffled.size()) {
    p->out = std::move(shuffled);
    p->mask = 1u << 1;  // the pipeline is shuffle (0), deflate (1)
  } else {
    p->out.resize(size);
  }
  p->raw = {};
}

// the datasets of one file, each laid out with the file's deflate level
// (output.h5_deflate_level): 0 contiguous, else chunked (the whole row up to 64 Ki values),
// shuffled and deflated. Chunks are filtered in parallel, a few MiB at a time, then written
// in their order: the file's bytes do not depend on the thread count.
class Sets {
 public:
  explicit Sets(int deflate_level) : deflate_level_(deflate_level) {}
  Sets(const Sets&) = delete;
  Sets& operator=(const Sets&) = delete;

  H5::DSetCreatPropList Layout(int rank, const hsize_t* dims) const {
    H5::DSetCreatPropList p;
    if (deflate_level_ <= 0) return p;
    hsize_t chunk[2] = {1, 1};
    bool empty = false;
    for (int i = 0; i < rank; ++i) {
      chunk[i] = ChunkOf(rank, dims, i);
      empty = empty || dims[i] == 0;
    }
    if (empty) return p;  // an empty dataset stays contiguous
    p.setChunk(rank, chunk);
    p.setShuffle();
    p.setDeflate(static_cast<unsigned>(deflate_level_));
    return p;
  }

  // the n values of a rank-1 dataset made with Layout
  template <class T>
  void Write(H5::DataSet& ds, const T* values, hsize_t n, const H5::PredType& type) {
    if (n == 0) return;
    if (deflate_level_ <= 0) {
      ds.write(values, type);
      return;
    }
    const hsize_t dims[1] = {n};
    QueueRow(ds, 1, 0, values, n, ChunkOf(1, dims, 0));
  }

  // row r of a rank-2 dataset made with Layout
  void WriteRow(H5::DataSet& ds, const hsize_t* dims, hsize_t r, const double* row) {
    if (dims[1] == 0) return;
    if (deflate_level_ <= 0) {
      const hsize_t start[2] = {r, 0}, count[2] = {1, dims[1]};
      H5::DataSpace file_space = ds.getSpace();
      file_space.selectHyperslab(H5S_SELECT_SET, count, start);
      const H5::DataSpace mem_space(2, count);
      ds.write(row, H5::PredType::NATIVE_DOUBLE, mem_space, file_space);
      return;
    }
    QueueRow(ds, 2, r, row, dims[1], ChunkOf(2, dims, 1));
  }

  template <class T>
  H5::DataSet Vector(H5::Group& g, const std::string& name, const std::vector<T>& v, const H5::PredType& type,
                     const std::string& units, const std::string& long_name) {
    hsize_t dims[1] = {v.size()};
    H5::DataSet ds = g.createDataSet(name, type, H5::DataSpace(1, dims), Layout(1, dims));
    Write(ds, v.data(), dims[0], type);
    Describe(ds, units, long_name);
    return ds;
  }
  H5::DataSet Double(H5::Group& g, const std::string& name, const std::vector<double>& v, const std::string& units,
                     const std::string& long_name) {
    return Vector(g, name, v, H5::PredType::NATIVE_DOUBLE, units, long_name);
  }
  H5::DataSet Int(H5::Group& g, const std::string& name, const std::vector<int>& v, const std::string& units,
                  const std::string& long_name) {
    return Vector(g, name, v, H5::PredType::NATIVE_INT, units, long_name);
  }

  // filter the pending chunks on up to 4 threads (each its own compressor, chunk i on thread
  // i mod threads), then write them in order
  void Flush() {
    if (pending_.empty()) return;
    const std::size_t threads = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 4);
    const std::size_t used = std::min(threads, pending_.size());
    std::vector<std::thread> pool;
    bool failed = false;
    std::mutex mu;
    auto work = [&](std::size_t first) {
      libdeflate_compressor* c = libdeflate_alloc_compressor(deflate_level_);
      if (!c) {
        std::lock_guard<std::mutex> lock(mu);
        failed = true;
        return;
      }
      for (std::size_t i = first; i < pending_.size(); i += used) FilterChunk(c, &pending_[i]);
      libdeflate_free_compressor(c);
    };
    for (std::size_t t = 1; t < used; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
    if (failed) throw H5::DataSetIException("libdeflate_alloc_compressor", "no memory for the compressor");
    for (auto& p : pending_)
      if (H5Dwrite_chunk(p.ds.getId(), H5P_DEFAULT, p.mask, p.offset, p.out.size(), p.out.data()) < 0)
        throw H5::DataSetIException("H5Dwrite_chunk", "cannot write a chunk");
    pending_.clear();
    pending_bytes_ = 0;
  }

 private:
  static hsize_t ChunkOf(int rank, const hsize_t* dims, int i) {
    return std::min<hsize_t>(std::max<hsize_t>(dims[i], 1), i == rank - 1 ? 65536 : 1);
  }

  // the chunks of one row of n values (rank 1: the dataset; rank 2: row r), each padded to the
  // whole chunk width (HDF5 stores an edge chunk whole)
  template <class T>
  void QueueRow(H5::DataSet& ds, int rank, hsize_t r, const T* values, hsize_t n, hsize_t width) {
    for (hsize_t c0 = 0; c0 < n; c0 += width) {
      PendingChunk p;
      p.ds = ds;
      p.element = sizeof(T);
      p.offset[0] = rank == 2 ? r : c0;
      p.offset[1] = rank == 2 ? c0 : 0;
      p.raw.assign(width * sizeof(T), 0);
      std::memcpy(p.raw.data(), values + c0, std::min(width, n - c0) * sizeof(T));
      Queue(std::move(p));
    }
  }

  // bounded: a long horizon's trace is not copied whole, and 8 MiB keeps both cores busy
  void Queue(PendingChunk p) {
    pending_bytes_ += p.raw.size();
    pending_.push_back(std::move(p));
    if (pending_bytes_ > (std::size_t{8} << 20)) Flush();
  }

  int deflate_level_ = 0;
  std::vector<PendingChunk> pending_;
  std::size_t pending_bytes_ = 0;
};

// the event kinds as an HDF5 enum: tools show names, not codes
H5::EnumType EventKindType() {
  H5::EnumType type(H5::PredType::NATIVE_INT);
  for (int k = 0; k < kNumEventKinds; ++k) type.insert(EventKindName(static_cast<EventKind>(k)), &k);
  return type;
}

void MakeScale(H5::DataSet& ds, const std::string& name) {
  if (H5DSset_scale(ds.getId(), name.c_str()) < 0) throw H5::DataSetIException("H5DSset_scale", "cannot make a scale");
}
void Attach(H5::DataSet& ds, H5::DataSet& scale, unsigned dim) {
  if (H5DSattach_scale(ds.getId(), scale.getId(), dim) < 0)
    throw H5::DataSetIException("H5DSattach_scale", "cannot attach a scale");
}

// the order spectrum of DTE, mesh force and the static TE over the mid window, in orders of
// the pinion's rotation (metrics/orders.hpp: resampled on theta_avg over whole periods of
// every excited order), derived from the trace written beside it; the TE's lines are the
// config's amplitudes, so a reader can check the analysis against them
void WriteOrderSpectrum(H5::Group& g, const Trace& tr, const Config& config, Sets& sets) {
  const Windows w = config.windows.Effective(config.task);
  const auto range = SamplesBetween(w.mid_start_s, w.mid_end_s, config.sampling, static_cast<long>(tr.size()));
  if (range.count() < 2) return;
  std::vector<double> dte(tr.size()), force(tr.size()), te(tr.size());
  for (std::size_t k = 0; k < tr.size(); ++k) {
    dte[k] = tr.x_rel_m[k] * 1e6;
    force[k] = tr.F_mesh_N[k] * 1e-3;
    te[k] = tr.e_m[k] * 1e6;
  }
  const auto k0 = static_cast<std::size_t>(range.begin), k1 = static_cast<std::size_t>(range.end);
  const GearParams& gear = config.ControlledGear();
  const double max_order = 4.0 * gear.teeth_pinion;  // four mesh orders
  const long period = ExcitedOrdersOf(gear).period_revs;
  const OrderSpectrum a = ComputeOrderSpectrum(dte, tr.theta_avg_rad, k0, k1, 1024, max_order, period);
  const OrderSpectrum f = ComputeOrderSpectrum(force, tr.theta_avg_rad, k0, k1, 1024, max_order, period);
  const OrderSpectrum e = ComputeOrderSpectrum(te, tr.theta_avg_rad, k0, k1, 1024, max_order, period);
  if (a.order.empty()) return;  // the shaft does not turn through a revolution in the window
  H5::Group os = g.createGroup("order_spectrum");
  StringAttribute(os, "description",
                  "amplitude spectra over the mid window in orders of the pinion rotation, resampled on theta_avg "
                  "over " + std::to_string(static_cast<long>(a.revolutions)) + " whole revolutions (resolution 1/" +
                      std::to_string(static_cast<long>(a.revolutions)) + " order); mesh orders at multiples of Z_p = " +
                      std::to_string(gear.teeth_pinion));
  H5::DataSet order = sets.Double(os, "order", a.order, "1", "order of the pinion rotation");
  MakeScale(order, "order");
  H5::DataSet d = sets.Double(os, "dte", a.amplitude, "um", "DTE amplitude spectrum (mean removed)");
  H5::DataSet m = sets.Double(os, "mesh_force", f.amplitude, "kN", "mesh-force amplitude spectrum (mean removed)");
  H5::DataSet s = sets.Double(os, "te", e.amplitude, "um", "static TE amplitude spectrum (mean removed)");
  Attach(d, order, 0);
  Attach(m, order, 0);
  Attach(s, order, 0);
}

// the signals of one owner (the flat trace, a mesh, a body, a shaft) from integrate/signals.hpp,
// each on the time scale t
template <class Owner>
void WriteSignals(H5::Group& g, const Owner& o, const std::vector<Signal<Owner>>& table, Sets& sets, H5::DataSet& t) {
  const std::size_t n = t.getSpace().getSimpleExtentNpoints();
  for (const auto& s : table) {
    if (!s.Present(o) || std::string_view(s.name) == "t") continue;  // the time: the scale itself
    H5::DataSet ds = s.flag ? sets.Int(g, s.name, o.*s.flag, s.unit, s.long_name)
                     : s.Plain(o, n)
                         ? sets.Double(g, s.name, o.*s.real, s.unit, s.long_name)
                         : sets.Double(g, s.name, s.Values(o, n), s.unit, s.long_name);
    Attach(ds, t, 0);
  }
}

// a drivetrain's trial: a group per mesh, body and shaft under meshes/, bodies/, shafts/,
// in config order (the flat signals beside them are the controlled mesh's)
void WriteDrivetrain(H5::Group& g, const Trace& tr, const Config& config, Sets& sets, H5::DataSet& t) {
  const auto& d = config.drivetrain;
  H5::Group meshes = g.createGroup("meshes");
  for (std::size_t m = 0; m < tr.meshes.size() && m < d.meshes.size(); ++m) {
    const MeshTrace& mt = tr.meshes[m];
    H5::Group mg = meshes.createGroup(d.meshes[m].name);
    StringAttribute(mg, "description", "mesh " + d.meshes[m].name + ": pinion " + d.meshes[m].pinion + ", gear " +
                                           d.meshes[m].gear + " (drivetrain.meshes[" + std::to_string(m) + "])");
    WriteSignals(mg, mt, MeshSignals(), sets, t);
  }
  H5::Group bodies = g.createGroup("bodies");
  for (std::size_t b = 0; b < tr.bodies.size() && b < d.bodies.size(); ++b) {
    const BodyTrace& bt = tr.bodies[b];
    H5::Group bg = bodies.createGroup(d.bodies[b].name);
    WriteSignals(bg, bt, BodySignals(), sets, t);
  }
  H5::Group shafts = g.createGroup("shafts");
  for (std::size_t s = 0; s < tr.shafts.size() && s < d.shafts.size(); ++s) {
    H5::Group sg = shafts.createGroup(d.shafts[s].name);
    StringAttribute(sg, "description", "shaft " + d.shafts[s].name + ": phi = theta_" + d.shafts[s].from + " - theta_" +
                                           d.shafts[s].to + " (drivetrain.shafts[" + std::to_string(s) + "])");
    WriteSignals(sg, tr.shafts[s], ShaftSignals(), sets, t);
  }
}

void WriteTrial(H5::H5File& file, const NamedTrial& nt, Sets& sets, const Config& config) {
  // a record made for this group only, freed once its chunks are written
  std::optional<TrialResult> made;
  if (!nt.trial) made.emplace(nt.restore());
  const TrialResult& rec = nt.trial ? *nt.trial : *made;
  H5::Group g = file.createGroup("/" + nt.group);
  if (!nt.description.empty()) StringAttribute(g, "description", nt.description);
  const Trace& tr = rec.trace;
  H5::DataSet t = sets.Double(g, "t", tr.t_s, "s", "time");
  MakeScale(t, "t");
  WriteSignals(g, tr, TraceSignals(), sets, t);

  // the located events: time, kind, flank after the event
  H5::Group ev = g.createGroup("events");
  StringAttribute(ev, "description", "switching events located by the integrator's root finding");
  std::vector<double> time, approach, energy;
  std::vector<int> kind, flank;
  for (const auto& e : rec.events) {
    time.push_back(e.t_s);
    kind.push_back(static_cast<int>(e.kind));
    flank.push_back(e.flank);
    approach.push_back(e.approach_velocity_m_per_s);
    energy.push_back(e.impact_energy_J);
  }
  sets.Double(ev, "approach_velocity", approach, "m s-1",
            "impacts (re-engagement, flank switch): rate of delta at the root on the flank struck; 0 otherwise");
  sets.Double(ev, "impact_energy", energy, "J", "impacts: m_eq approach_velocity^2 / 2; 0 otherwise");
  sets.Double(ev, "time", time, "s", "time of the event");
  hsize_t dims[1] = {kind.size()};
  const H5::EnumType kinds = EventKindType();
  H5::DataSet ek = ev.createDataSet("kind", kinds, H5::DataSpace(1, dims), sets.Layout(1, dims));
  if (!kind.empty()) ek.write(kind.data(), kinds);
  Describe(ek, "1", "kind of the event");
  sets.Int(ev, "flank", flank, "1", "flank in contact after the event: +1, -1, 0 none");
  if (!tr.meshes.empty()) {
    std::vector<int> mesh;
    for (const auto& e : rec.events) mesh.push_back(e.mesh);
    sets.Int(ev, "mesh", mesh, "1", "the mesh whose surface fired: its index in drivetrain.meshes (the groups of meshes/)");
    WriteDrivetrain(g, tr, config, sets, t);
  }
  WriteOrderSpectrum(g, tr, config, sets);
}

void WriteInputs(H5::H5File& file, const InputRows& in, Sets& sets) {
  H5::Group root = file.openGroup("/");
  H5::DataSet t = sets.Double(root, "t", in.t_s, "s", "time");
  MakeScale(t, "t");
  H5::DataSet trial = sets.Int(root, "trial", in.trials, "1", "learning trial index (0: the baseline)");
  MakeScale(trial, "trial");
  // row by row: the rows are not copied into one block first (a run of many trials)
  auto write = [&](H5::Group& where, const std::string& name, const std::vector<std::vector<double>>& rows) {
    hsize_t dims[2] = {rows.size(), in.t_s.size()};
    for (const auto& row : rows)
      if (row.size() != in.t_s.size()) throw std::invalid_argument("u_exec row of another length than t");
    H5::DataSet u = where.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims), sets.Layout(2, dims));
    for (hsize_t r = 0; r < dims[0]; ++r) sets.WriteRow(u, dims, r, rows[r].data());
    Attach(u, trial, 0);
    Attach(u, t, 1);
    return u;
  };
  if (in.channels.empty()) {
    H5::DataSet u = write(root, "u_exec", in.u_kN);
    Describe(u, "kN", "executed learning input u_exec of each trial (Algorithm 1, line 4)");
    return;
  }
  H5::Group group = root.createGroup("u_exec");
  for (const auto& c : in.channels) {
    H5::DataSet u = write(group, c.actuator, c.rows);
    Describe(u, c.unit == "kN" ? "kN" : "N m",
             "executed learning input of the channel on actuator " + c.actuator + " (learning from mesh " +
                 c.feedback_mesh + "), each trial");
  }
}

void WriteTraceH5Unchecked(const std::string& path, const std::vector<NamedTrial>& trials,
                           const std::vector<GroupLink>& links, const InputRows* inputs, const Config& config) {
  H5::Exception::dontPrint();
  Sets sets(config.output.h5_deflate_level);
  H5::H5File file(path, H5F_ACC_TRUNC);
  H5::Group root = file.openGroup("/");
  StringAttribute(root, "config", ToYaml(config));
  StringAttribute(root, "config_hash", ConfigHash(config));
  StringAttribute(root, "gearsim_version", kVersion);
  StringAttribute(root, "title", "gearsim trial traces");
  StringAttribute(root, "source", std::string("gearsim ") + kVersion);
  // a failed write throws out of here; the file's destructor then says "H5Fclose failed"
  // (it cannot flush), and closing it by hand would crash HDF5 1.10.8: see HDF5FileLeftOpen
  for (const auto& nt : trials) WriteTrial(file, nt, sets, config);
  for (const auto& l : links) file.link(H5L_TYPE_SOFT, "/" + l.target, "/" + l.name);
  if (inputs) WriteInputs(file, *inputs, sets);
  sets.Flush();
  file.close();
}

}  // namespace

void WriteTraceH5(const std::string& path, const std::vector<NamedTrial>& trials,
                  const std::vector<GroupLink>& links, const InputRows* inputs, const Config& config) {
  // Debian's HDF5 is not built thread-safe: one writer at a time (perturb's workers)
  static std::mutex hdf5;
  std::lock_guard<std::mutex> lock(hdf5);
  // H5::Exception is not a std::exception: say what failed, with the path, as every io error
  try {
    WriteTraceH5Unchecked(path, trials, links, inputs, config);
  } catch (const H5::Exception& e) {
    // a write that failed (a full disk) leaves HDF5 a file it cannot close: its library end
    // at exit would crash on it, so the process must end without it (HDF5FileLeftOpen)
    g_file_left_open = true;
    const int err = errno;
    std::string why = e.getFuncName() + ": " + e.getDetailMsg();
    if (err == ENOSPC || err == EDQUOT) why += " (" + std::string(std::strerror(err)) + ")";
    throw std::runtime_error("cannot write " + path + ": HDF5 " + why);
  }
}

bool HDF5FileLeftOpen() { return g_file_left_open; }

}  // namespace gearilc::io
