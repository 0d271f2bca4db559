#include "trajsim/records/h5_recorder.hpp"

// the HDF5 C API: status codes rather than exceptions, and the object-creation
// properties (timestamps, filters) the C++ API does not wrap
#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "trajsim/io/atomic_path.hpp"

namespace trajsim::sim {
namespace {

// ---------------------------------------------------------------- HDF5 plumbing

// HDF5 1.10 keeps a file whose close failed (a write error while flushing,
// e.g. disk full) half-destroyed in its ID table, and its atexit teardown then
// dereferences it and crashes (HDFGroup/hdf5#2291, fixed in 1.14). We close
// every file ourselves, so skip that teardown. It only takes effect before the
// process's first HDF5 call, hence a static initializer.
[[maybe_unused]] const bool g_no_hdf5_atexit = (H5dont_atexit(), true);

// the most useful line of the current HDF5 error stack: the system's reason
// ("error message = '...'") if an entry has one, else the innermost description
std::string hdf5_reason() {
  struct Found {
    std::string innermost, system;
  } found;
  auto visit = [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
    auto* f = static_cast<Found*>(data);
    const std::string desc = e->desc != nullptr ? e->desc : "";
    if (n == 0) f->innermost = desc;
    const std::string key = "error message = '";
    if (const auto at = desc.find(key); f->system.empty() && at != std::string::npos) {
      const auto begin = at + key.size();
      f->system = desc.substr(begin, desc.find('\'', begin) - begin);
    }
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, visit, &found);
  return !found.system.empty() ? found.system : found.innermost;
}

// the reason of the latest failed HDF5 call in this thread, taken from the
// error stack at once: the next HDF5 call (even a close) clears the stack
thread_local std::string t_reason;

void capture_reason() {
  if (std::string r = hdf5_reason(); !r.empty()) t_reason = std::move(r);
}

// true if an HDF5 status is a success; on failure, captures the reason
bool ok(herr_t status) {
  if (status >= 0) return true;
  capture_reason();
  return false;
}

// an HDF5 identifier closed by its own close function; an invalid one (a
// failed call) captures the reason
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {
    if (id_ < 0) capture_reason();
  }
  ~Handle() { close(); }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      close();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

