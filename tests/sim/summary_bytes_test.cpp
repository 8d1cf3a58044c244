// Issue 22's promise for the scenarios that came before it: "every existing
// scenario (no altitude fields) gives a byte-identical summary file". The
// golden test (golden_test.cpp) compares values within tolerances; here the
// file wellclear-sim writes, as tests/sim/update_golden.sh writes it, must be
// the committed golden byte for byte. A change of one bit in a clearance, a
// new key or a changed number format fails.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The scenarios shipped before issue 22, which set no altitude field.
class ByteIdenticalSummary : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wellclear_summary_bytes_" + std::to_string(::getpid()) + "_" + GetParam());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(ByteIdenticalSummary, IsTheCommittedGoldenByteForByte) {
  const std::string name = GetParam();
  const fs::path source(WELLCLEAR_SOURCE_DIR);
  const fs::path scenario = source / "deploy/scenarios" / (name + ".textproto");
  const fs::path golden = source / "tests/sim/golden" / (name + ".json");
  ASSERT_TRUE(fs::exists(golden)) << golden;

  // Given a scenario without altitude fields (vehicles' altitude_m and half
  // heights, obstacles' altitude_m, half_height_m, vertical_speed_mps).
  const std::string text = Slurp(scenario);
  ASSERT_FALSE(text.empty()) << scenario;
  for (const char* field : {"altitude_m", "half_height_m", "vertical_speed_mps"}) {
    EXPECT_EQ(text.find(field), std::string::npos) << name << " sets " << field;
  }

  // When wellclear-sim writes its summary.
  const fs::path out = dir_ / (name + ".json");
  const std::string command = std::string(WELLCLEAR_SIM_EXE) + " run '" + scenario.string() +
                              "' --summary-json '" + out.string() + "' >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;

  // Then it is the golden, byte for byte (no altitude_m key either).
  const std::string written = Slurp(out);
  const std::string expected = Slurp(golden);
  EXPECT_EQ(written.find("altitude_m"), std::string::npos);
  if (written != expected) {
    std::size_t at = 0;
    while (at < written.size() && at < expected.size() && written[at] == expected[at]) ++at;
    const auto around = [at](const std::string& s) {
      const std::size_t from = at < 60 ? 0 : at - 60;
      return s.substr(from, 120);
    };
    ADD_FAILURE() << name << ": " << written.size() << " bytes written, " << expected.size()
                  << " in the golden; first difference at byte " << at << "\nwritten: ..."
                  << around(written) << "...\ngolden:  ..." << around(expected) << "...";
  }
}

INSTANTIATE_TEST_SUITE_P(ScenariosBeforeIssue22, ByteIdenticalSummary,
                         ::testing::Values("paper_head_on", "paper_head_on_offset",
                                           "paper_converging", "paper_v_formation_raw",
                                           "paper_v_formation_combined", "paper_super_conflict"));

}  // namespace
