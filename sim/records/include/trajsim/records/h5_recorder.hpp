// H5Recorder: the SampleSink that writes run.h5, and read_run_h5, which loads
// one back. Layout (docs/ARCHITECTURE.md, "run.h5"); every dataset is float64 unless
// noted, row i is sample i, columns are joints / actuators in actuator order:
//
//   /time                N            "s"
//   /reference/q         N × joints   "rad or m"
//   /reference/qd        N × joints   "rad/s or m/s"
//   /reference/qdd       N × joints   "rad/s^2 or m/s^2"
//   /reference/qddd      N × joints   "rad/s^3 or m/s^3"
//   /measured/q          N × joints   "rad or m"
//   /measured/qd         N × joints   "rad/s or m/s"
//   /torque              N × actuators "N·m or N"   (applied, after saturation)
//   /saturated           N × actuators uint8 0/1, "1"  (addition: command clipped at the limit)
//   /tool/reference      N × 3        "m"
//   /tool/measured       N × 3        "m"
//   /tool/acceleration   N × 3        "m/s^2"  (the tool's accelerometer: proper acceleration,
//                                              gravity included, in the tool site's frame)
//   /measured/deflection N × passive  "rad or m" (compliant robots only: each passive joint's
//                                              position, its spring's deflection)
//
// Each dataset carries string attributes "units" (as above) and "description".
// Root attributes (see RunAttributes): scenario, profile, controller, gains,
// mujoco_version, trajsim_version (UTF-8 variable-length strings), timestep
// (float64, [s]), and when given joint_names, joint_units (1-D arrays of UTF-8
// strings, one per joint column: "rad" or "m"), passive_joint_names, passive_joint_units
// (one per column of /measured/deflection) and move_duration (float64, [s]).
//
// Datasets are chunked kH5ChunkRows rows at a time and extendible (maximum
// rows unlimited); compression is optional (H5RecorderOptions). The file uses
// the HDF5 1.10 format (readable by HDF5 >= 1.10, e.g. h5py >= 2.7): its chunk
// index keeps the writer's memory flat however many rows. Object timestamps
// are off, so the same samples give the same file bytes. The file is written
// under a temporary name beside the final path and renamed by finish();
// without finish() nothing is left behind.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/metrics/sample.hpp"
#include "trajsim/io/atomic_path.hpp"

namespace trajsim::sim {

/// The root attributes of run.h5: what produced the samples.
struct RunAttributes {
  std::string scenario;         //!< the scenario's YAML text, verbatim
  std::string profile;          //!< profile name, e.g. "scurve"
  std::string controller;       //!< controller name, e.g. "computed_torque" (controller_name in scenario.hpp)
  std::string gains;            //!< controller gains as text, e.g. JSON {"kp": [..], "kd": [..]}
  double timestep = 0;          //!< physics time step [s]
  std::string mujoco_version;   //!< e.g. mj_versionString()
  std::string trajsim_version;  //!< version of the trajsim that wrote the file
  /// The controlled joints' names, in column order (a 1-D array of UTF-8 strings), and each
  /// joint's position unit, "rad" (revolute) or "m" (prismatic): the unit of its column in
  /// every joint dataset (velocity: per s, ...). Empty in files written before them.
  std::vector<std::string> joint_names, joint_units;
  /// A compliant robot's passive joints (their springs), in Robot::passive_joints() order, and
  /// each one's unit ("rad" or "m"): the columns of /measured/deflection. Empty for a rigid
  /// robot (no such dataset) and in files written before them.
  std::vector<std::string> passive_joint_names, passive_joint_units;
  /// The move's duration T [s] (the rows after it are the hold window); unset in older files.
  std::optional<double> move_duration;

