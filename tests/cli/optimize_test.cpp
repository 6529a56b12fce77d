// `--optimize TOL`: a smaller GLB whose joints posec diff finds within TOL of the source at every
// source frame (three.js's playback of it is checked by oracle.gltf_optimize), the same bytes for
// any -j, and its errors.
#include <cmath>

#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

TEST_F(Cli, OptimizeKeepsEveryJointWithinTheTolerance) {
  // samples/arm waving slowly for 10 s at 30 fps: smooth, so that most frames can go.
  std::string wave = "shoulder.rz,elbow.angle\n";
  for (int f = 0; f < 300; ++f) {
    wave += std::to_string(60.0 * std::sin(f / 30.0)) + "," + std::to_string(70.0 + 50.0 * std::sin(f / 20.0)) + "\n";
  }
  write_file(dir_ / "wave.pose.csv", wave);
  const std::string skeleton = sample("arm/arm.skeleton.json");
  const std::string walk = "wave.pose.csv";
  ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "full.glb"}).status, 0);
  ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "ref.csv", "--csv", "positions"}).status, 0);
  for (const char* tol : {"0.1mm", "1mm", "1cm"}) {
    const Result r = posec({"compile", skeleton, walk, "-o", "opt.glb", "--optimize", tol});
    ASSERT_EQ(r.status, 0) << tol << ": " << r.err;
    EXPECT_LE(fs::file_size(dir_ / "opt.glb"), fs::file_size(dir_ / "full.glb")) << tol;
    const std::string metres = tol == std::string("0.1mm") ? "0.0001" : tol == std::string("1mm") ? "0.001" : "0.01";
    const Result d = posec({"diff", "ref.csv", "opt.glb", "--units-a", "m", "--pos-tol", metres});
    EXPECT_EQ(d.status, 0) << tol << ": " << d.out << d.err;
    EXPECT_EQ(d.err.find("warning"), std::string::npos) << d.err;  // read back on its frames' grid
  }
  // 16-bit rotations: smaller again, still within the tolerance.
  ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "q.glb", "--optimize", "1mm", "--quantize-rotations", "16"}).status, 0);
  ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "f.glb", "--optimize", "1mm"}).status, 0);
  EXPECT_LT(fs::file_size(dir_ / "q.glb"), fs::file_size(dir_ / "f.glb"));
  EXPECT_EQ(posec({"diff", "ref.csv", "q.glb", "--units-a", "m", "--pos-tol", "0.001"}).status, 0);
  // meshopt compression with its QUATERNION filter (16 and 12 bits): smaller, within the
  // tolerance as posec reads it back.
  for (const char* bits : {"16", "12"}) {
    ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "m.glb", "--optimize", "1mm", "--quantize-rotations", bits, "--compress", "meshopt"}).status, 0);
    EXPECT_LT(fs::file_size(dir_ / "m.glb"), fs::file_size(dir_ / "q.glb")) << bits;
    EXPECT_NE(slurp(dir_ / "m.glb").find("\"filter\":\"QUATERNION\""), std::string::npos) << bits;
    EXPECT_EQ(posec({"diff", "ref.csv", "m.glb", "--units-a", "m", "--pos-tol", "0.001"}).status, 0) << bits;
  }
  // Without --optimize, compression is lossless: the same values read back.
  ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "fm.glb", "--compress", "meshopt"}).status, 0);
  ASSERT_EQ(posec({"convert", "full.glb", "-o", "full.csv", "--csv", "positions"}).status, 0);
  ASSERT_EQ(posec({"convert", "fm.glb", "-o", "fm.csv", "--csv", "positions"}).status, 0);
  EXPECT_EQ(slurp(dir_ / "full.csv"), slurp(dir_ / "fm.csv"));
  // 8-bit rotations cannot hold a tenth of a millimetre on a shell of 0.2 m: the tracks they cannot
  // hold are stored as shorts or floats instead, and the file is within the tolerance.
  ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "c8.glb", "--optimize", "2cm", "--quantize-rotations", "8"}).status, 0);
  EXPECT_NE(slurp(dir_ / "c8.glb").find("\"componentType\":5120"), std::string::npos);  // bytes, where they hold
  const Result coarse = posec({"compile", skeleton, walk, "-o", "c.glb", "--optimize", "0.1mm", "--quantize-rotations", "8"});
  ASSERT_EQ(coarse.status, 0) << coarse.err;
  EXPECT_EQ(slurp(dir_ / "c.glb").find("\"componentType\":5120"), std::string::npos);
  const Result fine = posec({"diff", "ref.csv", "c.glb", "--units-a", "m", "--pos-tol", "0.0001"});
  EXPECT_EQ(fine.status, 0) << fine.out << fine.err;
  // CUBICSPLINE keys: on this smooth wave, fewer bytes at the same bound.
  for (const char* tol : {"0.1mm", "1mm"}) {
    ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "l.glb", "--optimize", tol}).status, 0);
    ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "c.glb", "--optimize", tol, "--cubic"}).status, 0);
    EXPECT_LT(fs::file_size(dir_ / "c.glb"), fs::file_size(dir_ / "l.glb")) << tol;
    EXPECT_NE(slurp(dir_ / "c.glb").find("\"interpolation\":\"CUBICSPLINE\""), std::string::npos) << tol;
    const std::string metres = tol == std::string("0.1mm") ? "0.0001" : "0.001";
    const Result d = posec({"diff", "ref.csv", "c.glb", "--units-a", "m", "--pos-tol", metres});
    EXPECT_EQ(d.status, 0) << tol << ": " << d.out << d.err;
  }
  ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "a.glb", "--optimize", "1cm"}).status, 0);
  EXPECT_LT(fs::file_size(dir_ / "a.glb"), fs::file_size(dir_ / "full.glb") / 2);
  // Long enough (5000 frames) for the verification to run in blocks on several threads: the same
  // bytes for any -j.
  std::string long_wave = "shoulder.rz,elbow.angle\n";
  for (int f = 0; f < 5000; ++f) {
    long_wave += std::to_string(60.0 * std::sin(f / 30.0)) + "," + std::to_string(70.0 + 50.0 * std::sin(f / 7.0)) + "\n";
  }
  write_file(dir_ / "long.pose.csv", long_wave);
  ASSERT_EQ(posec({"compile", skeleton, "long.pose.csv", "-o", "j1.glb", "--optimize", "0.1mm", "-j", "1"}).status, 0);
  ASSERT_EQ(posec({"compile", skeleton, "long.pose.csv", "-o", "j3.glb", "--optimize", "0.1mm", "-j", "3"}).status, 0);
  EXPECT_EQ(slurp(dir_ / "j1.glb"), slurp(dir_ / "j3.glb"));
}

