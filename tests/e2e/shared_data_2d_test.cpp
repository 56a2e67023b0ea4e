// End to end on the published 2D point sets of ../shared/data/2d: one simple closed polygon
// through every point that is not reported dominantly interior, the same for any input order.
#include <gtest/gtest.h>

#include <filesystem>

#include "ishape/io/read_points.h"
#include "ishape/synth/curves2d.h"
#include "polygon_check.h"
#include "recon2d_test_util.h"
#include "test_paths.h"

namespace ishape {

namespace {
std::vector<std::string> shared_2d_files() {
  std::vector<std::string> files;
  const std::string dir = test::shared_data_dir();
  if (dir.empty() || !std::filesystem::is_directory(dir + "/2d")) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/2d"))
    if (e.path().extension() == ".xy") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

test::Run2d run_file(const std::string& path) {
  test::Run2d r{read_points(path), {}, {}};
  r.dt = delaunay_2d(xy_of(r.points));
  StageTimer timer;
  r.result = reconstruct_2d(r.dt, Bc0Kind::local, timer);
  return r;
}
}  // namespace

TEST(SharedData2d, EachFileGivesOneSimplePolygonThroughTheNonInteriorPoints) {
  const auto files = shared_2d_files();
  if (files.empty()) GTEST_SKIP() << "../shared/data/2d not found (set ISHAPE_SHARED_DATA)";
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const auto run = run_file(f);
    EXPECT_EQ(test::simple_polygon_defect(run.dt.points, run.result.polygon), "");
    // Every point is on the polygon or reported.
    std::vector<int> where(run.dt.num_vertices(), 0);
    for (VertexId v : run.result.polygon) ++where[v];
    for (VertexId v : run.result.dominantly_interior) ++where[v];
    for (VertexId v = 0; v < run.dt.num_vertices(); ++v) EXPECT_EQ(where[v], 1) << "vertex " << v;
    std::printf("[ shared ] %s: %zu points, %zu dominantly interior\n",
                std::filesystem::path(f).filename().c_str(), run.dt.points.size(),
                run.result.dominantly_interior.size());
  }
}

TEST(SharedData2d, ShuffledInputGivesTheSamePolygon) {
  const auto files = shared_2d_files();
  if (files.empty()) GTEST_SKIP() << "../shared/data/2d not found (set ISHAPE_SHARED_DATA)";
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const auto run = run_file(f);
    std::vector<Point2> shuffled = xy_of(run.points);
    synth::shuffle(shuffled, 42);
    const auto again = test::run_2d(shuffled);
    EXPECT_EQ(again.result.polygon, run.result.polygon);
    EXPECT_EQ(again.result.bc0, run.result.bc0);
  }
}

}  // namespace ishape
