// The command line as a user meets it: subcommands, exit codes, one-line errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "Subprocess.h"

using namespace primservo::testing;

TEST(Cli, HelpListsTheSubcommands) {
  const auto r = runPrimservo("--help");
  EXPECT_EQ(r.status, 0);
  for (const char *sub : {"simulate", "run", "linkage"}) EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
}

TEST(Cli, UnknownSubcommandOrMissingArgumentIsBadInput) {
  EXPECT_EQ(runPrimservo("fly").status, 2);
  EXPECT_EQ(runPrimservo("simulate").status, 2);
  EXPECT_EQ(runPrimservo("").status, 2);
}

TEST(Cli, LinkageOfThePaperTasks) {
  struct Expected {
    const char *task;
    unsigned rank;
    const char *linkage;
    size_t free;
  };
  for (const Expected &e : {Expected{"cylinder", 4, "cylindrical", 2}, Expected{"sphere", 3, "ball-and-socket", 3},
                            Expected{"square", 6, "rigid", 0}}) {
    const auto r = runPrimservo("linkage " + shippedTask(e.task) + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["rank"].get<unsigned>(), e.rank) << e.task;
    EXPECT_EQ(j["linkage"].get<std::string>(), e.linkage) << e.task;
    EXPECT_EQ(j["kernel"].size(), e.free) << e.task;
    EXPECT_EQ(j["free_motions"].size(), e.free) << e.task;
    for (const auto &column : j["kernel"]) {
      double norm2 = 0;
      for (double x : column) norm2 += x * x;
      EXPECT_NEAR(norm2, 1.0, 1e-9);
    }
  }
}

TEST(Cli, LinkageTableNamesTheFreeMotions) {
  const auto r = runPrimservo("linkage " + shippedTask("cylinder"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("cylindrical (the paper's prismatic/revolute; 2 free motions)"), std::string::npos);
  EXPECT_NE(r.out.find("translation along y"), std::string::npos);
  EXPECT_NE(r.out.find("rotation about y through (0.000, 0.000, 1.000) m"), std::string::npos) << r.out;
}

TEST(Cli, BadTaskFilesGiveOneLineAndExitTwo) {
  const std::string camera = "camera: {px: 800, py: 800, u0: 320, v0: 240}\n";
  const std::string pose = "pose: {desired: [0, 0, 1, 0, 0, 0], initial: [0, 0, 1.1, 0, 0, 0]}\n";
  struct Case {
    const char *name;
    std::string yaml;
    const char *key;
  };
  const Case cases[] = {
      {"missing", camera + pose, "scene"},
      {"negative", camera + "scene:\n  - {type: sphere, center: [0, 0, 0], radius: -1}\n" + pose, "scene[0].radius"},
      {"inside", camera + "scene:\n  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 3}\n" + pose,
       "pose.desired"},
      {"unknown", camera + "scene:\n  - {type: cone}\n" + pose, "scene[0].type"},
      {"type", camera + "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.02}\n" + pose +
                   "control: {lambda: fast}\n", "control.lambda"},
  };
  for (const auto &c : cases) {
    const std::string path = writeTask(std::string("bad_") + c.name, c.yaml);
    for (const std::string &command : {"linkage " + path, "simulate " + path + " --out " + ::testing::TempDir() + "o"}) {
      const auto r = runPrimservo(command);
      EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
      EXPECT_EQ(lineCount(r.err), 1u) << c.name << ": " << r.err;
      EXPECT_NE(r.err.find(c.key), std::string::npos) << c.name << ": " << r.err;
    }
  }
}

TEST(Cli, MissingTaskFileIsBadInput) {
  const auto r = runPrimservo("linkage /nonexistent/task.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent/task.yaml"), std::string::npos) << r.err;
}

