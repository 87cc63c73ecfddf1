#pragma once
// TempDirTest — a GoogleTest fixture that gives every test a fresh, empty
// directory `dir_`, removed after the test:
// <tmp>/hopper-<suite>-<test>-<pid> (the pid keeps test processes run in
// parallel by ctest apart).
//
//   class RunFileTest : public hopperflow::test::TempDirTest {};
//   TEST_F(RunFileTest, WritesARun) { write_run(dir_ / "a.h5"); }
//
// A fixture that needs more in its SetUp calls TempDirTest::SetUp() first.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace hopperflow::test {

class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           fmt::format("hopper-{}-{}-{}", info->test_suite_name(), info->name(), getpid());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;
};

}  // namespace hopperflow::test
