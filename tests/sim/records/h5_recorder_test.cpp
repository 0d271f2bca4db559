// H5Recorder and read_run_h5: the run.h5 layout of docs/ARCHITECTURE.md, checked through
// our reader and independently through the raw HDF5 C API; bit-exact values,
// atomic replacement, clean failure, determinism and a fixed write buffer.
#include "trajsim/records/h5_recorder.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

// not a multiple of kH5ChunkRows: the last chunk is partial
constexpr std::size_t kRows = 2500;
constexpr int kJoints = 6;
// differs from kJoints so that a column mix-up shows
constexpr int kActuators = 4;

// the synthetic run: every value a known function of (row, column), with a few
// values whose bits are easy to lose (-0, NaN, a subnormal, infinity)
struct Synthetic {
  std::size_t rows = kRows;
  std::size_t joints = kJoints, actuators = kActuators;
  std::vector<double> time, q_ref, qd_ref, qdd_ref, qddd_ref, q, qd, torque, tool_ref, tool, tool_acc;
  std::vector<std::uint8_t> saturated;

  Synthetic(std::size_t n = kRows, std::size_t j = kJoints, std::size_t a = kActuators)
      : rows(n), joints(j), actuators(a) {
    for (std::size_t i = 0; i < rows; ++i) {
      const double x = 0.001 * static_cast<double>(i);
      time.push_back(x);
      for (std::size_t c = 0; c < joints; ++c) {
        const double arg = x + static_cast<double>(c);
        q_ref.push_back(std::sin(arg));
        qd_ref.push_back(std::cos(arg));
        qdd_ref.push_back(-std::sin(arg) / 3);
        qddd_ref.push_back(std::exp(-arg) * std::tan(arg));
        q.push_back(std::sin(arg) + 1e-4 * std::cos(7 * arg));
        qd.push_back(std::cos(arg) - 1e-3 * std::sin(5 * arg));
      }
      for (std::size_t c = 0; c < actuators; ++c) {
        torque.push_back(150 * std::sin(2 * x + static_cast<double>(c)));
        saturated.push_back((i + c) % 7 == 0 ? 1 : 0);
      }
      const double tr[3] = {std::cos(x), std::sin(x), 0.5 + 1e-6 * static_cast<double>(i)};
      for (int k = 0; k < 3; ++k) {
        tool_ref.push_back(tr[k]);
        tool.push_back(tr[k] + 1e-5 * std::sin(31 * x + k));
        tool_acc.push_back(k == 2 ? 9.81 + std::sin(60 * x) : 0.1 * std::cos(45 * x + k));
      }
    }
    if (rows > 2000) {
      qddd_ref[10] = -0.0;
      qddd_ref[11] = std::numeric_limits<double>::quiet_NaN();
      qddd_ref[12] = std::numeric_limits<double>::denorm_min();
      qddd_ref[13] = -std::numeric_limits<double>::infinity();
    }
  }

  // sample i, with spans into this object
  Sample sample(std::size_t i, std::unique_ptr<bool[]>& bools) const {
    bools = std::make_unique<bool[]>(actuators);
    for (std::size_t c = 0; c < actuators; ++c) bools[c] = saturated[i * actuators + c] != 0;
    auto row = [&](const std::vector<double>& v, std::size_t cols) {
      return std::span<const double>(v.data() + i * cols, cols);
    };
    Sample s;
    s.t = time[i];
    s.q_ref = row(q_ref, joints);
    s.qd_ref = row(qd_ref, joints);
    s.qdd_ref = row(qdd_ref, joints);
    s.qddd_ref = row(qddd_ref, joints);
    s.q = row(q, joints);
    s.qd = row(qd, joints);
    s.torque = row(torque, actuators);
    s.saturated = std::span<const bool>(bools.get(), actuators);
    s.tool_ref = Eigen::Vector3d(tool_ref[3 * i], tool_ref[3 * i + 1], tool_ref[3 * i + 2]);
    s.tool = Eigen::Vector3d(tool[3 * i], tool[3 * i + 1], tool[3 * i + 2]);
    s.tool_acc = Eigen::Vector3d(tool_acc[3 * i], tool_acc[3 * i + 1], tool_acc[3 * i + 2]);
    return s;
  }