  bool operator==(const RunAttributes&) const = default;
};

/// Rows per HDF5 chunk, and the rows the recorder buffers before writing them.
inline constexpr std::size_t kH5ChunkRows = 1024;

/// How run.h5 is stored; never what it contains.
struct H5RecorderOptions {
  /// 0: no compression (default here; run_scenario writes level 1). 1..9: shuffle +
  /// deflate at this level, if the HDF5 library can write deflate (otherwise uncompressed).
  /// Level 1 stores a run's file in 1/1.5 (the Omega) to 1/40 (a 60 s hold) of the bytes
  /// for 0-5% more CPU over the whole run (bench/README.md, "run.h5 compression").
  int deflate_level = 0;
};

/// Streams samples into run.h5 with memory independent of the run's length:
/// it holds at most kH5ChunkRows rows (buffer_capacity_bytes()) plus HDF5's
/// chunk cache, bounded per dataset.
class H5Recorder final : public SampleSink {
 public:
  /// Creates the file under a temporary name beside `final_path` and writes
  /// the root attributes. `joints` and `actuators` (≥ 1) are the column counts.
  /// Errors name `final_path`.
  static Result<std::unique_ptr<H5Recorder>> create(const std::string& final_path, const RunAttributes& attrs,
                                                    int joints, int actuators, const H5RecorderOptions& options = {});

  /// Removes the temporary file unless finish() succeeded.
  ~H5Recorder() override;
  H5Recorder(const H5Recorder&) = delete;
  H5Recorder& operator=(const H5Recorder&) = delete;

  /// Buffers one sample; writes a chunk each kH5ChunkRows samples. A write
  /// failure is kept and returned by finish() (later samples are dropped).
  /// Spans of the wrong length, or add() after finish(), are programmer errors
  /// (std::invalid_argument / std::logic_error).
  void add(const Sample& s) override;

  /// Writes the buffered rows, closes the file and renames it onto the final
  /// path. On error the temporary file is removed and the final path (and any
  /// older file there) is untouched. Call once.
  [[nodiscard]] std::optional<Error> finish();

  /// finish() without the rename: writes the buffered rows and closes the file, then hands
  /// over the complete temporary file uncommitted (the caller renames it, e.g. with its
  /// record: commit_with_record). On error the temporary file is removed. Call once, instead
  /// of finish().
  [[nodiscard]] Result<AtomicPath> close();

  /// The bytes one row takes in run.h5 (uncompressed data; HDF5's own overhead aside), for
  /// estimating a run's file before it is written.
  static std::size_t row_bytes(int joints, int actuators, int passive = 0);

  /// Samples added so far.
  std::size_t rows() const;

  /// Bytes reserved for buffered rows; fixed at create(), never grows.
  std::size_t buffer_capacity_bytes() const;

  const std::string& final_path() const;

 private:
  struct State;
  explicit H5Recorder(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

/// A dataset read back: row-major values, rows × cols.
template <class T>
struct Table {
  std::vector<T> values;
  std::size_t rows = 0;
  std::size_t cols = 0;

  const T& operator()(std::size_t row, std::size_t col) const { return values[row * cols + col]; }
};

/// Everything in a run.h5 (units as in the layout above).
struct RunData {
  RunAttributes attributes;
  std::vector<double> time;                        //!< /time [s]
  Table<double> q_ref, qd_ref, qdd_ref, qddd_ref;  //!< /reference/{q,qd,qdd,qddd}
  Table<double> q, qd;                             //!< /measured/{q,qd}
  Table<double> torque;                            //!< /torque
  Table<std::uint8_t> saturated;                   //!< /saturated; 0 × 0 if the file has none
  Table<double> tool_ref, tool;                    //!< /tool/{reference,measured} [m]
  Table<double> tool_acc;                          //!< /tool/acceleration [m/s^2], tool frame
  Table<double> deflection;                        //!< /measured/deflection; 0 × 0 if the file has none
  std::map<std::string, std::string> units;        //!< "units" attribute by dataset path, e.g. "/time" → "s"

  std::size_t rows() const { return time.size(); }
};

/// Loads a run.h5 and checks its shape (all datasets N rows, joint columns
/// consistent, tool 3 columns). Errors name `path`.
Result<RunData> read_run_h5(const std::string& path);

}  // namespace trajsim::sim
