// The `pagc-synth` command line ($PAGC_BINARY_DIR/bin/pagc-synth, built before this test): sample
// directories named by seed with the nine files, bytes identical to the library's
// write_synth_sample for the same seed and options (--style realistic and --camera phone by
// default; --style plain the pagc-synth/1 rooms, --camera none the renderer's own encoding), exit
// code 2 with a message on bad command
// lines, 3 with one line naming the sample when the output cannot be written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "synth/sample_files.h"
#include "synth/synth_sample.h"
#include "child_process.h"
#include "read_file.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using namespace pagc;
using test::read_file;
using test::shell_quote;

namespace {

std::string binary() {
  const char* b = std::getenv("PAGC_BINARY_DIR");
  return std::string(b ? b : "build") + "/bin/pagc-synth";
}

test::RunResult run(const std::string& args) { return test::run_command(shell_quote(binary()) + " " + args); }

const char* const kFiles[] = {"rgb.png",    "depth.png",  "depth.npy",   "background.png", "irregular.png",
                              "labels.png", "layout.txt", "layout.json", "meta.json"};

}  // namespace

class SynthCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(binary())) << binary() << " is missing: build the pagc_synth target first";
  }
};

TEST_F(SynthCli, WritesSamplesNamedBySeedWithTheLibrarysBytes) {
  test::TempDir tmp("pagc_synth_cli_");
  // Every style × camera: the CLI's files are the library's bytes.
  synth::RenderOptions o;
  o.height = 32;
  o.width = 64;
  o.rgb_samples = 2;  // the CLI's default
  for (const char* style : {"", "plain"})
    for (const char* mode : {"", "none"}) {
      const std::string tag = std::string(*style ? style : "realistic") + "_" + (*mode ? mode : "phone");
      SCOPED_TRACE(tag);
      const std::string out = tmp.path().string() + "/out_" + tag;
      std::string args = " --seed 41 --count 2 --height 32 --quiet";
      if (*style) args += std::string(" --style ") + style;
      if (*mode) args += std::string(" --camera ") + mode;
      const test::RunResult r = run("--out " + shell_quote(out) + args);
      ASSERT_EQ(r.exit_code, 0) << r.error;
      EXPECT_NE(r.output.find("2 samples at 64x32"), std::string::npos) << r.output;
      EXPECT_TRUE(r.error.empty()) << r.error;
      synth::RoomGeneratorOptions g;  // the library's default style is plain; the CLI's realistic
      g.style = *style ? synth::SynthStyle::Plain : synth::SynthStyle::Realistic;
      synth::CameraOptions camera;  // the library's default camera is none; the CLI's phone
      ASSERT_TRUE(synth::parse_camera_mode(*mode ? mode : "phone", &camera.mode));
      for (uint64_t seed : {41ULL, 42ULL}) {
        const std::string dir = out + "/000000" + std::to_string(seed);
        const std::string ref = tmp.path().string() + "/ref_" + tag + std::to_string(seed);
        synth::write_synth_sample(ref, synth::make_synth_sample(seed, o, g, camera));
        for (const char* f : kFiles) {
          ASSERT_TRUE(fs::exists(dir + "/" + f)) << dir << "/" << f;
          EXPECT_EQ(read_file(dir + "/" + f), read_file(ref + "/" + f)) << f;
        }
      }
      EXPECT_FALSE(fs::exists(out + "/00000043"));
      EXPECT_NE(read_file(out + "/00000041/meta.json").find(*style ? "pagc-synth/1" : "pagc-synth/2"),
                std::string::npos);
    }
  const std::string t = tmp.path().string();
  EXPECT_NE(read_file(t + "/out_realistic_phone/00000041/rgb.png"), read_file(t + "/out_realistic_none/00000041/rgb.png"));
  EXPECT_NE(read_file(t + "/out_realistic_none/00000041/rgb.png"), read_file(t + "/out_plain_none/00000041/rgb.png"));
  EXPECT_EQ(run("--out " + shell_quote(t + "/bad") + " --style fancy").exit_code, 2);
}

TEST_F(SynthCli, BadCommandLinesAndUnwritableOutput) {
  test::TempDir tmp("pagc_synth_cli_");
  EXPECT_EQ(run("--seed 1").exit_code, 2);  // --out is required
  EXPECT_EQ(run("--out " + shell_quote(tmp.path().string()) + " --height 3").exit_code, 2);
  EXPECT_EQ(run("--out " + shell_quote(tmp.path().string()) + " --rgb-samples 9").exit_code, 2);
  EXPECT_EQ(run("--out " + shell_quote(tmp.path().string()) + " --count 0").exit_code, 2);
  EXPECT_EQ(run("--out " + shell_quote(tmp.path().string()) + " --bogus").exit_code, 2);
  EXPECT_EQ(run("--out " + shell_quote(tmp.path().string()) + " --camera dslr").exit_code, 2);
  // The output "directory" is a regular file: the sample directory cannot be created.
  std::ofstream(tmp.path().string() + "/file") << "x";
  const test::RunResult r = run("--out " + shell_quote(tmp.path().string() + "/file") + " --height 16 --quiet");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.error.find("pagc-synth: sample"), std::string::npos) << r.error;
  EXPECT_EQ(std::count(r.error.begin(), r.error.end(), '\n'), 1) << r.error;
}