  void feed(H5Recorder& r) const {
    std::unique_ptr<bool[]> bools;
    for (std::size_t i = 0; i < rows; ++i) r.add(sample(i, bools));
  }
};

RunAttributes test_attributes() {
  RunAttributes a;
  a.scenario = "name: reach\nrobot: ur5\nmove:\n  q0: [0, 0, 0, 0, 0, 0]\n  note: \"Größe ±1 N·m\"\n";
  a.profile = "scurve";
  a.controller = "computed_torque";
  a.gains = R"({"kp": [400, 400, 400, 100, 100, 100], "kd": [40, 40, 40, 20, 20, 20]})";
  a.timestep = 0.0005;
  a.mujoco_version = "2.2.2";
  a.trajsim_version = "0.1.0";
  return a;
}

// test_attributes() with the joint columns named (files before them had none)
RunAttributes named_attributes(std::size_t joints) {
  RunAttributes a = test_attributes();
  for (std::size_t i = 0; i < joints; ++i) {
    a.joint_names.push_back("jöint_" + std::to_string(i));
    a.joint_units.emplace_back(i == 2 ? "m" : "rad");
  }
  a.move_duration = 1.25;
  return a;
}

// bit-exact equality of two arrays (NaN equals itself, -0 differs from +0)
template <class T>
::testing::AssertionResult same_bits(const std::vector<T>& got, const std::vector<T>& want) {
  if (got.size() != want.size()) {
    return ::testing::AssertionFailure() << "size " << got.size() << " vs " << want.size();
  }
  for (std::size_t k = 0; k < got.size(); ++k) {
    if (std::memcmp(&got[k], &want[k], sizeof(T)) != 0) {
      return ::testing::AssertionFailure() << "entry " << k << ": " << +got[k] << " vs " << +want[k];
    }
  }
  return ::testing::AssertionSuccess();
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// a fresh empty directory per test, removed afterwards
class H5RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("trajsim_h5_recorder_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::set<std::string> entries() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }

  // records `data` into `name` and finishes; a test failure on any error
  void record(const std::string& name, const Synthetic& data, const RunAttributes& attrs = test_attributes(),
              const H5RecorderOptions& options = {}) {
    auto r = H5Recorder::create(path(name), attrs, static_cast<int>(data.joints), static_cast<int>(data.actuators),
                                options);
    ASSERT_TRUE(r.ok()) << r.error().message;
    auto rec = std::move(r).value();
    data.feed(*rec);
    EXPECT_EQ(rec->rows(), data.rows);
    const auto e = rec->finish();
    ASSERT_FALSE(e.has_value()) << e->message;
  }

  RunData read_or_fail(const std::string& name) {
    auto d = read_run_h5(path(name));
    if (!d) ADD_FAILURE() << d.error().message;
    return d.ok() ? std::move(d).value() : RunData{};
  }

  fs::path dir_;
};

// ---------------------------------------------------------------- round trip

TEST_F(H5RecorderTest, JointNamesUnitsAndTheMoveDurationRoundTrip) {
  // a UTF-8 name among them; absent in test_attributes() (an older file): read as empty/unset
  const Synthetic want;
  record("named.h5", want, named_attributes(kJoints));
  const RunData got = read_or_fail("named.h5");
  EXPECT_EQ(got.attributes, named_attributes(kJoints));
  EXPECT_EQ(got.attributes.joint_units[2], "m");
  record("plain.h5", want);
  const RunData plain = read_or_fail("plain.h5");
  EXPECT_TRUE(plain.attributes.joint_names.empty());
  EXPECT_FALSE(plain.attributes.move_duration);
  // a name per joint column, or none
  auto bad = H5Recorder::create(path("bad.h5"), named_attributes(kJoints - 1), kJoints, kActuators);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, path("bad.h5") + ": joint_names: 5 entries for 6 joints");
}

