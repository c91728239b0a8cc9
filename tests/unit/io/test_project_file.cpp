// Project files (io/project_file.h): a round trip keeps every double bit for bit, the writer
// is atomic and refuses what the reader would refuse, and damaged files are refused with a
// message naming the file and the line or field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "io/parse_error.h"
#include "io/project_file.h"
#include "test_support.h"

using namespace motionlab;
using motionlab::test_support::TempDir;

namespace {

Project sampleProject() {
  Project project;
  project.modelPath = "/data/models/cmu35 vgpds.model";
  project.latentDim = 3;
  // Filled in place: assigning a fixed-size temporary trips GCC 12's -Warray-bounds inside
  // Eigen's AVX-512 loads (a false positive).
  project.probe.resize(3);
  project.probe << 0.1, -2.0 / 3.0, std::nextafter(1.0, 2.0);
  ProjectPath path;
  path.name = "walk loop";
  path.interpolation = "catmull-rom";
  path.frameRate = 30;
  path.controlPoints.push_back({0.0, Eigen::RowVector3d(1e-300, 0.3, -7.25)});
  path.controlPoints.push_back(
      {0.1 + 0.2, Eigen::RowVector3d(std::acos(-1.0), -std::exp(1.0), 1.0 / 3.0)});
  path.controlPoints.push_back({2.5, Eigen::RowVector3d(-0.0, 123456789.123456789, 5e-324)});
  project.paths.push_back(path);
  ProjectPin pin;
  pin.bone = "lfoot";
  pin.target = Eigen::Vector3d(1.0 / 7.0, -3.5, 12.0);
  project.pins.push_back(pin);
  project.view.dimX = 2;
  project.view.dimY = 0;
  project.view.physicsCleanup = true;
  project.view.gridSize = 120;
  return project;
}

bool sameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::memcmp(a.data() + i, b.data() + i, sizeof(double)) != 0) return false;
  return true;
}