TEST(Cli, SecondaryTaskOnAConstrainedAxisIsBadInput) {
  // The square is rigid: no motion is left for a secondary task.
  const std::string path = writeTask(
      "constrained", "camera: {px: 800, py: 800, u0: 320, v0: 240}\n"
                     "scene:\n  - {type: square, center: [0, 0, 0], normal: [0, 0, 1], side: 0.2}\n"
                     "pose: {desired: [0, 0, 0.8, 0, 0, 20], initial: [0, 0, 0.9, 0, 0, 20]}\n"
                     "secondary:\n  - {axis: vx, velocity: 0.05, from: 0, to: 10}\n");
  const auto r = runPrimservo("simulate " + path + " --out " + ::testing::TempDir() + "constrained");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("secondary[0].axis"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rigid"), std::string::npos) << r.err;
}

TEST(Cli, DegenerateTasksAreBadInputNotCrashes) {
  // Each of these once escaped as exit 1 (or worse, was accepted).
  const std::string camera = "camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}\n";
  const std::string sphere = "scene:\n  - {type: sphere, center: [0, 0, 0], radius: 0.02}\n";
  struct Case {
    const char *name;
    std::string yaml;
    const char *key;
  };
  const Case cases[] = {
      {"scalar_camera", "camera: 5\n" + sphere + "pose: {desired: [0, 0, 1, 0, 0, 0]}\n", "camera"},
      {"point_behind", camera + "scene:\n  - {type: point, position: [0, 0, 0]}\n  - {type: point, position: [0.1, 0, 0]}\n"
                                "pose: {desired: [0, 0, -1, 0, 0, 0]}\n", "pose.desired"},
      {"on_the_line", camera + "scene:\n  - {type: line, point: [0, 0, 0], direction: [1, 0, 0]}\n"
                               "pose: {desired: [0, 0, 0, 0, 0, 0]}\n", "pose.desired"},
      {"nan_pose", camera + sphere + "pose: {desired: [0, 0, .nan, 0, 0, 0]}\n", "pose.desired"},
      {"cylinder_behind", camera + "scene:\n  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04}\n"
                                   "pose: {desired: [0, 0, -1, 0, 0, 0], initial: [0, 0, -1, 0, 0, 0]}\n", "pose.desired"},
      {"square_behind", camera + "scene:\n  - {type: square, center: [0, 0, 0], normal: [0, 0, 1], side: 0.2}\n"
                                 "pose: {desired: [0, 0, -0.8, 0, 0, 0]}\n", "pose.desired"},
      {"render_scene_inside", camera + sphere + "pose: {desired: [0, 0, 0.5, 0, 0, 0], initial: [0, 0, 0.6, 0, 0, 0]}\n"
                                       "render: {scene: [{radius: 1}]}\n", "pose.desired"},
      {"fraction_step", camera + sphere + "pose: {desired: [0, 0, 0.5, 0, 0, 0]}\ntracker: {sample_step: 0.5}\n",
       "tracker.sample_step"},
      {"huge_width", "camera: {px: 800, py: 800, u0: 320, v0: 240, width: 5000000000, height: 480}\n" + sphere +
                         "pose: {desired: [0, 0, 0.5, 0, 0, 0]}\n", "camera.width"},
  };
  for (const auto &c : cases) {
    const auto r = runPrimservo("linkage " + writeTask(std::string("degenerate_") + c.name, c.yaml) + " --json");
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_EQ(lineCount(r.err), 1u) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name << " wrote to stdout: " << r.out;
  }
}

TEST(Cli, NumericOptionsSayWhatTheyExpect) {
  for (const std::string option : {"--iterations 0", "--iterations abc", "--save-frames -1"}) {
    const auto r = runPrimservo("simulate " + shippedTask("sphere") + " --out " + ::testing::TempDir() + "opt " + option);
    EXPECT_EQ(r.status, 2) << option;
    EXPECT_NE(r.err.find("expected a whole number"), std::string::npos) << option << ": " << r.err;
    EXPECT_LT(r.err.size(), 400u) << option << ": " << r.err;
  }
}