// a compliant robot's springs: /measured/deflection, one column per passive joint, with their
// names and units; a rigid robot's file has neither (and reads as 0 x 0)
TEST_F(H5RecorderTest, PassiveJointDeflectionsRoundTrip) {
  const Synthetic want;
  RunAttributes a = test_attributes();
  a.passive_joint_names = {"shoulder_spring", "elbow_spring"};
  a.passive_joint_units = {"rad", "rad"};
  std::vector<double> deflection;
  for (std::size_t i = 0; i < want.rows; ++i) {
    deflection.push_back(1e-4 * std::sin(0.01 * static_cast<double>(i)));
    deflection.push_back(-2e-5 * static_cast<double>(i));
  }
  {
    auto r = H5Recorder::create(path("flex.h5"), a, kJoints, kActuators);
    ASSERT_TRUE(r) << r.error().message;
    std::unique_ptr<bool[]> bools;
    for (std::size_t i = 0; i < want.rows; ++i) {
      Sample s = want.sample(i, bools);
      s.deflection = std::span<const double>(deflection.data() + 2 * i, 2);
      (*r)->add(s);
    }
    ASSERT_FALSE((*r)->finish());
  }
  const RunData got = read_or_fail("flex.h5");
  EXPECT_EQ(got.attributes, a);
  ASSERT_EQ(got.deflection.rows, want.rows);
  ASSERT_EQ(got.deflection.cols, 2u);
  EXPECT_EQ(got.deflection.values, deflection);  // bit for bit
  EXPECT_EQ(got.units.at("/measured/deflection"), "rad or m");
  record("rigid.h5", want);
  EXPECT_EQ(read_or_fail("rigid.h5").deflection.cols, 0u);
  // a sample without them, or names without units, is a programmer's or a caller's error
  auto r = H5Recorder::create(path("flex2.h5"), a, kJoints, kActuators);
  ASSERT_TRUE(r);
  std::unique_ptr<bool[]> bools;
  EXPECT_THROW((*r)->add(want.sample(0, bools)), std::invalid_argument);
  a.passive_joint_units.pop_back();
  auto bad = H5Recorder::create(path("bad.h5"), a, kJoints, kActuators);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, path("bad.h5") + ": passive_joint_units: 1 entries for 2 passive joints");
}

TEST_F(H5RecorderTest, RoundTripsEveryDatasetBitExact) {
  const Synthetic want;
  record("run.h5", want);
  EXPECT_EQ(entries(), std::set<std::string>{"run.h5"});
  const RunData got = read_or_fail("run.h5");

  EXPECT_EQ(got.attributes, test_attributes());
  ASSERT_EQ(got.rows(), kRows);
  EXPECT_TRUE(same_bits(got.time, want.time));
  const std::pair<const Table<double>*, const std::vector<double>*> joint_tables[] = {
      {&got.q_ref, &want.q_ref},       {&got.qd_ref, &want.qd_ref}, {&got.qdd_ref, &want.qdd_ref},
      {&got.qddd_ref, &want.qddd_ref}, {&got.q, &want.q},           {&got.qd, &want.qd}};
  for (const auto& [table, values] : joint_tables) {
    EXPECT_EQ(table->rows, kRows);
    EXPECT_EQ(table->cols, std::size_t{kJoints});
    EXPECT_TRUE(same_bits(table->values, *values));
  }
  EXPECT_EQ(got.torque.cols, std::size_t{kActuators});
  EXPECT_TRUE(same_bits(got.torque.values, want.torque));
  EXPECT_EQ(got.saturated.cols, std::size_t{kActuators});
  EXPECT_TRUE(same_bits(got.saturated.values, want.saturated));
  EXPECT_EQ(got.tool_ref.cols, 3u);
  EXPECT_TRUE(same_bits(got.tool_ref.values, want.tool_ref));
  EXPECT_TRUE(same_bits(got.tool.values, want.tool));
  EXPECT_EQ(got.tool_acc.cols, 3u);
  EXPECT_TRUE(same_bits(got.tool_acc.values, want.tool_acc));

  // q_ref[i][j] = sin(0.001 i + j), through the accessor
  EXPECT_EQ(got.q_ref(2499, 5), std::sin(0.001 * 2499 + 5));

  const std::map<std::string, std::string> units = {{"/time", "s"},
                                                    {"/reference/q", "rad or m"},
                                                    {"/reference/qd", "rad/s or m/s"},
                                                    {"/reference/qdd", "rad/s^2 or m/s^2"},
                                                    {"/reference/qddd", "rad/s^3 or m/s^3"},
                                                    {"/measured/q", "rad or m"},
                                                    {"/measured/qd", "rad/s or m/s"},
                                                    {"/torque", "N·m or N"},
                                                    {"/saturated", "1"},
                                                    {"/tool/reference", "m"},
                                                    {"/tool/measured", "m"},
                                                    {"/tool/acceleration", "m/s^2"}};
  EXPECT_EQ(got.units, units);
}