// The message of the ParseError that reading `text` throws ("" when nothing is thrown).
std::string errorOf(const TempDir& dir, const std::string& text) {
  const std::string file = dir.write("damaged.mlproject", text);
  try {
    readProjectFile(file);
  } catch (const ParseError& error) {
    EXPECT_EQ(error.file(), file);
    return error.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace

TEST(ProjectFile, RoundTripKeepsEveryDoubleBitForBit) {
  const TempDir dir;
  const Project project = sampleProject();
  const std::string file = dir.file("walk.mlproject");
  writeProjectFile(file, project);
  EXPECT_TRUE(looksLikeProjectFile(file));
  const Project back = readProjectFile(file);
  EXPECT_EQ(back.modelPath, project.modelPath);
  EXPECT_EQ(back.latentDim, 3);
  EXPECT_TRUE(sameBits(back.probe, project.probe));
  ASSERT_EQ(back.paths.size(), 1u);
  EXPECT_EQ(back.paths[0].name, "walk loop");
  EXPECT_EQ(back.paths[0].interpolation, "catmull-rom");
  EXPECT_EQ(back.paths[0].frameRate, 30.0);
  ASSERT_EQ(back.paths[0].controlPoints.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(std::memcmp(&back.paths[0].controlPoints[i].time,
                          &project.paths[0].controlPoints[i].time, sizeof(double)),
              0);
    EXPECT_TRUE(
        sameBits(back.paths[0].controlPoints[i].latent, project.paths[0].controlPoints[i].latent))
        << i;
  }
  ASSERT_EQ(back.pins.size(), 1u);
  EXPECT_EQ(back.pins[0].bone, "lfoot");
  EXPECT_TRUE(sameBits(back.pins[0].target, project.pins[0].target));
  EXPECT_EQ(back.view.dimX, 2);
  EXPECT_EQ(back.view.dimY, 0);
  EXPECT_TRUE(back.view.physicsCleanup);
  EXPECT_EQ(back.view.gridSize, 120);
  // Saving what was read writes the same text again.
  EXPECT_EQ(projectToText(back), projectToText(project));
  EXPECT_EQ(dir.names(), std::vector<std::string>{"walk.mlproject"});  // no temporary left
}

TEST(ProjectFile, WriterRefusesWhatTheReaderWouldAndKeepsTheOldFile) {
  const TempDir dir;
  const std::string file = dir.file("keep.mlproject");
  writeProjectFile(file, sampleProject());
  std::ifstream before(file);
  const std::string original((std::istreambuf_iterator<char>(before)),
                             std::istreambuf_iterator<char>());
  Project bad = sampleProject();
  bad.paths[0].controlPoints[1].time = 5.0;  // after the third's 2.5
  EXPECT_THROW(writeProjectFile(file, bad), std::invalid_argument);
  bad = sampleProject();
  bad.probe(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(writeProjectFile(file, bad), std::invalid_argument);
  bad = sampleProject();
  bad.paths[0].controlPoints[0].latent.resize(2);
  bad.paths[0].controlPoints[0].latent << 1, 2;
  EXPECT_THROW(writeProjectFile(file, bad), std::invalid_argument);
  bad = sampleProject();
  bad.view.dimY = 2;  // the same as dimX
  EXPECT_THROW(writeProjectFile(file, bad), std::invalid_argument);
  std::ifstream after(file);
  const std::string now((std::istreambuf_iterator<char>(after)), std::istreambuf_iterator<char>());
  EXPECT_EQ(now, original);
  EXPECT_EQ(dir.names(), std::vector<std::string>{"keep.mlproject"});
}

TEST(ProjectFile, DamagedFilesNameTheLineOrTheField) {
  const TempDir dir;
  const std::string good = projectToText(sampleProject());
  ASSERT_EQ(errorOf(dir, good), "");
  // Syntax: nlohmann names the line.
  const std::string truncated = good.substr(0, good.size() / 2);
  EXPECT_NE(errorOf(dir, truncated).find("not valid JSON"), std::string::npos);
  EXPECT_NE(errorOf(dir, truncated).find("line "), std::string::npos) << errorOf(dir, truncated);
  EXPECT_NE(errorOf(dir, "").find("empty"), std::string::npos);
  EXPECT_NE(errorOf(dir, "[1, 2]").find("top level"), std::string::npos);
  // Semantics: the field.
  const struct {
    std::string from, to, expected;
  } cases[] = {
      {"\"motionlab-project\"", "\"motionlab-gp-model\"", "\"format\" must be"},
      {"\"version\": 1", "\"version\": 2", "version 2 is not supported"},
      {"\"latentDim\": 3", "\"latentDim\": 1000000000", "latentDim 1000000000 must lie in"},
      {"\"latentDim\": 3", "\"latentDim\": 4", "probe has 3 numbers, 4 expected"},
      {"\"time\": 2.5", "\"time\": 0.2", "paths[0].controlPoints[2].time 0.2 is not after"},
      {"\"time\": 2.5", "\"time\": \"late\"", "paths[0].controlPoints[2].time must be a number"},
      {"\"interpolation\": \"catmull-rom\"", "\"interpolation\": \"bezier\"",
       "paths[0].interpolation \"bezier\" is not one of"},
      {"\"frameRate\": 30.0", "\"frameRate\": -30.0", "paths[0].frameRate"},
      {"\"bone\": \"lfoot\"", "\"bone\": \"\"", "pins[0].bone must name a bone"},
      {"\"dimX\": 2", "\"dimX\": 7", "view.dimX 7 must lie in [0, 2]"},
      {"\"dimX\": 2", "\"dimX\": 0", "view.dimX and view.dimY are both 0"},
      {"\"physicsCleanup\": true", "\"physicsCleanup\": 1", "view.physicsCleanup must be true"},
      {"\"gridSize\": 120", "\"gridSize\": 100000", "view.gridSize 100000 must lie in"},
      {"\"pins\": [", "\"colour\": 1, \"pins\": [", "unknown key \"colour\""},
  };
  for (const auto& c : cases) {
    const std::string message = errorOf(dir, replaced(good, c.from, c.to));
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "replacing " << c.from << " by " << c.to << ": " << message;
    EXPECT_NE(message.find("damaged.mlproject"), std::string::npos) << message;
  }
  // A latent coordinate that is not a number, deep in a path.
  const std::string deep = replaced(good, "-7.25", "null");
  EXPECT_NE(errorOf(dir, deep).find("paths[0].controlPoints[0].latent[2] is not a number"),
            std::string::npos)
      << errorOf(dir, deep);
  EXPECT_THROW(readProjectFile(dir.file("missing.mlproject")), ParseError);
}