  /// Closes now; false if HDF5 reported an error (closing a file flushes it).
  bool close() {
    if (id_ < 0) return true;
    const bool closed = ok(closer_(id_));
    id_ = H5I_INVALID_HID;
    return closed;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

Handle plist(hid_t cls) { return Handle(H5Pcreate(cls), H5Pclose); }
Handle space(int rank, const hsize_t* dims, const hsize_t* maxdims = nullptr) {
  return Handle(H5Screate_simple(rank, dims, maxdims), H5Sclose);
}
Handle scalar_space() { return Handle(H5Screate(H5S_SCALAR), H5Sclose); }

// a UTF-8 variable-length string type
Handle utf8_string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (t.valid() && (!ok(H5Tset_size(t.get(), H5T_VARIABLE)) || !ok(H5Tset_cset(t.get(), H5T_CSET_UTF8)))) return {};
  return t;
}

// silences HDF5's automatic error-stack printing for this scope (per thread),
// restoring the previous handler afterwards; errors become Result messages
class QuietErrors {
 public:
  QuietErrors() {
    t_reason.clear();
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// "PATH: WHAT (REASON)", with the reason captured at the failed call
Error h5_error(const std::string& path, const std::string& what) {
  capture_reason();  // a failure no Handle or ok() saw
  Error e{path + ": " + what + " (" + (t_reason.empty() ? "HDF5 error" : t_reason) + ")"};
  t_reason.clear();
  return e;
}

bool write_string_attribute(hid_t object, const char* name, const std::string& value) {
  Handle type = utf8_string_type();
  Handle sp = scalar_space();
  if (!type.valid() || !sp.valid()) return false;
  Handle attr(H5Acreate2(object, name, type.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* text = value.c_str();
  return attr.valid() && ok(H5Awrite(attr.get(), type.get(), &text));
}

// a 1-D array of UTF-8 strings (h5py reads it as an array of str)
bool write_strings_attribute(hid_t object, const char* name, const std::vector<std::string>& values) {
  Handle type = utf8_string_type();
  const hsize_t n = values.size();
  Handle sp(H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (!type.valid() || !sp.valid()) return false;
  Handle attr(H5Acreate2(object, name, type.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  std::vector<const char*> texts;
  for (const auto& v : values) texts.push_back(v.c_str());
  return attr.valid() && ok(H5Awrite(attr.get(), type.get(), texts.data()));
}

bool write_double_attribute(hid_t object, const char* name, double value) {
  Handle sp = scalar_space();
  if (!sp.valid()) return false;
  Handle attr(H5Acreate2(object, name, H5T_IEEE_F64LE, sp.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  return attr.valid() && ok(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value));
}

// deflate can be written (it is optional in HDF5 builds)
bool deflate_available() {
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) return false;
  unsigned flags = 0;
  return H5Zget_filter_info(H5Z_FILTER_DEFLATE, &flags) >= 0 && (flags & H5Z_FILTER_CONFIG_ENCODE_ENABLED) != 0;
}

// ---------------------------------------------------------------- layout

// what a dataset's columns count
enum class Columns { none, joints, actuators, xyz };

struct DatasetSpec {
  const char* path;
  Columns columns;  // none: a 1-D dataset
  const char* units;
  const char* description;
};

// the float64 datasets, in Channel order
enum Channel { kTime, kQRef, kQdRef, kQddRef, kQdddRef, kQ, kQd, kTorque, kToolRef, kTool, kToolAcc, kChannels };
constexpr std::array<DatasetSpec, kChannels> kDoubleSets = {{
    {"/time", Columns::none, "s", "time since the start of the move"},
    {"/reference/q", Columns::joints, "rad or m", "reference position, one column per joint in actuator order"},
    {"/reference/qd", Columns::joints, "rad/s or m/s", "reference velocity"},
    {"/reference/qdd", Columns::joints, "rad/s^2 or m/s^2", "reference acceleration"},
    {"/reference/qddd", Columns::joints, "rad/s^3 or m/s^3", "reference jerk"},
    {"/measured/q", Columns::joints, "rad or m",
     "simulated position of the controlled joints (the true state; the controller reads it plus the scenario's "
     "sensor noise, when it has any)"},
    {"/measured/qd", Columns::joints, "rad/s or m/s", "simulated velocity of the controlled joints (the true state)"},
    {"/torque", Columns::actuators, "N·m or N", "applied actuator torque or force, after saturation"},
    {"/tool/reference", Columns::xyz, "m", "tool position the reference implies, world x y z"},
    {"/tool/measured", Columns::xyz, "m", "simulated tool position, world x y z"},
    {"/tool/acceleration", Columns::xyz, "m/s^2",
     "the tool's accelerometer: proper acceleration of the tool site (gravity included), tool frame x y z"},
}};
constexpr DatasetSpec kSaturatedSet = {"/saturated", Columns::actuators, "1",
                                       "1 where the actuator command was clipped at its limit, else 0 (uint8)"};
// compliant robots only: one column per passive joint (RunAttributes::passive_joint_names)
constexpr DatasetSpec kDeflectionSet = {
    "/measured/deflection", Columns::joints, "rad or m",
    "simulated position of each passive joint (a flexible joint's or link's spring): its deflection, one column "
    "per passive joint in the order of the root attribute passive_joint_names"};
constexpr std::array<const char*, 3> kGroups = {"/reference", "/measured", "/tool"};

std::size_t column_count(Columns c, std::size_t joints, std::size_t actuators) {
  switch (c) {
    case Columns::none: return 1;
    case Columns::joints: return joints;
    case Columns::actuators: return actuators;
    case Columns::xyz: return 3;
  }
  return 1;
}

// one dataset being written, and its rows not yet written
template <class T>
struct Series {
  const DatasetSpec* spec = nullptr;
  Handle dataset;
  std::size_t cols = 0;
  std::vector<T> buffer;  // row-major, capacity kH5ChunkRows * cols, reserved once
};

// the in-memory HDF5 type of T
template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) {
    return H5T_NATIVE_DOUBLE;
  } else {
    static_assert(std::is_same_v<T, std::uint8_t>);
    return H5T_NATIVE_UINT8;
  }
}

// an empty extendible chunked dataset with its attributes
template <class T>
bool create_dataset(hid_t file, const DatasetSpec& spec, hid_t file_type, std::size_t cols, int deflate_level,
                    Series<T>& out) {
  const int rank = spec.columns == Columns::none ? 1 : 2;
  const hsize_t dims[2] = {0, cols};
  const hsize_t maxdims[2] = {H5S_UNLIMITED, cols};
  const hsize_t chunk[2] = {kH5ChunkRows, cols};
  Handle sp = space(rank, dims, maxdims);
  Handle dcpl = plist(H5P_DATASET_CREATE);
  if (!sp.valid() || !dcpl.valid()) return false;

  // chunked, padded with zeros (so the unwritten tail of the last chunk is
  // deterministic), no timestamps, optionally shuffle + deflate
  const T fill{};
  if (!ok(H5Pset_chunk(dcpl.get(), rank, chunk)) || !ok(H5Pset_fill_value(dcpl.get(), native_type<T>(), &fill)) ||
      !ok(H5Pset_obj_track_times(dcpl.get(), false))) {
    return false;
  }
  if (deflate_level > 0 &&
      (!ok(H5Pset_shuffle(dcpl.get())) || !ok(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(deflate_level))))) {
    return false;
  }

  // a chunk cache of two chunks: rows are written once, whole chunks at a time
  Handle dapl = plist(H5P_DATASET_ACCESS);
  const std::size_t chunk_bytes = kH5ChunkRows * cols * sizeof(T);
  if (!dapl.valid() || !ok(H5Pset_chunk_cache(dapl.get(), 7, 2 * chunk_bytes, 1.0))) return false;

  out.spec = &spec;
  out.cols = cols;
  out.dataset = Handle(H5Dcreate2(file, spec.path, file_type, sp.get(), H5P_DEFAULT, dcpl.get(), dapl.get()), H5Dclose);
  out.buffer.reserve(kH5ChunkRows * cols);
  return out.dataset.valid() && write_string_attribute(out.dataset.get(), "units", spec.units) &&
         write_string_attribute(out.dataset.get(), "description", spec.description);
}

// appends `rows` buffered rows after `written` rows
template <class T>
bool append_rows(Series<T>& s, std::size_t written, std::size_t rows) {
  const int rank = s.spec->columns == Columns::none ? 1 : 2;
  const hsize_t extent[2] = {written + rows, s.cols};
  const hsize_t start[2] = {written, 0};
  const hsize_t count[2] = {rows, s.cols};
  if (!ok(H5Dset_extent(s.dataset.get(), extent))) return false;
  Handle file_space(H5Dget_space(s.dataset.get()), H5Sclose);
  Handle mem_space = space(rank, count);
  return file_space.valid() && mem_space.valid() &&
         ok(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr)) &&
         ok(H5Dwrite(s.dataset.get(), native_type<T>(), mem_space.get(), file_space.get(), H5P_DEFAULT,
                     s.buffer.data()));
}

}  // namespace

// ---------------------------------------------------------------- H5Recorder

struct H5Recorder::State {
  explicit State(const std::string& final_path) : target(final_path) {}

  AtomicPath target;  // declared first: removes the temporary file after everything below is closed
  Handle file;
  std::array<Series<double>, kChannels> series;
  Series<std::uint8_t> saturated;
  Series<double> deflection;  // passive > 0 only
  std::size_t joints = 0, actuators = 0, passive = 0;
  std::size_t rows = 0;      // samples added
  std::size_t written = 0;   // rows in the file
  std::size_t buffered = 0;  // rows in the buffers
  std::optional<Error> error;
  bool finished = false;

  // writes the buffered rows; the first failure is kept in `error`
  void flush() {
    if (!error && buffered > 0) {
      QuietErrors quiet;
      bool ok = true;
      for (auto& s : series) ok = ok && append_rows(s, written, buffered);
      ok = ok && append_rows(saturated, written, buffered);
      if (passive > 0) ok = ok && append_rows(deflection, written, buffered);
      if (ok) {
        written += buffered;
      } else {
        error = h5_error(target.final_path(), "cannot write");
      }
    }
    // buffers keep their capacity: memory stays flat
    for (auto& s : series) s.buffer.clear();
    saturated.buffer.clear();
    deflection.buffer.clear();
    buffered = 0;
  }
};

H5Recorder::H5Recorder(std::unique_ptr<State> state) : state_(std::move(state)) {}
H5Recorder::~H5Recorder() = default;

Result<std::unique_ptr<H5Recorder>> H5Recorder::create(const std::string& final_path, const RunAttributes& attrs,
                                                       int joints, int actuators, const H5RecorderOptions& options) {
  if (joints < 1) return in_context(final_path, invalid("joints", joints, "must be at least 1"));
  if (actuators < 1) return in_context(final_path, invalid("actuators", actuators, "must be at least 1"));
  for (const auto& [name, values] :
       {std::pair{"joint_names", &attrs.joint_names}, {"joint_units", &attrs.joint_units}}) {
    if (!values->empty() && values->size() != static_cast<std::size_t>(joints)) {
      return in_context(final_path, Error{std::string(name) + ": " + std::to_string(values->size()) + " entries for " +
                                          std::to_string(joints) + " joints"});
    }
  }
  if (attrs.passive_joint_units.size() != attrs.passive_joint_names.size()) {
    return in_context(
        final_path, Error{"passive_joint_units: " + std::to_string(attrs.passive_joint_units.size()) + " entries for " +
                          std::to_string(attrs.passive_joint_names.size()) + " passive joints"});
  }
  if (options.deflate_level < 0 || options.deflate_level > 9) {
    return in_context(final_path, invalid("deflate_level", options.deflate_level, "must be 0 (off) to 9"));
  }
  QuietErrors quiet;
  auto st = std::make_unique<State>(final_path);
  st->joints = static_cast<std::size_t>(joints);
  st->actuators = static_cast<std::size_t>(actuators);
  st->passive = attrs.passive_joint_names.size();
  const std::string& temp = st->target.temp_path();

  // create the temporary file ourselves first, exclusively and never through a link (HDF5
  // then truncates this file of ours), and for a plain reason when the directory is not writable
  const int fd = create_exclusive(temp);
  if (fd < 0) return Error{final_path + ": cannot create (" + std::strerror(errno) + ")"};
  ::close(fd);

  // the file, its root group without timestamps, in the HDF5 1.10 format: its
  // chunk index for one unlimited dimension (an extensible array) keeps memory
  // flat; the 1.8 format's B-tree grows with the row count
  Handle fcpl = plist(H5P_FILE_CREATE);
  Handle fapl = plist(H5P_FILE_ACCESS);
  if (!fcpl.valid() || !fapl.valid() || !ok(H5Pset_obj_track_times(fcpl.get(), false)) ||
      !ok(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110))) {
    return h5_error(final_path, "cannot create the HDF5 file");
  }
  st->file = Handle(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose);
  if (!st->file.valid()) return h5_error(final_path, "cannot create the HDF5 file");
  const hid_t file = st->file.get();

  // root attributes
  const std::pair<const char*, const std::string*> texts[] = {{"scenario", &attrs.scenario},
                                                              {"profile", &attrs.profile},
                                                              {"controller", &attrs.controller},
                                                              {"gains", &attrs.gains},
                                                              {"mujoco_version", &attrs.mujoco_version},
                                                              {"trajsim_version", &attrs.trajsim_version}};
  for (const auto& [name, value] : texts) {
    if (!write_string_attribute(file, name, *value)) {
      return h5_error(final_path, std::string("cannot write attribute ") + name);
    }
  }
  if (!write_double_attribute(file, "timestep", attrs.timestep)) {
    return h5_error(final_path, "cannot write attribute timestep");
  }
  for (const auto& [name, values] : {std::pair{"joint_names", &attrs.joint_names},
                                     {"joint_units", &attrs.joint_units},
                                     {"passive_joint_names", &attrs.passive_joint_names},
                                     {"passive_joint_units", &attrs.passive_joint_units}}) {
    if (!values->empty() && !write_strings_attribute(file, name, *values)) {
      return h5_error(final_path, std::string("cannot write attribute ") + name);
    }
  }
  if (attrs.move_duration && !write_double_attribute(file, "move_duration", *attrs.move_duration)) {
    return h5_error(final_path, "cannot write attribute move_duration");
  }

  // groups, without timestamps
  Handle gcpl = plist(H5P_GROUP_CREATE);
  if (!gcpl.valid() || !ok(H5Pset_obj_track_times(gcpl.get(), false))) {
    return h5_error(final_path, "cannot create groups");
  }
  for (const char* name : kGroups) {
    Handle g(H5Gcreate2(file, name, H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
    if (!g.valid()) return h5_error(final_path, std::string("cannot create group ") + name);
  }

  // datasets
  const int deflate_level = deflate_available() ? options.deflate_level : 0;
  for (int c = 0; c < kChannels; ++c) {
    const DatasetSpec& spec = kDoubleSets[c];
    if (!create_dataset(file, spec, H5T_IEEE_F64LE, column_count(spec.columns, st->joints, st->actuators),
                        deflate_level, st->series[c])) {
      return h5_error(final_path, std::string("cannot create dataset ") + spec.path);
    }
  }
  if (!create_dataset(file, kSaturatedSet, H5T_STD_U8LE, st->actuators, deflate_level, st->saturated)) {
    return h5_error(final_path, std::string("cannot create dataset ") + kSaturatedSet.path);
  }
  if (st->passive > 0 &&
      !create_dataset(file, kDeflectionSet, H5T_IEEE_F64LE, st->passive, deflate_level, st->deflection)) {
    return h5_error(final_path, std::string("cannot create dataset ") + kDeflectionSet.path);
  }
  return std::unique_ptr<H5Recorder>(new H5Recorder(std::move(st)));
}

void H5Recorder::add(const Sample& s) {
  State& st = *state_;
  if (st.finished) throw std::logic_error("H5Recorder::add() after finish(): " + st.target.final_path());

  // lengths are fixed by create(): a mismatch is a bug in the caller
  auto check = [&](std::size_t size, std::size_t expected, const char* field) {
    if (size != expected) {
      throw std::invalid_argument("H5Recorder::add(): Sample::" + std::string(field) + " has " + std::to_string(size) +
                                  " entries, expected " + std::to_string(expected));
    }
  };
  check(s.q_ref.size(), st.joints, "q_ref");
  check(s.qd_ref.size(), st.joints, "qd_ref");
  check(s.qdd_ref.size(), st.joints, "qdd_ref");
  check(s.qddd_ref.size(), st.joints, "qddd_ref");
  check(s.q.size(), st.joints, "q");
  check(s.qd.size(), st.joints, "qd");
  check(s.torque.size(), st.actuators, "torque");
  check(s.saturated.size(), st.actuators, "saturated");
  if (st.passive > 0) check(s.deflection.size(), st.passive, "deflection");
  ++st.rows;
  if (st.error) return;  // the file is already lost; keep memory flat

  // one row into each buffer (capacity reserved: no allocation)
  auto append = [&](Channel c, std::span<const double> v) {
    st.series[c].buffer.insert(st.series[c].buffer.end(), v.begin(), v.end());
  };
  st.series[kTime].buffer.push_back(s.t);
  append(kQRef, s.q_ref);
  append(kQdRef, s.qd_ref);
  append(kQddRef, s.qdd_ref);
  append(kQdddRef, s.qddd_ref);
  append(kQ, s.q);
  append(kQd, s.qd);
  append(kTorque, s.torque);
  append(kToolRef, std::span<const double>(s.tool_ref.data(), 3));
  append(kTool, std::span<const double>(s.tool.data(), 3));
  append(kToolAcc, std::span<const double>(s.tool_acc.data(), 3));
  for (const bool b : s.saturated) st.saturated.buffer.push_back(b ? 1 : 0);
  if (st.passive > 0) st.deflection.buffer.insert(st.deflection.buffer.end(), s.deflection.begin(), s.deflection.end());
  if (++st.buffered == kH5ChunkRows) st.flush();
}

std::optional<Error> H5Recorder::finish() {
  auto closed = close();
  if (!closed) return closed.error();
  return closed->commit();
}

Result<AtomicPath> H5Recorder::close() {
  State& st = *state_;
  if (st.finished) throw std::logic_error("H5Recorder::finish() or close() called twice: " + st.target.final_path());
  st.finished = true;
  st.flush();

  // close datasets, then the file (which flushes it); every status counts
  {
    QuietErrors quiet;
    bool closed = true;
    for (auto& s : st.series) closed = s.dataset.close() && closed;
    closed = st.saturated.dataset.close() && closed;
    if (st.passive > 0) closed = st.deflection.dataset.close() && closed;
    closed = st.file.close() && closed;
    if (!closed && !st.error) st.error = h5_error(st.target.final_path(), "cannot close");
  }
  if (st.error) {
    st.target.discard();
    return *st.error;
  }
  return std::move(st.target);
}

std::size_t H5Recorder::rows() const { return state_->rows; }

std::size_t H5Recorder::row_bytes(int joints, int actuators, int passive) {
  std::size_t doubles = 0;
  for (const auto& spec : kDoubleSets) {
    doubles += spec.columns == Columns::none     ? 1
               : spec.columns == Columns::joints ? static_cast<std::size_t>(joints)
               : spec.columns == Columns::xyz    ? 3
                                                 : static_cast<std::size_t>(actuators);
  }
  doubles += static_cast<std::size_t>(passive);
  return doubles * sizeof(double) + static_cast<std::size_t>(actuators) * sizeof(std::uint8_t);
}

std::size_t H5Recorder::buffer_capacity_bytes() const {
  std::size_t bytes = state_->saturated.buffer.capacity() * sizeof(std::uint8_t) +
                      state_->deflection.buffer.capacity() * sizeof(double);
  for (const auto& s : state_->series) bytes += s.buffer.capacity() * sizeof(double);
  return bytes;
}

const std::string& H5Recorder::final_path() const { return state_->target.final_path(); }

// ---------------------------------------------------------------- read_run_h5

namespace {

// a string attribute, variable or fixed length
Result<std::string> read_string_attribute(hid_t object, const char* name, const std::string& where) {
  if (H5Aexists(object, name) <= 0) return Error{where + ": missing attribute '" + name + "'"};
  Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  Handle type(attr.valid() ? H5Aget_type(attr.get()) : H5I_INVALID_HID, H5Tclose);
  if (!type.valid()) return h5_error(where, std::string("cannot read attribute '") + name + "'");
  if (H5Tget_class(type.get()) != H5T_STRING) return Error{where + ": attribute '" + name + "' is not a string"};

  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    char* text = nullptr;
    if (!mem.valid() || !ok(H5Tset_size(mem.get(), H5T_VARIABLE)) ||
        !ok(H5Tset_cset(mem.get(), H5Tget_cset(type.get()))) || !ok(H5Aread(attr.get(), mem.get(), &text))) {
      return h5_error(where, std::string("cannot read attribute '") + name + "'");
    }
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  // fixed length: up to the first NUL, trailing pad spaces dropped
  std::string value(H5Tget_size(type.get()), '\0');
  if (!ok(H5Aread(attr.get(), type.get(), value.data()))) {
    return h5_error(where, std::string("cannot read attribute '") + name + "'");
  }
  value.resize(std::strlen(value.c_str()));
  if (H5Tget_strpad(type.get()) == H5T_STR_SPACEPAD) value.erase(value.find_last_not_of(' ') + 1);
  return value;
}

// a 1-D array of variable-length strings (joint_names, joint_units)
Result<std::vector<std::string>> read_strings_attribute(hid_t object, const char* name, const std::string& where) {
  Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  Handle type(attr.valid() ? H5Aget_type(attr.get()) : H5I_INVALID_HID, H5Tclose);
  Handle sp(attr.valid() ? H5Aget_space(attr.get()) : H5I_INVALID_HID, H5Sclose);
  if (!type.valid() || !sp.valid()) return h5_error(where, std::string("cannot read attribute '") + name + "'");
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) <= 0 ||
      H5Sget_simple_extent_ndims(sp.get()) != 1) {
    return Error{where + ": attribute '" + name + "' is not a list of strings"};
  }
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp.get()));
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  std::vector<char*> texts(n, nullptr);
  if (!mem.valid() || !ok(H5Tset_size(mem.get(), H5T_VARIABLE)) || !ok(H5Tset_cset(mem.get(), H5T_CSET_UTF8)) ||
      !ok(H5Aread(attr.get(), mem.get(), texts.data()))) {
    return h5_error(where, std::string("cannot read attribute '") + name + "'");
  }
  std::vector<std::string> out;
  for (char* t : texts) {
    out.emplace_back(t != nullptr ? t : "");
    H5free_memory(t);
  }
  return out;
}

Result<double> read_double_attribute(hid_t object, const char* name, const std::string& where) {
  if (H5Aexists(object, name) <= 0) return Error{where + ": missing attribute '" + name + "'"};
  Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  Handle sp(attr.valid() ? H5Aget_space(attr.get()) : H5I_INVALID_HID, H5Sclose);
  if (!sp.valid()) return h5_error(where, std::string("cannot read attribute '") + name + "'");
  if (H5Sget_simple_extent_npoints(sp.get()) != 1) return Error{where + ": attribute '" + name + "' is not one number"};
  double value = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
    return Error{where + ": attribute '" + name + "' is not a number"};
  }
  return value;
}

// a whole 1-D (cols = 1) or 2-D dataset, converted to T
template <class T>
std::optional<Error> read_dataset(hid_t file, const DatasetSpec& spec, hid_t mem_type, const std::string& path,
                                  Table<T>& out, std::map<std::string, std::string>& units) {
  Handle ds(H5Dopen2(file, spec.path, H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) return Error{path + ": missing dataset " + spec.path};
  Handle sp(H5Dget_space(ds.get()), H5Sclose);
  Handle type(H5Dget_type(ds.get()), H5Tclose);
  if (!sp.valid() || !type.valid()) return h5_error(path, std::string("cannot read ") + spec.path);

  // shape and element class
  const int rank = spec.columns == Columns::none ? 1 : 2;
  hsize_t dims[2] = {0, 1};
  if (H5Sget_simple_extent_ndims(sp.get()) != rank || H5Sget_simple_extent_dims(sp.get(), dims, nullptr) < 0) {
    return Error{path + ": " + spec.path + " must have " + std::to_string(rank) + " dimension(s)"};
  }
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) return Error{path + ": " + spec.path + " is not numeric"};

  out.rows = dims[0];
  out.cols = dims[1];
  out.values.resize(out.rows * out.cols);
  if (!out.values.empty() && !ok(H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()))) {
    return h5_error(path, std::string("cannot read ") + spec.path);
  }
  if (H5Aexists(ds.get(), "units") > 0) {
    auto u = read_string_attribute(ds.get(), "units", path + ": " + spec.path);
    if (!u) return u.error();
    units[spec.path] = *u;
  }
  return std::nullopt;
}