// ---------------------------------------------------------------- raw C API

// a whole dataset as T through the C API, with its dims
template <class T>
std::vector<T> c_read(hid_t file, const char* name, hid_t mem_type, std::vector<hsize_t>& dims,
                      std::vector<hsize_t>& maxdims) {
  const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
  EXPECT_GE(ds, 0) << name;
  const hid_t sp = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(sp);
  dims.assign(static_cast<std::size_t>(rank), 0);
  maxdims.assign(static_cast<std::size_t>(rank), 0);
  H5Sget_simple_extent_dims(sp, dims.data(), maxdims.data());
  std::size_t n = 1;
  for (const hsize_t d : dims) n *= d;
  std::vector<T> v(n);
  EXPECT_GE(H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << name;
  H5Sclose(sp);
  H5Dclose(ds);
  return v;
}

std::string c_string_attribute(hid_t object, const char* name) {
  const hid_t attr = H5Aopen(object, name, H5P_DEFAULT);
  EXPECT_GE(attr, 0) << name;
  const hid_t type = H5Aget_type(attr);
  EXPECT_GT(H5Tis_variable_str(type), 0) << name;
  EXPECT_EQ(H5Tget_cset(type), H5T_CSET_UTF8) << name;
  char* text = nullptr;
  EXPECT_GE(H5Aread(attr, type, &text), 0) << name;
  std::string s = text != nullptr ? text : "";
  H5free_memory(text);
  H5Tclose(type);
  H5Aclose(attr);
  return s;
}

TEST_F(H5RecorderTest, RawCApiSeesTheDocumentedLayout) {
  const Synthetic want;
  record("run.h5", want);
  const hid_t file = H5Fopen(path("run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);

  // /reference/q: N × joints float64, extendible, chunked by kH5ChunkRows rows, bit-exact
  std::vector<hsize_t> dims, maxdims;
  const auto q_ref = c_read<double>(file, "/reference/q", H5T_NATIVE_DOUBLE, dims, maxdims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{kRows, kJoints}));
  EXPECT_EQ(maxdims, (std::vector<hsize_t>{H5S_UNLIMITED, kJoints}));
  EXPECT_TRUE(same_bits(q_ref, want.q_ref));
  for (std::size_t i : {0ul, 1023ul, 1024ul, 2047ul, 2048ul, 2499ul}) {
    for (std::size_t j = 0; j < kJoints; ++j) {
      // the exact same expression as the writer: equal bits, no tolerance
      ASSERT_EQ(q_ref[i * kJoints + j], std::sin(0.001 * static_cast<double>(i) + static_cast<double>(j)));
    }
  }
  {
    const hid_t ds = H5Dopen2(file, "/reference/q", H5P_DEFAULT);
    const hid_t type = H5Dget_type(ds);
    EXPECT_GT(H5Tequal(type, H5T_IEEE_F64LE), 0);
    const hid_t dcpl = H5Dget_create_plist(ds);
    hsize_t chunk[2] = {0, 0};
    EXPECT_EQ(H5Pget_chunk(dcpl, 2, chunk), 2);
    EXPECT_EQ(chunk[0], kH5ChunkRows);
    EXPECT_EQ(chunk[1], std::size_t{kJoints});
    EXPECT_EQ(H5Pget_nfilters(dcpl), 0);  // uncompressed by default
    // the 1.10 chunk index whose memory does not grow with the rows
    H5D_chunk_index_t index = H5D_CHUNK_IDX_BTREE;
    EXPECT_GE(H5Dget_chunk_index_type(ds, &index), 0);
    EXPECT_EQ(index, H5D_CHUNK_IDX_EARRAY);
    H5Pclose(dcpl);
    H5Tclose(type);
    H5Dclose(ds);
  }

  // the other shapes
  const auto time = c_read<double>(file, "/time", H5T_NATIVE_DOUBLE, dims, maxdims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{kRows}));
  EXPECT_TRUE(same_bits(time, want.time));
  const auto torque = c_read<double>(file, "/torque", H5T_NATIVE_DOUBLE, dims, maxdims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{kRows, kActuators}));
  EXPECT_TRUE(same_bits(torque, want.torque));
  const auto tool = c_read<double>(file, "/tool/measured", H5T_NATIVE_DOUBLE, dims, maxdims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{kRows, 3}));
  EXPECT_TRUE(same_bits(tool, want.tool));
  for (const char* name : {"/reference/qd", "/reference/qdd", "/reference/qddd", "/measured/q", "/measured/qd"}) {
    (void)c_read<double>(file, name, H5T_NATIVE_DOUBLE, dims, maxdims);
    EXPECT_EQ(dims, (std::vector<hsize_t>{kRows, kJoints})) << name;
  }
  (void)c_read<double>(file, "/tool/reference", H5T_NATIVE_DOUBLE, dims, maxdims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{kRows, 3}));
  const auto saturated = c_read<std::uint8_t>(file, "/saturated", H5T_NATIVE_UINT8, dims, maxdims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{kRows, kActuators}));
  EXPECT_TRUE(same_bits(saturated, want.saturated));
  {
    const hid_t ds = H5Dopen2(file, "/saturated", H5P_DEFAULT);
    const hid_t type = H5Dget_type(ds);
    EXPECT_GT(H5Tequal(type, H5T_STD_U8LE), 0);
    EXPECT_EQ(c_string_attribute(ds, "units"), "1");
    H5Tclose(type);
    H5Dclose(ds);
  }

  // root attributes: UTF-8 strings and a float64 time step
  const RunAttributes a = test_attributes();
  EXPECT_EQ(c_string_attribute(file, "scenario"), a.scenario);
  EXPECT_EQ(c_string_attribute(file, "profile"), "scurve");
  EXPECT_EQ(c_string_attribute(file, "controller"), "computed_torque");
  EXPECT_EQ(c_string_attribute(file, "gains"), a.gains);
  EXPECT_EQ(c_string_attribute(file, "mujoco_version"), "2.2.2");
  EXPECT_EQ(c_string_attribute(file, "trajsim_version"), "0.1.0");
  {
    const hid_t attr = H5Aopen(file, "timestep", H5P_DEFAULT);
    const hid_t type = H5Aget_type(attr);
    EXPECT_GT(H5Tequal(type, H5T_IEEE_F64LE), 0);
    double dt = 0;
    EXPECT_GE(H5Aread(attr, H5T_NATIVE_DOUBLE, &dt), 0);
    EXPECT_EQ(dt, 0.0005);
    H5Tclose(type);
    H5Aclose(attr);
  }
  {
    const hid_t ds = H5Dopen2(file, "/torque", H5P_DEFAULT);
    EXPECT_EQ(c_string_attribute(ds, "units"), "N·m or N");
    H5Dclose(ds);
  }
  H5Fclose(file);
}

