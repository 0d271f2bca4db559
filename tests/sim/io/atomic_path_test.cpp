// AtomicPath and write_file_atomic: the final name appears only complete, an
// older file stays intact until the rename, and nothing temporary is left behind.
#include "trajsim/io/atomic_path.hpp"

#include <gtest/gtest.h>
#include <cerrno>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

// a fresh empty directory per test, removed afterwards
class AtomicPathTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("trajsim_atomic_path_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // the names in the directory
  std::set<std::string> entries() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }

  fs::path dir_;
};

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(AtomicPathTest, TempNameIsBesideTheFinalNameAndUnique) {
  const std::string final_path = path("run.h5");
  AtomicPath a(final_path), b(final_path);
  EXPECT_EQ(a.final_path(), final_path);
  EXPECT_EQ(a.temp_path().rfind(final_path + ".tmp-", 0), 0u) << a.temp_path();
  EXPECT_NE(a.temp_path(), b.temp_path());
  EXPECT_FALSE(a.committed());
  // the constructor creates nothing
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicPathTest, TempNamesEndInSixteenRandomHexDigits) {
  // <final>.tmp-<pid>-<n>-<16 hex>: the random part differs between any two names (64 bits:
  // 1000 names, no repeat of it)
  const std::string final_path = path("summary.json");
  std::set<std::string> randoms;
  for (int i = 0; i < 1000; ++i) {
    AtomicPath a(final_path);
    const std::string& t = a.temp_path();
    const std::string tail = t.substr(t.rfind('-') + 1);
    ASSERT_EQ(tail.size(), 16u) << t;
    EXPECT_EQ(tail.find_first_not_of("0123456789abcdef"), std::string::npos) << t;
    randoms.insert(tail);
  }
  EXPECT_EQ(randoms.size(), 1000u);
}

TEST_F(AtomicPathTest, CreateExclusiveNeverOpensWhatIsAlreadyThere) {
  // a planted link (to a file of the victim's) and a planted file are refused with EEXIST, and
  // the link's target is not touched; a free name is created empty
  const std::string victim = path("victim.txt"), link = path("summary.json.tmp-1-0"), file = path("planted");
  write_text(victim, "precious");
  fs::create_symlink(victim, link);
  write_text(file, "x");
  for (const std::string& p : {link, file}) {
    errno = 0;
    EXPECT_EQ(create_exclusive(p), -1) << p;
    EXPECT_EQ(errno, EEXIST) << p;
  }
  EXPECT_EQ(read_text(victim), "precious");
  fs::create_symlink(path("nowhere"), path("dangling"));  // a dangling link too
  EXPECT_EQ(create_exclusive(path("dangling")), -1);
  EXPECT_FALSE(fs::exists(path("nowhere")));
  const int fd = create_exclusive(path("fresh"));
  ASSERT_GE(fd, 0);
  ::close(fd);
  EXPECT_EQ(fs::file_size(path("fresh")), 0u);
}

TEST_F(AtomicPathTest, CommitRenamesOntoTheFinalName) {
  const std::string final_path = path("summary.json");
  AtomicPath a(final_path);
  write_text(a.temp_path(), "{}\n");
  EXPECT_FALSE(fs::exists(final_path));
  ASSERT_EQ(a.commit(), std::nullopt);
  EXPECT_TRUE(a.committed());
  EXPECT_EQ(read_text(final_path), "{}\n");
  EXPECT_EQ(entries(), std::set<std::string>{"summary.json"});
}

TEST_F(AtomicPathTest, DestructorRemovesAnUncommittedTemp) {
  {
    AtomicPath a(path("run.h5"));
    write_text(a.temp_path(), "half");
    EXPECT_EQ(entries().size(), 1u);
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicPathTest, DestructorWithoutATempFileIsHarmless) {
  { AtomicPath a(path("never_written")); }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicPathTest, AnOlderFileStaysIntactUntilCommit) {
  const std::string final_path = path("run.h5");
  write_text(final_path, "old");
  {
    AtomicPath a(final_path);
    write_text(a.temp_path(), "new");
    EXPECT_EQ(read_text(final_path), "old");
    // abandoned: the old file survives
  }
  EXPECT_EQ(read_text(final_path), "old");
  AtomicPath b(final_path);
  write_text(b.temp_path(), "new");
  EXPECT_EQ(read_text(final_path), "old");
  ASSERT_EQ(b.commit(), std::nullopt);
  EXPECT_EQ(read_text(final_path), "new");
  EXPECT_EQ(entries(), std::set<std::string>{"run.h5"});
}

TEST_F(AtomicPathTest, CommitWithoutATempFileFailsNamingThePath) {
  const std::string final_path = path("run.h5");
  AtomicPath a(final_path);
  const auto e = a.commit();
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message.find(final_path), std::string::npos) << e->message;
  EXPECT_NE(e->message.find("No such file"), std::string::npos) << e->message;
  EXPECT_FALSE(a.committed());
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicPathTest, FailedRenameRemovesTheTempAndKeepsTheTarget) {
  // a non-empty directory under the final name: rename(2) refuses
  const std::string final_path = path("out");
  fs::create_directories(final_path + "/keep");
  AtomicPath a(final_path);
  write_text(a.temp_path(), "data");
  const auto e = a.commit();
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message.find(final_path + ": cannot rename into place"), std::string::npos) << e->message;
  EXPECT_EQ(entries(), std::set<std::string>{"out"});
  EXPECT_TRUE(fs::is_directory(final_path + "/keep"));
}

