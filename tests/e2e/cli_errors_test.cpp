// The command line on good and bad input: documented exit codes, a one-line error naming the
// file, and no output file left behind.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "ishape/synth/curves2d.h"
#include "test_paths.h"

namespace ishape {

namespace {
struct Result {
  int code;
  std::string err;
};

// `limits`: shell commands run first (e.g. "ulimit -f 600").
Result run(const std::string& args, const std::string& limits = "") {
  const std::string cmd = (limits.empty() ? "" : limits + "; ") + test::ishape_binary() + " " + args + " 2>&1 >/dev/null";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string dir() {
  static const std::string d = test::temp_dir("cli");
  return d;
}

std::string file(const std::string& name, const std::string& content) {
  const std::string path = dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

void expect_input_error(const std::string& in, const std::string& problem) {
  const std::string out = dir() + "/out.svg";
  std::filesystem::remove(out);
  const Result r = run("reconstruct " + in + " -o " + out);
  SCOPED_TRACE(in);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(in), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& e : std::filesystem::directory_iterator(dir()))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}
}  // namespace

TEST(CliErrors, BadInputsEndWithOneLineNamingTheFileAndNoOutput) {
  expect_input_error(dir() + "/missing.xy", "cannot open");
  expect_input_error(file("empty.xy", ""), "empty");
  expect_input_error(file("nan.xy", "0 0\n1 0\nnan 1\n"), "line 3");
  expect_input_error(file("inf.xy", "0 0\n1 0\n1 -inf\n"), "NaN or infinite");
  expect_input_error(file("two.xy", "0 0\n1 1\n"), "at least 3");
  expect_input_error(file("collinear.xy", "0 0\n1 1\n2 2\n5 5\n"), "collinear");
  expect_input_error(file("trunc.ply",
                          "ply\nformat binary_little_endian 1.0\nelement vertex 5\n"
                          "property double x\nproperty double y\nend_header\n0123456789"),
                     "truncated");
}

TEST(CliErrors, ThreeDimensionalBadInputs) {
  for (const char* cmd : {"bc0", "reconstruct"}) {
    SCOPED_TRACE(cmd);
    // Both need at least 4 points in 3D.
    const std::string out = dir() + "/o.ply";
    std::filesystem::remove(out);
    const std::string three = file("three.xyz", "0 0 0\n1 0 0\n0 1 1\n");
    const Result r = run(std::string(cmd) + " " + three + " -o " + out);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find(three), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  // Four points spanning a plane obliquely: 3D by z, but coplanar.
  const std::string coplanar = file("coplanar.xyz", "0 0 0\n1 0 1\n0 1 1\n1 1 2\n2 5 7\n");
  const Result r = run("bc0 " + coplanar + " -o " + dir() + "/c.ply");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("coplanar"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir() + "/c.ply"));
}

TEST(CliErrors, ThreeDimensionalCommandsWork) {
  // A small closed mesh: sample it, compute BC0 of the samples, inspect both.
  const std::string mesh = file("tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const std::string pts = dir() + "/s.ply", pts2 = dir() + "/s2.ply";
  EXPECT_EQ(run("sample " + mesh + " -n 500 --seed 3 -o " + pts + " -q").code, 0);
  EXPECT_EQ(run("sample " + mesh + " -n 500 --seed 3 -o " + pts2 + " -q").code, 0);
  std::ifstream a(pts, std::ios::binary), b(pts2, std::ios::binary);
  const std::string da((std::istreambuf_iterator<char>(a)), {}), db((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(da, db);  // same seed, same points
  const std::string bc = dir() + "/bc.ply";
  Result r = run("bc0 " + pts + " -o " + bc + " -q --report " + dir() + "/bc.json");
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream h(bc, std::ios::binary);
  std::string header;
  std::getline(h, header, '\0');
  EXPECT_NE(header.find("property uint umbrellas"), std::string::npos);
  EXPECT_NE(header.find("property uchar deflated"), std::string::npos);
  for (const char* ext : {".off", ".obj"}) EXPECT_EQ(run("bc0 " + pts + " -o " + dir() + "/bc" + ext + " -q").code, 0);
  r = run("inspect " + mesh + " --points " + pts + " --gt " + mesh + " --samples 100");
  EXPECT_EQ(r.code, 0);
  // The surface of the samples, in every format, then judged by inspect: closed and manifold.
  for (const char* ext : {".ply", ".off", ".obj"}) {
    const std::string surf = dir() + "/surf" + ext;
    r = run("reconstruct " + pts + " -o " + surf + " -q --report " + dir() + "/surf.json");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(run("inspect " + surf + " -q --points " + pts + " --report " + dir() + "/insp.json").code, 0);
    std::ifstream in(dir() + "/insp.json");
    const std::string j((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(j.find("\"closed\": true"), std::string::npos) << ext << j;
    EXPECT_NE(j.find("\"manifold\": true"), std::string::npos) << ext << j;
  }
  for (const char* stage : {"bc0", "conforming", "holes", "segmentation", "inflating", "sculpturing", "connecting", "fairing"})
    EXPECT_EQ(run("reconstruct " + pts + " -o " + dir() + "/st.ply -q --stop-after " + stage).code, 0) << stage;
  EXPECT_EQ(run("reconstruct " + pts + " -o " + dir() + "/st.ply -q --fairing thesis").code, 0);
  for (const char* holes : {"thesis", "none"})
    EXPECT_EQ(run("reconstruct " + pts + " -o " + dir() + "/st.ply -q --holes " + holes).code, 0) << holes;
  // Conforming (Algorithm 12) on request: its counts in the report, still a closed manifold.
  r = run("reconstruct " + pts + " -o " + dir() + "/conf.ply -q --conforming on --report " + dir() + "/conf.json");
  EXPECT_EQ(r.code, 0) << r.err;
  {
    std::ifstream in(dir() + "/conf.json");
    const std::string j((std::istreambuf_iterator<char>(in)), {});
    for (const char* key : {"\"ran\": true", "\"non_conforming_found\"", "\"entities_left\": 0", "\"conforming\": "})
      EXPECT_NE(j.find(key), std::string::npos) << key;
    EXPECT_EQ(run("inspect " + dir() + "/conf.ply -q --points " + pts + " --report " + dir() + "/insp.json").code, 0);
    std::ifstream ins(dir() + "/insp.json");
    const std::string k((std::istreambuf_iterator<char>(ins)), {});
    EXPECT_NE(k.find("\"closed\": true"), std::string::npos) << k;
    EXPECT_NE(k.find("\"manifold\": true"), std::string::npos) << k;
  }
  EXPECT_EQ(run("reconstruct " + pts + " -o " + dir() + "/st.ply -q --conforming maybe").code, 2);
  EXPECT_EQ(run("reconstruct " + pts + " -o " + dir() + "/st.ply -q --stop-after polishing").code, 2);
  EXPECT_EQ(run("reconstruct " + pts + " -o " + dir() + "/st.svg -q").code, 2);
  const std::string holed = file("holed.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n");
  EXPECT_EQ(run("inspect " + holed + " -q --report " + dir() + "/holed.json").code, 0);
  std::ifstream rep(dir() + "/holed.json");
  const std::string json((std::istreambuf_iterator<char>(rep)), {});
  EXPECT_NE(json.find("\"boundary_edges\": 3"), std::string::npos) << json;
  EXPECT_EQ(run("inspect " + dir() + "/none.off").code, 1);
  EXPECT_EQ(run("sample " + mesh + " -o " + dir() + "/x.png").code, 2);
}

TEST(CliErrors, OutputsAreIdenticalForAnyInputOrderAndThreadCount) {
  // The same points in two orders, run on 1 and 2 threads: byte-identical files (contract 2).
  std::string a, b;
  std::vector<std::string> lines3;
  std::uint64_t s = 7;
  auto u = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return double(s >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < 2000; ++i) {
    const double t = 6.283185307179586 * u(), z = 2 * u() - 1, r = std::sqrt(1 - z * z);
    lines3.push_back(std::to_string(r * std::cos(t)) + " " + std::to_string(r * std::sin(t)) + " " +
                     std::to_string(z) + "\n");
  }
  for (const auto& l : lines3) a += l;
  for (auto it = lines3.rbegin(); it != lines3.rend(); ++it) b += *it;
  const std::string fa = file("order_a.xyz", a), fb = file("order_b.xyz", b);
  const std::string pa = dir() + "/a.ply", pb = dir() + "/b.ply";
  EXPECT_EQ(run("bc0 " + fa + " -o " + pa + " -q --threads 1").code, 0);
  EXPECT_EQ(run("bc0 " + fb + " -o " + pb + " -q --threads 2").code, 0);
  auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  EXPECT_EQ(slurp(pa), slurp(pb));
  EXPECT_EQ(run("reconstruct " + fa + " -o " + pa + " -q --threads 1").code, 0);
  EXPECT_EQ(run("reconstruct " + fb + " -o " + pb + " -q --threads 2").code, 0);
  EXPECT_EQ(slurp(pa), slurp(pb));
  // Tiled (27 tiles of about 75 points, 2 threads): the same files as one tile.
  const std::string ta = dir() + "/ta.ply", ba = dir() + "/ba.ply", tb = dir() + "/tb.ply";
  EXPECT_EQ(run("bc0 " + fa + " -o " + ba + " -q").code, 0);
  const Result tiled = run("bc0 " + fb + " -o " + tb + " -q --threads 2 --tile-size 0.7 --report " + dir() + "/tiled.json");
  EXPECT_EQ(tiled.code, 0) << tiled.err;
  EXPECT_EQ(slurp(ba), slurp(tb));
  const std::string tiled_report = slurp(dir() + "/tiled.json");
  EXPECT_NE(tiled_report.find("\"closure_rounds\""), std::string::npos);
  auto number = [&](const std::string& key) {  // a whole number of the report, or -1
    std::smatch m;
    return std::regex_search(tiled_report, m, std::regex("\"" + key + "\": ([0-9]+)")) ? std::stol(m[1]) : -1L;
  };
  // The tile that held the most held at least its own points (halos included, so more).
  EXPECT_GT(number("most_points_held_by_a_tile"), number("largest_tile_points")) << tiled_report;
  EXPECT_GT(number("largest_tile_points"), 0) << tiled_report;
  EXPECT_EQ(run("reconstruct " + fb + " -o " + ta + " -q --threads 2 --tile-size 0.7").code, 0);
  EXPECT_EQ(slurp(pa), slurp(ta));
  // The greedy BC0 does not tile; 2D input is not tiled.
  const Result greedy = run("bc0 " + fb + " -o " + tb + " -q --bc0 greedy --tile-size 0.7");
  EXPECT_EQ(greedy.code, 2);
  EXPECT_NE(greedy.err.find("one-tile reference"), std::string::npos) << greedy.err;
  EXPECT_EQ(run("bc0 " + fb + " -o " + tb + " -q --bc0 greedy --tile-size 100").code, 0);  // one tile
  // A tile side that would make too many tiles (and overflow their counts): a usage error that
  // names the file, the count and the box, and no output.
  const std::string none = dir() + "/too_many_tiles.ply";
  const Result tiny = run("bc0 " + fb + " -o " + none + " -q --tile-size 1e-12");
  EXPECT_EQ(tiny.code, 2);
  EXPECT_NE(tiny.err.find(fb + ": --tile-size is too small"), std::string::npos) << tiny.err;
  EXPECT_NE(tiny.err.find("tiles of the points' box"), std::string::npos) << tiny.err;
  EXPECT_EQ(std::count(tiny.err.begin(), tiny.err.end(), '\n'), 1) << tiny.err;
  EXPECT_FALSE(std::filesystem::exists(none));
  // 2D: a shuffled copy of a curve sample gives the same polygon file.
  std::string c2, d2;
  std::vector<std::string> lines2;
  for (int i = 0; i < 500; ++i) {
    const double t = 6.283185307179586 * i / 500, r = 1 + 0.3 * std::cos(3 * t);
    lines2.push_back(std::to_string(r * std::cos(t)) + " " + std::to_string(r * std::sin(t)) + "\n");
  }
  for (const auto& l : lines2) c2 += l;
  for (std::size_t i = 0; i < lines2.size(); ++i) d2 += lines2[(i * 7919) % lines2.size()];
  const std::string fc = file("curve_c.xy", c2), fd = file("curve_d.xy", d2);
  EXPECT_EQ(run("reconstruct " + fc + " -o " + dir() + "/c.obj -q --threads 1").code, 0);
  EXPECT_EQ(run("reconstruct " + fd + " -o " + dir() + "/d.obj -q --threads 2").code, 0);
  EXPECT_EQ(slurp(dir() + "/c.obj"), slurp(dir() + "/d.obj"));
}

TEST(CliErrors, TiledRunsKeepResumeAndCheckTheirWorkDirectory) {
  std::string pts;
  std::uint64_t seed = 3;
  for (int i = 0; i < 1500 * 3; ++i) pts += std::to_string(synth::uniform01(seed)) + (i % 3 == 2 ? "\n" : " ");
  const std::string in = file("work_dir_input.xyz", pts), work = dir() + "/work", one = dir() + "/wd_one.ply";
  auto slurp = [](const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), {});
  };
  std::filesystem::remove_all(work);
  ASSERT_EQ(run("bc0 " + in + " -o " + one + " -q").code, 0);
  // Kept files, then damaged ones: --resume recomputes them (a warning each) and the result is the same.
  const std::string kept = dir() + "/wd_kept.ply", resumed = dir() + "/wd_resumed.ply";
  ASSERT_EQ(run("bc0 " + in + " -o " + kept + " -q --tile-size 0.34 --work-dir " + work + " --keep-work-dir").code, 0);
  EXPECT_EQ(slurp(one), slurp(kept));
  std::vector<std::string> files;
  std::size_t closure_files = 0;
  for (const auto& e : std::filesystem::directory_iterator(work)) {
    if (e.path().extension() == ".ist") files.push_back(e.path().string());
    closure_files += e.path().extension() == ".isc";
  }
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 27u);
  EXPECT_EQ(closure_files, 27u);  // each tile's closure table beside its triangulation
  std::string bytes = slurp(files[3]);
  bytes[bytes.size() - 5] ^= 0x21;
  std::ofstream(files[3], std::ios::binary | std::ios::trunc) << bytes;
  std::filesystem::resize_file(files[4], 30);
  const Result r = run("bc0 " + in + " -o " + resumed + " --tile-size 0.34 --work-dir " + work + " --resume --report " +
                       dir() + "/wd.json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(one), slurp(resumed));
  EXPECT_NE(r.err.find(files[3] + ": corrupted payload"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(files[4] + ": truncated"), std::string::npos) << r.err;
  const std::string report = slurp(dir() + "/wd.json");
  EXPECT_NE(report.find("\"tiles_resumed\": 25"), std::string::npos) << report;
  EXPECT_NE(report.find("\"tiles_recomputed\": 2"), std::string::npos) << report;
  EXPECT_NE(report.find("\"phase_seconds\""), std::string::npos) << report;
  EXPECT_NE(report.find("\"classification\""), std::string::npos) << report;  // bc0: tile by tile
  EXPECT_FALSE(std::filesystem::exists(work));  // a completed run removes its files unless kept
  // A memory limit so small that every triangulation is read back: the same file.
  const std::string limited = dir() + "/wd_limited.ply";
  EXPECT_EQ(run("bc0 " + in + " -o " + limited + " -q --tile-size 0.34 --memory-limit 64K").code, 0);
  EXPECT_EQ(slurp(one), slurp(limited));
  // Usage and work-directory errors.
  EXPECT_EQ(run("bc0 " + in + " -o " + limited + " --tile-size 0.34 --resume").code, 2);
  EXPECT_EQ(run("bc0 " + in + " -o " + limited + " --memory-limit 2X").code, 2);
  const Result blocked = run("bc0 " + in + " -o " + dir() + "/wd_blocked.ply --tile-size 0.34 --work-dir " + in + "/sub");
  EXPECT_EQ(blocked.code, 3);
  EXPECT_EQ(lines(blocked.err), 1) << blocked.err;
  EXPECT_NE(blocked.err.find("cannot create the work directory"), std::string::npos) << blocked.err;
  EXPECT_FALSE(std::filesystem::exists(dir() + "/wd_blocked.ply"));
}

// A disk that fills up during a tiled run, as a file-size limit makes it (the write fails the
// same way, EFBIG instead of ENOSPC): one line naming the file, no output, the work directory
// kept for --resume, which then ends with the one-tile result. And running out of memory.
TEST(CliErrors, AFullDiskOrTooLittleMemoryEndsInOneLineAndResumeFinishes) {
  std::string pts;
  std::uint64_t seed = 11;
  for (int i = 0; i < 20000; ++i) {
    const double u = synth::uniform01(seed) * 2 - 1, a = synth::uniform01(seed) * 6.283185307179586;
    const double s = std::sqrt(1 - u * u);
    pts += std::to_string(4 * u) + " " + std::to_string(s * std::cos(a)) + " " + std::to_string(s * std::sin(a)) + "\n";
  }
  const std::string in = file("full_disk_input.xyz", pts), work = dir() + "/full_work";
  const std::string one = dir() + "/full_one.ply", out = dir() + "/full_out.ply";
  auto slurp = [](const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), {});
  };
  ASSERT_EQ(run("bc0 " + in + " -o " + one + " -q").code, 0);
  std::filesystem::remove_all(work);
  std::filesystem::remove(out);
  // A spindle 8 long in two tiles, 7/8 of its points in the first. The limit, 1400 blocks (of
  // 512 bytes in dash, 1024 in bash), lets the points' page file (480 kB) through but not that
  // tile's triangulation (1.4 MB) and closure table (3.7 MB).
  const std::string tiled = "bc0 " + in + " -o " + out + " -q --tile-size 7 --work-dir " + work;
  const Result full = run(tiled, "ulimit -f 1400");
  EXPECT_EQ(full.code, 3) << full.err;
  EXPECT_EQ(lines(full.err), 1) << full.err;
  EXPECT_NE(full.err.find(work + "/tile_"), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("write failed"), std::string::npos) << full.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  ASSERT_TRUE(std::filesystem::exists(work));  // with what was finished, for --resume
  const Result resumed = run(tiled + " --resume");
  EXPECT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(slurp(one), slurp(out));
  // The output itself over the limit.
  std::filesystem::remove(out);
  const Result output_full = run("bc0 " + in + " -o " + out + " -q", "ulimit -f 100");
  EXPECT_EQ(output_full.code, 3) << output_full.err;
  EXPECT_NE(output_full.err.find(out + ": write failed"), std::string::npos) << output_full.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // Too little address space for the triangulation (200 000 points need about 400 MB; the
  // program itself starts in less than 60): exit 5, one line.
  std::string many;
  for (int i = 0; i < 200000; ++i) {
    const double u = synth::uniform01(seed) * 2 - 1, a = synth::uniform01(seed) * 6.283185307179586;
    const double s = std::sqrt(1 - u * u);
    many += std::to_string(s * std::cos(a)) + " " + std::to_string(s * std::sin(a)) + " " + std::to_string(u) + "\n";
  }
  const std::string big = file("out_of_memory_input.xyz", many);
  const Result memory = run("reconstruct " + big + " -o " + out + " -q --threads 1", "ulimit -v 150000");
  EXPECT_EQ(memory.code, 5) << memory.err;
  EXPECT_EQ(lines(memory.err), 1) << memory.err;
  EXPECT_NE(memory.err.find("out of memory"), std::string::npos) << memory.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliErrors, AMemoryLimitWithoutTileSizeChoosesTilesOnlyWhenOneTileDoesNotFit) {
  std::string pts;
  std::uint64_t seed = 8;
  for (int i = 0; i < 20000 * 3; ++i) pts += std::to_string(synth::uniform01(seed)) + (i % 3 == 2 ? "\n" : " ");
  const std::string in = file("limit_input.xyz", pts), one = dir() + "/limit_one.ply", tiled = dir() + "/limit_tiled.ply",
                    roomy = dir() + "/limit_roomy.ply";
  auto slurp = [](const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), {});
  };
  ASSERT_EQ(run("bc0 " + in + " -o " + one + " -q").code, 0);
  // 20 MB is less than a one-tile run needs (about 50 MB): tiles, and a line that says so; bc0
  // classifies tile by tile (no stitched triangulation), reconstruct says what the limit bounds.
  const Result r = run("bc0 " + in + " -o " + tiled + " --memory-limit 20M --report " + dir() + "/limit.json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("classified tile by tile"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(one), slurp(tiled));
  const Result s = run("reconstruct " + in + " -o " + dir() + "/limit_surface.ply --memory-limit 20M");
  EXPECT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.err.find("bounds the tile phase only"), std::string::npos) << s.err;
  const std::string report = slurp(dir() + "/limit.json");
  EXPECT_NE(report.find("\"tile_size_from_memory_limit\": true"), std::string::npos) << report;
  EXPECT_EQ(report.find("\"tiles\": 1,"), std::string::npos) << report;
  // 4 GB holds the whole run: one tile, no tiling.
  const Result big = run("bc0 " + in + " -o " + roomy + " --memory-limit 4G --report " + dir() + "/roomy.json");
  EXPECT_EQ(big.code, 0) << big.err;
  EXPECT_EQ(slurp(dir() + "/roomy.json").find("\"tiling\""), std::string::npos);
  EXPECT_EQ(big.err.find("went above --memory-limit"), std::string::npos) << big.err;
  // A limit no run can keep: the same result, and a warning that says so.
  const Result tiny = run("bc0 " + in + " -o " + roomy + " --memory-limit 64K");
  EXPECT_EQ(tiny.code, 0) << tiny.err;
  EXPECT_NE(tiny.err.find("went above --memory-limit 0 MB"), std::string::npos) << tiny.err;
  EXPECT_NE(tiny.err.find("may be exceeded: the whole-input arrays"), std::string::npos) << tiny.err;  // said up front too
  EXPECT_EQ(r.err.find("may be exceeded"), std::string::npos) << r.err;                      // not when they fit
  EXPECT_EQ(slurp(one), slurp(roomy));
}

// Under a memory limit bc0 leaves the points on disk, in the work directory, which it makes when
// it is new; a 2D set is read back into memory. Both give the files of a run without the limit.
TEST(CliErrors, AMemoryLimitLeavesThePointsInANewWorkDirectoryAndReadsA2dSetBack) {
  std::string pts3, pts2;
  std::uint64_t seed = 12;
  for (int i = 0; i < 5000 * 3; ++i) pts3 += std::to_string(synth::uniform01(seed)) + (i % 3 == 2 ? "\n" : " ");
  for (int i = 0; i < 500 * 2; ++i) pts2 += std::to_string(synth::uniform01(seed)) + (i % 2 == 1 ? "\n" : " ");
  const std::string in3 = file("disk_points.xyz", pts3), in2 = file("disk_points.xy", pts2);
  auto slurp = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), {});
  };
  ASSERT_EQ(run("bc0 " + in3 + " -o " + dir() + "/disk_one.ply -q").code, 0);
  const std::string work = dir() + "/disk_work/new/deeper";
  const Result r = run("bc0 " + in3 + " -o " + dir() + "/disk_tiled.ply -q --tile-size 0.4 --memory-limit 64K --work-dir " + work);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir() + "/disk_one.ply"), slurp(dir() + "/disk_tiled.ply"));
  ASSERT_EQ(run("bc0 " + in2 + " -o " + dir() + "/disk_one.obj -q").code, 0);
  const Result flat = run("bc0 " + in2 + " -o " + dir() + "/disk_limited.obj -q --memory-limit 1G");
  EXPECT_EQ(flat.code, 0) << flat.err;
  EXPECT_EQ(slurp(dir() + "/disk_one.obj"), slurp(dir() + "/disk_limited.obj"));
}