// ---------------------------------------------------------------- edge cases

TEST_F(H5RecorderTest, ExactChunkMultiplesAndEmptyRunsRoundTrip) {
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, kH5ChunkRows, 2 * kH5ChunkRows, kH5ChunkRows + 1}) {
    const Synthetic want(n, 2, 2);
    const std::string name = "run_" + std::to_string(n) + ".h5";
    record(name, want);
    const RunData got = read_or_fail(name);
    EXPECT_EQ(got.rows(), n);
    EXPECT_EQ(got.q_ref.cols, 2u) << n;
    EXPECT_EQ(got.tool.cols, 3u) << n;
    EXPECT_TRUE(same_bits(got.time, want.time)) << n;
    EXPECT_TRUE(same_bits(got.qd.values, want.qd)) << n;
    EXPECT_TRUE(same_bits(got.saturated.values, want.saturated)) << n;
  }
}

TEST_F(H5RecorderTest, CompressedRunRoundTripsBitExact) {
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) GTEST_SKIP() << "this HDF5 has no deflate";
  const Synthetic want;
  H5RecorderOptions options;
  options.deflate_level = 1;
  record("run.h5", want, test_attributes(), options);

  // shuffle, then deflate at level 1, on every dataset
  const hid_t file = H5Fopen(path("run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  for (const char* name : {"/time", "/reference/q", "/torque", "/saturated", "/tool/measured"}) {
    const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
    const hid_t dcpl = H5Dget_create_plist(ds);
    ASSERT_EQ(H5Pget_nfilters(dcpl), 2) << name;
    unsigned flags = 0, values[4] = {0, 0, 0, 0};
    size_t nvalues = 4;
    EXPECT_EQ(H5Pget_filter2(dcpl, 0, &flags, &nvalues, values, 0, nullptr, nullptr), H5Z_FILTER_SHUFFLE) << name;
    nvalues = 4;
    EXPECT_EQ(H5Pget_filter2(dcpl, 1, &flags, &nvalues, values, 0, nullptr, nullptr), H5Z_FILTER_DEFLATE) << name;
    EXPECT_EQ(nvalues, 1u) << name;
    EXPECT_EQ(values[0], 1u) << name;  // the level
    H5Pclose(dcpl);
    H5Dclose(ds);
  }
  H5Fclose(file);

  const RunData got = read_or_fail("run.h5");
  EXPECT_TRUE(same_bits(got.time, want.time));
  EXPECT_TRUE(same_bits(got.q_ref.values, want.q_ref));
  EXPECT_TRUE(same_bits(got.qddd_ref.values, want.qddd_ref));
  EXPECT_TRUE(same_bits(got.torque.values, want.torque));
  EXPECT_TRUE(same_bits(got.saturated.values, want.saturated));
  EXPECT_TRUE(same_bits(got.tool.values, want.tool));
}