// every table has N rows and the columns the layout says
std::optional<Error> check_shapes(const RunData& d, const std::string& path) {
  const std::size_t n = d.rows();
  const std::size_t joints = d.q_ref.cols, actuators = d.torque.cols;
  const std::pair<const char*, const Table<double>*> tables[] = {
      {"/reference/q", &d.q_ref},     {"/reference/qd", &d.qd_ref},
      {"/reference/qdd", &d.qdd_ref}, {"/reference/qddd", &d.qddd_ref},
      {"/measured/q", &d.q},          {"/measured/qd", &d.qd},
      {"/torque", &d.torque},         {"/tool/reference", &d.tool_ref},
      {"/tool/measured", &d.tool},    {"/tool/acceleration", &d.tool_acc}};
  for (const auto& [name, t] : tables) {
    if (t->rows != n) {
      return Error{path + ": " + name + " has " + std::to_string(t->rows) + " rows, /time has " + std::to_string(n)};
    }
  }
  for (const auto* t : {&d.qd_ref, &d.qdd_ref, &d.qddd_ref, &d.q, &d.qd}) {
    if (t->cols != joints) return Error{path + ": joint datasets disagree on the number of joints"};
  }
  if (d.tool_ref.cols != 3 || d.tool.cols != 3 || d.tool_acc.cols != 3)
    return Error{path + ": /tool datasets must have 3 columns"};
  if (d.saturated.cols != 0 && (d.saturated.rows != n || d.saturated.cols != actuators)) {
    return Error{path + ": /saturated must have the shape of /torque"};
  }
  if (d.deflection.cols != 0 &&
      (d.deflection.rows != n ||
       (!d.attributes.passive_joint_names.empty() && d.deflection.cols != d.attributes.passive_joint_names.size()))) {
    return Error{path + ": /measured/deflection must have N rows and one column per passive joint"};
  }
  return std::nullopt;
}

}  // namespace