TEST(CliErrors, AMemoryLimitOnAPipeReadsItOnce) {
  // The two-pass read cannot read a pipe twice: one pass, said in one line, the same result.
  std::string pts;
  std::uint64_t seed = 5;
  for (int i = 0; i < 300 * 3; ++i) pts += std::to_string(synth::uniform01(seed)) + (i % 3 == 2 ? "\n" : " ");
  const std::string in = file("pipe_source.xyz", pts), fifo = dir() + "/pipe.xyz";
  ASSERT_EQ(run("bc0 " + in + " -o " + dir() + "/pipe_file.ply -q").code, 0);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << pts; });
  const Result r = run("bc0 " + fifo + " -o " + dir() + "/pipe_fifo.ply --memory-limit 1G");
  // Should the run not have opened the pipe, a reader of our own lets the writer finish (what it
  // writes fits in the pipe's buffer).
  const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  writer.join();
  if (fd >= 0) ::close(fd);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("is not a regular file: read in one pass"), std::string::npos) << r.err;
  auto slurp = [](const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), {});
  };
  EXPECT_EQ(slurp(dir() + "/pipe_file.ply"), slurp(dir() + "/pipe_fifo.ply"));
}

TEST(CliErrors, CheckComparesConfigurations) {
  std::string text;
  std::uint64_t s = 11;
  for (int i = 0; i < 800; ++i) {  // a noisy sphere
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    const double t = 6.283185307179586 * double(s >> 11) * 0x1.0p-53;
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    const double z = 2 * double(s >> 11) * 0x1.0p-53 - 1, r = std::sqrt(1 - z * z);
    text += std::to_string(r * std::cos(t)) + " " + std::to_string(r * std::sin(t)) + " " + std::to_string(z) + "\n";
  }
  const std::string in = file("check.xyz", text);
  Result r = run("check " + in + " --threads 1,2 --shuffle 1 -q --report " + dir() + "/check.json");
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream rep(dir() + "/check.json");
  const std::string json((std::istreambuf_iterator<char>(rep)), {});
  EXPECT_NE(json.find("\"agree\": true"), std::string::npos) << json;
  std::size_t configurations = 0;
  for (std::size_t at = json.find("\"surface_hash\""); at != std::string::npos;
       at = json.find("\"surface_hash\"", at + 1))
    ++configurations;
  EXPECT_EQ(configurations, 4u) << json;
  r = run("check " + in + " --tile-sizes 0,0.8 --threads 1,2 --shuffle 0 -q");
  EXPECT_EQ(r.code, 0) << r.err;
  // Under a memory limit: the two-pass read, and the tile store with every triangulation read back.
  r = run("check " + in + " --tile-sizes 0,0.8 --shuffle 1 --memory-limit 64K -q --report " + dir() + "/check_limit.json");
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream limited(dir() + "/check_limit.json");
  const std::string limited_json((std::istreambuf_iterator<char>(limited)), {});
  EXPECT_NE(limited_json.find("\"agree\": true"), std::string::npos) << limited_json;
  EXPECT_NE(limited_json.find("\"memory_limit_bytes\": 65536"), std::string::npos) << limited_json;
  EXPECT_EQ(run("check " + in + " --memory-limit 2X").code, 2);
  r = run("check " + dir() + "/missing.xyz -q");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_EQ(run("check " + in + " --threads 0").code, 2);
}