TEST_F(H5RecorderTest, LargeScenarioTextRoundTrips) {
  // well past the 64 KiB limit on attributes stored in an object header
  RunAttributes a = test_attributes();
  for (int k = 0; a.scenario.size() < 300000; ++k) a.scenario += "# line " + std::to_string(k) + " of padding\n";
  record("run.h5", Synthetic(10), a);
  EXPECT_EQ(read_or_fail("run.h5").attributes.scenario, a.scenario);
}

// ---------------------------------------------------------------- atomic file handling

TEST_F(H5RecorderTest, DestroyedWithoutFinishLeavesNothing) {
  {
    auto r = H5Recorder::create(path("run.h5"), test_attributes(), kJoints, kActuators);
    ASSERT_TRUE(r.ok()) << r.error().message;
    Synthetic(kRows).feed(**r);  // two chunks written to the temporary file
    EXPECT_FALSE(fs::exists(path("run.h5")));
    EXPECT_EQ(entries().size(), 1u);  // the temporary file
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(H5RecorderTest, AnOlderRunIsReplacedOnlyWhenTheNewOneIsComplete) {
  const Synthetic first(100), second(kRows);
  record("run.h5", first);
  const std::string old_bytes = read_bytes(path("run.h5"));

  // abandoned: the old file stays intact
  {
    auto r = H5Recorder::create(path("run.h5"), test_attributes(), kJoints, kActuators);
    ASSERT_TRUE(r.ok()) << r.error().message;
    second.feed(**r);
    EXPECT_EQ(read_bytes(path("run.h5")), old_bytes);
  }
  EXPECT_EQ(read_bytes(path("run.h5")), old_bytes);

  // completed: intact until finish(), replaced by it
  auto r = H5Recorder::create(path("run.h5"), test_attributes(), kJoints, kActuators);
  ASSERT_TRUE(r.ok()) << r.error().message;
  auto rec = std::move(r).value();
  second.feed(*rec);
  EXPECT_EQ(read_bytes(path("run.h5")), old_bytes);
  EXPECT_EQ(read_or_fail("run.h5").rows(), 100u);
  ASSERT_EQ(rec->finish(), std::nullopt);
  EXPECT_EQ(read_or_fail("run.h5").rows(), kRows);
  EXPECT_EQ(entries(), std::set<std::string>{"run.h5"});
}

TEST_F(H5RecorderTest, UncreatableFileIsAnErrorNamingThePath) {
  // missing directory
  const std::string missing = path("no/such/dir/run.h5");
  auto r = H5Recorder::create(missing, test_attributes(), kJoints, kActuators);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, missing + ": cannot create (No such file or directory)");

  // a regular file where the directory should be
  std::ofstream(path("file")) << "x";
  const std::string under_file = path("file/run.h5");
  r = H5Recorder::create(under_file, test_attributes(), kJoints, kActuators);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, under_file + ": cannot create (Not a directory)");
  EXPECT_EQ(entries(), std::set<std::string>{"file"});
}

TEST_F(H5RecorderTest, ReadOnlyDirectoryIsAnErrorNamingThePath) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only directories";
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  auto r = H5Recorder::create(path("run.h5"), test_attributes(), kJoints, kActuators);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, path("run.h5") + ": cannot create (Permission denied)");
}

