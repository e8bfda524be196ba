// The command line never wastes a render: every output path and image format is checked before the scene is
// loaded (an unloadable scene then proves nothing was loaded), option errors name the one option and echo its value,
// options that do nothing warn, and mesh errors name the scene file and JSON path. Each case: the command, its exit
// code, the message, and no output (or temporary) file left behind.
#include "cli_support.h"

namespace phongcl::cli_test {
namespace {

using CliChecks = CliTest;

// A scene that cannot be read: a failure that names the output instead shows the output was checked first.
const char* broken_scene = "{ this is not JSON";

TEST_F(CliChecks, OutputInAMissingFolderFailsBeforeTheSceneIsRead) {
  const auto f = write("broken.json", broken_scene);
  const std::string out = path("nodir/x.png");
  const CliRun r = run("render " + f.string() + " -o " + out);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "-o " + out + ": the folder ")) << r.output;
  EXPECT_TRUE(contains(r.output, "does not exist")) << r.output;
  EXPECT_FALSE(contains(r.output, "JSON")) << r.output;
  EXPECT_FALSE(contains(r.output, ".tmp-")) << "names the temporary: " << r.output;
  expect_only({"broken.json"});
}

TEST_F(CliChecks, UnknownImageExtensionFailsBeforeTheSceneIsRead) {
  const auto f = write("broken.json", broken_scene);
  for (const std::string name : {"x.xyz", "noextension"}) {
    const CliRun r = run("render " + f.string() + " -o " + path(name));
    EXPECT_EQ(r.code, 3) << r.output;
    EXPECT_TRUE(contains(r.output, "cannot write image '" + path(name) + "'")) << r.output;
    EXPECT_FALSE(contains(r.output, ".tmp-")) << r.output;
    EXPECT_FALSE(contains(r.output, "JSON")) << r.output;
  }
  expect_only({"broken.json"});
}

TEST_F(CliChecks, OutputThatIsAFolderFails) {
  const auto f = write("broken.json", broken_scene);
  fs::create_directories(dir_ / "sub.png");
  const CliRun r = run("render " + f.string() + " -o " + path("sub.png"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "is a folder")) << r.output;
  expect_only({"broken.json", "sub.png"});
}

TEST_F(CliChecks, StatsInAMissingFolderWritesNoImageEither) {
  const auto f = write("ok.json", scene());
  const std::string stats = path("nodir/s.json");
  const CliRun r = run("render " + f.string() + " -o " + path("out.png") + " --stats " + stats);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "--stats " + stats)) << r.output;
  EXPECT_FALSE(contains(r.output, "wrote")) << "rendered before failing: " << r.output;
  expect_only({"ok.json"});
}

TEST_F(CliChecks, SameFileForTwoOutputsIsAUsageError) {
  const auto f = write("ok.json", scene());
  const CliRun r = run("render " + f.string() + " -o " + path("out.png") + " --stats " + path("out.png"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "the same file as -o")) << r.output;
  expect_only({"ok.json"});
}

TEST_F(CliChecks, UnwritableFolderFails) {
  if (geteuid() == 0) GTEST_SKIP() << "root may write into any folder";
  const auto f = write("broken.json", broken_scene);
  fs::create_directories(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const CliRun r = run("render " + f.string() + " -o " + path("ro/x.png"));
  fs::permissions(dir_ / "ro", fs::perms::owner_all);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "is not writable")) << r.output;
}

TEST_F(CliChecks, OtherCommandsCheckTheirOutputsFirst) {
  const auto f = write("broken.json", broken_scene);
  const std::string bad = path("nodir/t.csv");
  for (const std::string& args : {"bench " + f.string() + " --csv " + bad, "sweep " + f.string() + " --json " + bad,
                                  "normals --surface torus --resolution 8 --repeat 1 --csv " + bad}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 3) << args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, bad + ": the folder ")) << args << "\n" << r.output;
  }
  const CliRun n =
      run("normals --surface torus --resolution 8 --repeat 1 --render " + f.string() + " -o " + path("sheet.xyz"));
  EXPECT_EQ(n.code, 3) << n.output;
  EXPECT_TRUE(contains(n.output, "sheet.xyz")) << n.output;
  expect_only({"broken.json"});
}