TEST_F(AtomicPathTest, CommittingTwiceIsAProgrammerError) {
  AtomicPath a(path("x"));
  write_text(a.temp_path(), "x");
  ASSERT_EQ(a.commit(), std::nullopt);
  EXPECT_THROW((void)a.commit(), std::logic_error);
}

TEST_F(AtomicPathTest, MovingHandsOverTheTemp) {
  const std::string final_path = path("run.h5");
  AtomicPath a(final_path);
  const std::string temp = a.temp_path();
  write_text(temp, "data");
  {
    AtomicPath b(std::move(a));
    EXPECT_EQ(b.temp_path(), temp);
    { AtomicPath gone(std::move(b)); }  // the last owner removes it
    EXPECT_FALSE(fs::exists(temp));
  }
  EXPECT_TRUE(entries().empty());

  // move assignment drops the target's own temp first
  AtomicPath c(path("c")), d(path("d"));
  write_text(c.temp_path(), "c");
  write_text(d.temp_path(), "d");
  c = std::move(d);
  EXPECT_EQ(entries().size(), 1u);
  ASSERT_EQ(c.commit(), std::nullopt);
  EXPECT_EQ(read_text(path("d")), "d");
  EXPECT_EQ(entries(), std::set<std::string>{"d"});
}

TEST_F(AtomicPathTest, WriteFileAtomicWritesExactBytes) {
  const std::string p = path("blob.bin");
  const std::string content("a\0b\nc\xff", 6);
  ASSERT_EQ(write_file_atomic(p, content), std::nullopt);
  EXPECT_EQ(read_text(p), content);
  ASSERT_EQ(write_file_atomic(p, ""), std::nullopt);  // replaces, even with nothing
  EXPECT_EQ(read_text(p), "");
  EXPECT_EQ(entries(), std::set<std::string>{"blob.bin"});
}

TEST_F(AtomicPathTest, WriteFileAtomicIntoAMissingDirectoryNamesThePath) {
  const std::string p = path("missing/summary.json");
  const auto e = write_file_atomic(p, "{}");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message, p + ": cannot create (No such file or directory)");
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicPathTest, CommitWithRecordReplacesThePairDataFirstRecordLast) {
  write_text(path("run.h5"), "old data");
  write_text(path("summary.json"), "old record");
  AtomicPath data(path("run.h5")), record(path("summary.json"));
  ASSERT_EQ(write_temporary(data, "new data"), std::nullopt);
  ASSERT_EQ(write_temporary(record, "new record"), std::nullopt);
  // until the commit, the old pair stands whole
  EXPECT_EQ(read_text(path("run.h5")), "old data");
  EXPECT_EQ(read_text(path("summary.json")), "old record");
  ASSERT_EQ(commit_with_record(data, record), std::nullopt);
  EXPECT_EQ(read_text(path("run.h5")), "new data");
  EXPECT_EQ(read_text(path("summary.json")), "new record");
  EXPECT_EQ(entries(), (std::set<std::string>{"run.h5", "summary.json"}));
}

TEST_F(AtomicPathTest, AFailedDataRenameNeverLeavesTheOldRecordBesideIt) {
  // the data's final name is a directory: its rename fails after the old record was cleared,
  // so no record describes data it was not written with; no temporary is left
  fs::create_directories(path("run.h5"));
  write_text(path("summary.json"), "old record");
  AtomicPath data(path("run.h5")), record(path("summary.json"));
  ASSERT_EQ(write_temporary(data, "new data"), std::nullopt);
  ASSERT_EQ(write_temporary(record, "new record"), std::nullopt);
  const auto e = commit_with_record(data, record);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message.rfind(path("run.h5") + ": cannot rename into place", 0), 0u) << e->message;
  EXPECT_EQ(entries(), std::set<std::string>{"run.h5"});
}

}  // namespace
}  // namespace trajsim::sim