TEST_F(H5RecorderTest, FailedRenameRemovesTheTempFile) {
  // a non-empty directory under the final name cannot be replaced by a file
  fs::create_directories(path("run.h5/keep"));
  auto r = H5Recorder::create(path("run.h5"), test_attributes(), kJoints, kActuators);
  ASSERT_TRUE(r.ok()) << r.error().message;
  auto rec = std::move(r).value();
  Synthetic(10).feed(*rec);
  const auto e = rec->finish();
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message.find(path("run.h5") + ": cannot rename into place"), std::string::npos) << e->message;
  EXPECT_EQ(entries(), std::set<std::string>{"run.h5"});
  EXPECT_TRUE(fs::is_directory(path("run.h5/keep")));
}

// limits the size of files this process writes, so that a write fails with
// EFBIG part-way (SIGXFSZ ignored); restores both on destruction
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    getrlimit(RLIMIT_FSIZE, &old_);
    rlimit lim = old_;
    lim.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &lim);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit old_{};
  void (*old_handler_)(int) = SIG_DFL;
};

// the child's exit status when one of its checks failed
constexpr int kChildCheckFailed = 3;

// a write error part-way: finish() reports it naming the path, nothing is left
// behind, and the process goes on recording. In a child process, because the
// file size limit is process-wide and HDF5 1.10 leaks the file that failed to
// close; the child also exits normally, through HDF5's atexit hooks, which
// crashed before the workaround in h5_recorder.cpp (any exit code but
// kChildCheckFailed passes, so that a leak checker's code does too).
TEST_F(H5RecorderTest, WriteFailureIsReportedByFinishAndLeavesNothing) {
  auto child = [this] {
    int failures = 0;
    auto check = [&](bool ok, const std::string& what) {
      if (!ok) {
        std::fprintf(stderr, "check failed: %s\n", what.c_str());
        ++failures;
      }
    };
    auto r = H5Recorder::create(path("run.h5"), test_attributes(), kJoints, kActuators);
    check(r.ok(), "create");
    if (r.ok()) {
      auto rec = std::move(r).value();
      std::optional<Error> e;
      {
        // 2500 rows are ~1.1 MB: the second or third chunk cannot be written
        FileSizeLimit limit(256 * 1024);
        Synthetic().feed(*rec);
        e = rec->finish();
      }
      check(e.has_value(), "finish() reports the error");
      if (e) {
        check(e->message.rfind(path("run.h5") + ": cannot write (File too large)", 0) == 0, e->message);
      }
      check(entries().empty(), "nothing left in the directory");
    }
    const Synthetic next(kRows);
    auto again = H5Recorder::create(path("next.h5"), test_attributes(), kJoints, kActuators);
    check(again.ok(), "create after the failure");
    if (again.ok()) {
      next.feed(**again);
      check(!(*again)->finish().has_value(), "finish after the failure");
      auto d = read_run_h5(path("next.h5"));
      check(d.ok() && d->q_ref.values.size() == next.q_ref.size() &&
                std::memcmp(d->q_ref.values.data(), next.q_ref.data(), next.q_ref.size() * sizeof(double)) == 0,
            "the next run reads back");
    }
    std::exit(failures == 0 ? 0 : kChildCheckFailed);
  };
  EXPECT_EXIT(
      child(), [](int status) { return WIFEXITED(status) && WEXITSTATUS(status) != kChildCheckFailed; }, "");
  EXPECT_EQ(entries(), std::set<std::string>{"next.h5"});
}

// ---------------------------------------------------------------- determinism