TEST_F(CliChecks, OptionErrorsNameTheOptionAndEchoTheValue) {
  const auto f = write("ok.json", scene());
  struct Case {
    std::string args, message;
  };
  for (const Case& c :
       {Case{"--width -5", "--width -5: expected 1 ... 16384"}, Case{"--height 0", "--height 0: expected 1 ... 16384"},
        Case{"--width 20000", "--width 20000: expected 1 ... 16384"},
        Case{"--samples 0", "--samples 0: expected 1 ... 16777216"},
        Case{"--sampling sideways", "--sampling sideways: expected grid, stratified"},
        Case{"--local-size 128x128", "--local-size 128x128: too large: 16384 work-items"},
        Case{"--local-size 8by8", "--local-size 8by8: expected WxH"},
        Case{"--local-size 0x8", "--local-size 0x8: each side must be at least 1"},
        Case{"--scale 0", "--scale 0: expected a fraction 0 < F <= 1"},
        Case{"--scale 2", "--scale 2: expected a fraction"},
        Case{"--crop 1,2,3", "--crop 1,2,3: expected four numbers"},
        Case{"--crop 0,0,17,12", "--crop 0,0,17,12: the window leaves the 16x12 image"},
        Case{"--crop 0,0,0,4", "--crop 0,0,0,4: W and H must be at least 1"}}) {
    const CliRun r = run("render " + f.string() + " -o " + path("out.png") + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, c.message)) << c.args << "\n" << r.output;
    if (c.args.rfind("--width", 0) == 0) {
      EXPECT_FALSE(contains(r.output, "--height")) << r.output;
    }
  }
  // The limit of --local-size is the device's own.
  const CliRun l = run("render " + f.string() + " -o " + path("out.png") + " --local-size 128x128");
  EXPECT_TRUE(contains(l.output, "the device's limit is ")) << l.output;
  expect_only({"ok.json"});
}

TEST_F(CliChecks, SceneThatIsAFolderSaysSo) {
  const CliRun r = run("render " + dir_.string() + " -o " + path("out.png"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "is a directory, not a scene file")) << r.output;
  EXPECT_FALSE(contains(r.output, "invalid JSON")) << r.output;
  const CliRun m = run("render " + path("missing.json") + " -o " + path("out.png"));
  EXPECT_EQ(m.code, 3) << m.output;
  EXPECT_TRUE(contains(m.output, "missing.json: cannot open the scene file: no such file")) << m.output;
  expect_only({});
}

TEST_F(CliChecks, ReferenceOfAnotherSizeFailsBeforeTheRender) {
  const auto f = write("ok.json", scene());
  ASSERT_EQ(run("render " + f.string() + " -o " + path("ref.png") + " --width 8 --height 8 -q").code, 0);
  const CliRun r = run("render " + f.string() + " -o " + path("out.png") + " --reference " + path("ref.png"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, "--reference " + path("ref.png") + ": 8x8, but the render is 16x12")) << r.output;
  expect_only({"ok.json", "ref.png"});
}

TEST_F(CliChecks, SamplesWithoutSampledLightsWarns) {
  const auto f = write("ok.json", scene());
  for (const std::string opt : {"--samples 64", "--sampling sobol"}) {
    const CliRun r = run("render " + f.string() + " -o " + path("out.png") + " -q " + opt);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "warning: " + opt.substr(0, opt.find(' ')) + " does nothing: ")) << r.output;
    EXPECT_TRUE(contains(r.output, "has no area or volume light")) << r.output;
    EXPECT_TRUE(fs::exists(dir_ / "out.png"));
  }
  // With an area light, no warning.
  const auto g = write("area.json", scene(sphere(), area_light()));
  const CliRun a = run("render " + g.string() + " -o " + path("out.png") + " -q --samples 4");
  EXPECT_EQ(a.code, 0) << a.output;
  EXPECT_FALSE(contains(a.output, "warning")) << a.output;
}