TEST_F(Cli, OptimizeFiltersTranslationsWithinTheTolerance) {
  // The humanoid's root walks: with meshopt, its translation goes through the EXPONENTIAL filter.
  const std::string skeleton = sample("humanoid/humanoid.skeleton.json");
  const std::string walk = sample("humanoid/walk.pose.csv");
  ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "ref.csv", "--csv", "positions", "--length-unit", "m"}).status, 0);
  ASSERT_EQ(posec({"compile", skeleton, walk, "-o", "m.glb", "--optimize", "0.5mm", "--compress", "meshopt"}).status, 0);
  const std::string glb = slurp(dir_ / "m.glb");
  EXPECT_NE(glb.find("\"filter\":\"EXPONENTIAL\""), std::string::npos);
  EXPECT_EQ(glb.find("\"filter\":\"QUATERNION\""), std::string::npos);  // rotations stay floats
  const Result d = posec({"diff", "ref.csv", "m.glb", "--units-a", "m", "--pos-tol", "0.0005"});
  EXPECT_EQ(d.status, 0) << d.out << d.err;
  // A reduced animation's accessors share views: one for the inputs, one an output format.
  const std::size_t views = glb.find("\"bufferViews\"");
  ASSERT_NE(views, std::string::npos);
  std::size_t count = 0;
  for (std::size_t at = glb.find("\"EXT_meshopt_compression\":{\"buffer\"", views); at != std::string::npos;
       at = glb.find("\"EXT_meshopt_compression\":{\"buffer\"", at + 1)) {
    ++count;
  }
  EXPECT_LE(count, 8U);  // skin, mesh (4) and animation (inputs, rotations, translations)
}

TEST_F(Cli, OptimizeErrors) {
  const std::string skeleton = sample("humanoid/humanoid.skeleton.json");
  const std::string walk = sample("humanoid/walk.pose.csv");
  expect_errors({"compile", skeleton, walk}, {
      {{"-o", "x.glb", "--optimize", "0"}, "--optimize \"0\": expected a length above 0"},
      {{"-o", "x.glb", "--optimize", "-1mm"}, "--optimize \"-1mm\": expected a length above 0"},
      {{"-o", "x.glb", "--optimize", "nan"}, "--optimize \"nan\": expected a length above 0"},
      {{"-o", "x.glb", "--optimize", "1 furlong"}, "--optimize \"1 furlong\": expected a length above 0"},
      {{"-o", "x.glb", "--optimize", "1mm", "--shell", "0"}, "--shell \"0\": expected a length above 0"},
      {{"-o", "x.glb", "--shell", "1cm"}, "--shell sizes --optimize's measure: give --optimize TOL too"},
      {{"-o", "x.bvh", "--optimize", "1mm"}, "--optimize applies to glTF output (.glb, .gltf) only, not bvh output"},
      {{"-o", "x.csv", "--optimize", "1mm"}, "--optimize applies to glTF output (.glb, .gltf) only"},
      {{"-o", "x.glb", "--quantize-rotations", "16"}, "--quantize-rotations spends --optimize's tolerance: give --optimize TOL too"},
      {{"-o", "x.glb", "--optimize", "1mm", "--quantize-rotations", "12"},
       "--quantize-rotations 12: glTF stores rotations as 16-bit shorts or 8-bit bytes; 4 to 16 bits need --compress meshopt"},
      {{"-o", "x.glb", "--optimize", "1mm", "--quantize-rotations", "3", "--compress", "meshopt"},
       "--quantize-rotations: Value 3 not in range 4 to 16"},
      {{"-o", "x.glb", "--optimize", "1mm", "--quantize-rotations", "17", "--compress", "meshopt"},
       "--quantize-rotations: Value 17 not in range 4 to 16"},
      {{"-o", "x.glb", "--cubic"}, "--cubic fits --optimize's keys: give --optimize TOL too"},
      {{"-o", "x.bvh", "--optimize", "1mm", "--cubic"}, "applies to glTF output (.glb, .gltf) only, not bvh output"},
      {{"-o", "x.bvh", "--compress", "meshopt"}, "--compress applies to glTF output (.glb, .gltf) only, not bvh output"},
      {{"-o", "x.glb", "--compress", "zip"}, "--compress: zip not in {meshopt}"},
  }, {"x.glb", "x.bvh", "x.csv"});
}

}  // namespace