TEST_F(H5RecorderTest, SameSamplesGiveSameDatasetsAndSameBytes) {
  const Synthetic data;
  H5RecorderOptions compressed;
  compressed.deflate_level = 1;
  record("a.h5", data);
  record("a_deflate.h5", data, test_attributes(), compressed);
  // HDF5 timestamps have a resolution of one second: make sure they would differ
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  record("b.h5", data);
  record("b_deflate.h5", data, test_attributes(), compressed);
  const RunData a = read_or_fail("a.h5"), b = read_or_fail("b.h5");
  EXPECT_EQ(a.attributes, b.attributes);
  EXPECT_TRUE(same_bits(a.time, b.time));
  EXPECT_TRUE(same_bits(a.qddd_ref.values, b.qddd_ref.values));
  EXPECT_TRUE(same_bits(a.torque.values, b.torque.values));
  EXPECT_TRUE(same_bits(a.saturated.values, b.saturated.values));
  EXPECT_TRUE(same_bits(a.tool.values, b.tool.values));
  // object timestamps are off, so the files themselves are identical
  const std::string bytes_a = read_bytes(path("a.h5")), bytes_b = read_bytes(path("b.h5"));
  EXPECT_FALSE(bytes_a.empty());
  EXPECT_TRUE(bytes_a == bytes_b) << "run.h5 bytes differ between identical runs";
  EXPECT_TRUE(read_bytes(path("a_deflate.h5")) == read_bytes(path("b_deflate.h5")))
      << "compressed run.h5 bytes differ between identical runs";
}

// ---------------------------------------------------------------- memory

TEST_F(H5RecorderTest, BufferCapacityIsFixedAtCreate) {
  auto r = H5Recorder::create(path("run.h5"), test_attributes(), kJoints, kActuators);
  ASSERT_TRUE(r.ok()) << r.error().message;
  auto rec = std::move(r).value();
  // one chunk of rows: time, 6 joint series, torque and the three tool series in
  // float64, saturated in uint8
  const std::size_t row_bytes = 8 * (1 + 6 * kJoints + kActuators + 3 * 3) + kActuators;
  const std::size_t capacity = rec->buffer_capacity_bytes();
  EXPECT_EQ(capacity, kH5ChunkRows * row_bytes);
  const Synthetic data(10 * kH5ChunkRows + 7, kJoints, kActuators);
  std::unique_ptr<bool[]> bools;
  for (std::size_t i = 0; i < data.rows; ++i) {
    rec->add(data.sample(i, bools));
    ASSERT_EQ(rec->buffer_capacity_bytes(), capacity) << "after row " << i;
  }
  ASSERT_EQ(rec->finish(), std::nullopt);
  EXPECT_EQ(read_or_fail("run.h5").rows(), data.rows);
}

// ---------------------------------------------------------------- misuse and bad files

TEST_F(H5RecorderTest, BadArgumentsAndMisuse) {
  auto bad = H5Recorder::create(path("run.h5"), test_attributes(), 0, 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, path("run.h5") + ": joints = 0: must be at least 1");
  bad = H5Recorder::create(path("run.h5"), test_attributes(), 1, -2);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, path("run.h5") + ": actuators = -2: must be at least 1");
  H5RecorderOptions options;
  options.deflate_level = 10;
  bad = H5Recorder::create(path("run.h5"), test_attributes(), 1, 1, options);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, path("run.h5") + ": deflate_level = 10: must be 0 (off) to 9");
  EXPECT_TRUE(entries().empty());

  // a sample with the wrong number of joints is a bug in the caller
  auto r = H5Recorder::create(path("run.h5"), test_attributes(), kJoints, kActuators);
  ASSERT_TRUE(r.ok()) << r.error().message;
  auto rec = std::move(r).value();
  const Synthetic other(3, kJoints + 1, kActuators);
  std::unique_ptr<bool[]> bools;
  EXPECT_THROW(rec->add(other.sample(0, bools)), std::invalid_argument);
  ASSERT_EQ(rec->finish(), std::nullopt);
  EXPECT_THROW(rec->add(Synthetic(1).sample(0, bools)), std::logic_error);
  EXPECT_THROW((void)rec->finish(), std::logic_error);
}

TEST_F(H5RecorderTest, ReaderErrorsNameThePath) {
  const std::string missing = path("missing.h5");
  auto d = read_run_h5(missing);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().message, missing + ": cannot open (No such file or directory)");

  const std::string text = path("not.h5");
  std::ofstream(text) << "not an HDF5 file\n";
  d = read_run_h5(text);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().message.rfind(text + ": cannot open as HDF5 (", 0), 0u) << d.error().message;

  // an HDF5 file with the attributes but no datasets
  const std::string partial = path("partial.h5");
  {
    const hid_t f = H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    H5Fclose(f);
  }
  d = read_run_h5(partial);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().message, partial + ": missing attribute 'scenario'");
}

}  // namespace
}  // namespace trajsim::sim
