// The `pagc-synth` command line ($PAGC_BINARY_DIR/bin/pagc-synth, built before this test): sample
// directories named by seed with the nine files, bytes identical to the library's
// write_synth_sample for the same seed and options, exit code 2 with a message on bad command
// lines, 3 with one line naming the sample when the output cannot be written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pipeline/synth/sample_files.h"
#include "pipeline/synth/synth_sample.h"

namespace fs = std::filesystem;
using namespace pagc;

namespace {

std::string binary() {
  const char* b = std::getenv("PAGC_BINARY_DIR");
  return std::string(b ? b : "build") + "/bin/pagc-synth";
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class TempDir {
 public:
  TempDir() {
    std::string t = (fs::temp_directory_path() / "pagc_synth_cli_XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
    path_ = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

struct CliRun {
  int rc = -1;
  std::string out, err;
};

CliRun run(const TempDir& tmp, const std::string& args) {
  const std::string out = tmp.str() + "/stdout.txt", err = tmp.str() + "/stderr.txt";
  const int status = std::system((quote(binary()) + " " + args + " > " + quote(out) + " 2> " + quote(err)).c_str());
  CliRun r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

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
  TempDir tmp;
  const std::string out = tmp.str() + "/out";
  const CliRun r = run(tmp, "--out " + quote(out) + " --seed 41 --count 2 --height 32 --quiet");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("2 samples at 64x32"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  synth::RenderOptions o;
  o.height = 32;
  o.width = 64;
  o.rgb_samples = 2;  // the CLI's default
  for (uint64_t seed : {41ULL, 42ULL}) {
    const std::string dir = out + "/000000" + std::to_string(seed);
    const std::string ref = tmp.str() + "/ref" + std::to_string(seed);
    synth::write_synth_sample(ref, synth::make_synth_sample(seed, o));
    for (const char* f : kFiles) {
      ASSERT_TRUE(fs::exists(dir + "/" + f)) << dir << "/" << f;
      EXPECT_EQ(read_text(dir + "/" + f), read_text(ref + "/" + f)) << f;
    }
  }
  EXPECT_FALSE(fs::exists(out + "/00000043"));
}

TEST_F(SynthCli, BadCommandLinesAndUnwritableOutput) {
  TempDir tmp;
  EXPECT_EQ(run(tmp, "--seed 1").rc, 2);  // --out is required
  EXPECT_EQ(run(tmp, "--out " + quote(tmp.str()) + " --height 3").rc, 2);
  EXPECT_EQ(run(tmp, "--out " + quote(tmp.str()) + " --rgb-samples 9").rc, 2);
  EXPECT_EQ(run(tmp, "--out " + quote(tmp.str()) + " --count 0").rc, 2);
  EXPECT_EQ(run(tmp, "--out " + quote(tmp.str()) + " --bogus").rc, 2);
  // The output "directory" is a regular file: the sample directory cannot be created.
  std::ofstream(tmp.str() + "/file") << "x";
  const CliRun r = run(tmp, "--out " + quote(tmp.str() + "/file") + " --height 16 --quiet");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("pagc-synth: sample"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}