TEST_F(CliChecks, SweepOfASceneWithoutSampledLightsIsRefused) {
  const auto f = write("ok.json", scene());
  const CliRun r = run("sweep " + f.string() + " --samples 4,16 --repeat 1 --csv " + path("s.csv"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "has no area or volume light")) << r.output;
  expect_only({"ok.json"});
}

TEST_F(CliChecks, NormalsWarnsAboutOptionsTheMeshMakesUseless) {
  write("tri.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n3 0 1 2\n3 1 3 2\n");
  const CliRun r = run("normals " + path("tri.off") + " --surface sphere --resolution 10 --repeat 1");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: --surface does nothing with a mesh file")) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: --resolution does nothing with a mesh file")) << r.output;
  const auto f = write("ok.json", scene());
  const CliRun s = run("normals " + path("tri.off") + " --repeat 1 --weights area,angle --render " + f.string() +
                       " -o " + path("sheet.png"));
  EXPECT_EQ(s.code, 0) << s.output;
  EXPECT_TRUE(contains(s.output, "is compared in the table above but is not in the renders")) << s.output;
  EXPECT_TRUE(fs::exists(dir_ / "sheet.png"));
  const CliRun o = run("normals --surface torus --resolution 8 --repeat 1 -o " + path("sheet2.png"));
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_TRUE(contains(o.output, "warning: --output does nothing without --render SCENE")) << o.output;
  EXPECT_FALSE(fs::exists(dir_ / "sheet2.png"));
}

TEST_F(CliChecks, ObjMaterialStatementsWarnWithFileLineAndJsonPath) {
  write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  const auto f = write("ok.json", scene(R"({"mesh": "m.obj", "material": "m"})"));
  const CliRun r = run("render " + f.string() + " -o " + path("out.png") + " -q");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: " + f.string() + ": /objects/0/mesh: ")) << r.output;
  EXPECT_TRUE(contains(r.output, "m.obj: line 1: 'mtllib' ignored")) << r.output;
  EXPECT_EQ(r.output.find("warning"), r.output.rfind("warning")) << "one warning per file: " << r.output;
}

TEST_F(CliChecks, MeshErrorsNameTheSceneFileAndJsonPath) {
  write("broken.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 x\n3 0 1 2\n");
  const auto f = write("obj.json", scene(R"({"mesh": "broken.off", "material": "m"})"));
  const CliRun r = run("render " + f.string() + " -o " + path("out.png"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(contains(r.output, f.string() + ": /objects/0/mesh: ")) << r.output;
  EXPECT_TRUE(contains(r.output, "broken.off: line 5")) << r.output;
  // An emitter mesh: the light's JSON path and its file key.
  const auto g = write("light.json",
                       scene(sphere(), R"({"type": "area", "shape": "mesh", "file": "broken.off", "radiance": [1, 1, 1],
                                          "samples": 8})"));
  const CliRun l = run("render " + g.string() + " -o " + path("out.png"));
  EXPECT_EQ(l.code, 3) << l.output;
  EXPECT_TRUE(contains(l.output, g.string() + ": /lights/0/file: ")) << l.output;
  EXPECT_TRUE(contains(l.output, "broken.off: line 5")) << l.output;
  const auto h = write(
      "missing.json", scene(sphere(), R"({"type": "area", "shape": "mesh", "file": "nowhere.stl", "radiance": [1, 1, 1],
                                          "samples": 8})"));
  const CliRun m = run("render " + h.string() + " -o " + path("out.png"));
  EXPECT_EQ(m.code, 3) << m.output;
  EXPECT_TRUE(contains(m.output, h.string() + ": /lights/0/file: ")) << m.output;
  EXPECT_TRUE(contains(m.output, "nowhere.stl")) << m.output;
  expect_only({"broken.off", "obj.json", "light.json", "missing.json"});
}

}  // namespace
}  // namespace phongcl::cli_test
