// read_input_file: a regular file is read whole; a FIFO, a device, a directory or an oversized
// file is refused at once with the path and what it is (none of them blocks or grows memory).
#include "trajsim/io/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

std::string temp(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_input_" + name);
  fs::remove_all(p);
  return p.string();
}

TEST(InputFileTest, ARegularFileIsReadWhole) {
  const std::string p = temp("ok.yaml");
  std::string body(200000, 'x');
  body += "\nend\n";
  std::ofstream(p) << body;
  auto text = read_input_file(p, kMaxScenarioBytes, "scenario file");
  ASSERT_TRUE(text) << text.error().message;
  EXPECT_EQ(*text, body);
}

TEST(InputFileTest, WhatIsNotARegularFileIsRefusedAtOnce) {
  EXPECT_EQ(read_input_file("/nonexistent/x.yaml", 100, "scenario file").error().message,
            "/nonexistent/x.yaml: no such file (the scenario file)");
  const std::string dir = temp("dir");
  fs::create_directories(dir);
  EXPECT_EQ(read_input_file(dir, 100, "scenario file").error().message, dir + ": is a directory, not a scenario file");
  // a FIFO with no writer: opening it for reading would block; it is refused instead
  const std::string fifo = temp("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(read_input_file(fifo, 100, "sweep file").error().message, fifo + ": is a FIFO, not a sweep file");
  // /dev/zero never ends
  EXPECT_EQ(read_input_file("/dev/zero", kMaxScenarioBytes, "scenario file").error().message,
            "/dev/zero: is a character device, not a scenario file");
}

TEST(InputFileTest, AnOversizedFileIsRefusedBeforeItIsRead) {
  // a sparse 5 MiB file: its size is known from stat, nothing is read
  const std::string p = temp("big.yaml");
  std::ofstream(p).close();
  fs::resize_file(p, 5u << 20);
  EXPECT_EQ(read_input_file(p, kMaxScenarioBytes, "scenario file").error().message,
            p + ": 5242880 bytes, more than a scenario file can be (4 MiB)");
}

}  // namespace
}  // namespace trajsim::sim