Result<RunData> read_run_h5(const std::string& path) {
  QuietErrors quiet;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error{path + ": cannot open (No such file or directory)"};
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) return h5_error(path, "cannot open as HDF5");
  const hid_t f = file.get();
  RunData d;

  // root attributes
  const std::pair<const char*, std::string*> texts[] = {{"scenario", &d.attributes.scenario},
                                                        {"profile", &d.attributes.profile},
                                                        {"controller", &d.attributes.controller},
                                                        {"gains", &d.attributes.gains},
                                                        {"mujoco_version", &d.attributes.mujoco_version},
                                                        {"trajsim_version", &d.attributes.trajsim_version}};
  for (const auto& [name, value] : texts) {
    auto v = read_string_attribute(f, name, path);
    if (!v) return v.error();
    *value = std::move(v).value();
  }
  auto timestep = read_double_attribute(f, "timestep", path);
  if (!timestep) return timestep.error();
  d.attributes.timestep = *timestep;
  // (files before them have neither)
  for (const auto& [name, values] : {std::pair{"joint_names", &d.attributes.joint_names},
                                     {"joint_units", &d.attributes.joint_units},
                                     {"passive_joint_names", &d.attributes.passive_joint_names},
                                     {"passive_joint_units", &d.attributes.passive_joint_units}}) {
    if (H5Aexists(f, name) <= 0) continue;
    auto v = read_strings_attribute(f, name, path);
    if (!v) return v.error();
    *values = std::move(v).value();
  }
  if (H5Aexists(f, "move_duration") > 0) {
    auto move = read_double_attribute(f, "move_duration", path);
    if (!move) return move.error();
    d.attributes.move_duration = *move;
  }

  // datasets
  Table<double>* tables[kChannels] = {nullptr, &d.q_ref,  &d.qd_ref,   &d.qdd_ref, &d.qddd_ref, &d.q,
                                      &d.qd,   &d.torque, &d.tool_ref, &d.tool,    &d.tool_acc};
  Table<double> time;
  tables[kTime] = &time;
  for (int c = 0; c < kChannels; ++c) {
    if (auto e = read_dataset(f, kDoubleSets[c], H5T_NATIVE_DOUBLE, path, *tables[c], d.units)) return *e;
  }
  d.time = std::move(time.values);
  if (H5Lexists(f, "saturated", H5P_DEFAULT) > 0) {
    if (auto e = read_dataset(f, kSaturatedSet, H5T_NATIVE_UINT8, path, d.saturated, d.units)) return *e;
  }
  if (H5Lexists(f, "measured/deflection", H5P_DEFAULT) > 0) {
    if (auto e = read_dataset(f, kDeflectionSet, H5T_NATIVE_DOUBLE, path, d.deflection, d.units)) return *e;
  }
  if (auto e = check_shapes(d, path)) return *e;
  return d;
}

}  // namespace trajsim::sim