TEST(CliErrors, UsageErrorsExitWithTwo) {
  const std::string in = file("ok.xy", "0 0\n1 0\n0 1\n1 1\n");
  EXPECT_EQ(run("reconstruct " + in + " -o " + dir() + "/x.png").code, 2);
  EXPECT_EQ(run("reconstruct " + in).code, 2);
  EXPECT_EQ(run("reconstruct " + in + " -o " + dir() + "/x.obj --tile-size 0.5").code, 2);  // 2D: not tiled
  EXPECT_EQ(run("reconstruct " + in + " -o " + dir() + "/x.obj --tile-size -1").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(CliErrors, GoodInputWritesEveryFormatAndAReport) {
  const std::string in = file("square.xy", "0 0\n4 0\n4 4\n0 4\n2 0.5\n");
  for (const char* ext : {".obj", ".xy", ".svg"}) {
    const std::string out = dir() + "/sq" + ext;
    const Result r = run("reconstruct " + in + " -o " + out + " --quiet --report " + dir() + "/r.json");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(std::filesystem::exists(out));
  }
  std::ifstream xy(dir() + "/sq.xy");
  std::string all((std::istreambuf_iterator<char>(xy)), {});
  EXPECT_EQ(all, "0 0\n2 0.5\n4 0\n4 4\n0 4\n");
  std::ifstream rep(dir() + "/r.json");
  std::string json((std::istreambuf_iterator<char>(rep)), {});
  EXPECT_NE(json.find("\"boundary_vertices\": 5"), std::string::npos) << json;
  EXPECT_NE(json.find("\"dominantly_interior_count\": 0"), std::string::npos);
  EXPECT_EQ(run("bc0 " + in + " -o " + dir() + "/b.svg -q").code, 0);
  EXPECT_EQ(run("bc0 " + in + " -o " + dir() + "/b.obj -q").code, 0);
  EXPECT_EQ(run("reconstruct --help").code, 0);
  EXPECT_EQ(run("bc0 --help").code, 0);
}

}  // namespace ishape
