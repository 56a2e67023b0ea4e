#include "ishape/label/bc0_3d.h"

#include "ishape/bc/greedy_bc0.h"
#include "ishape/bc/local_bc0.h"
#include "ishape/bc/spanning_triangles.h"

namespace ishape {

Bc0Result3d bc0_3d(const FlatDt3& dt, Bc0Kind kind, StageTimer& timer) {
  Bc0Result3d r;
  timer.start("bc0");
  r.spanning = spanning_triangles(dt, all_triangles(dt));
  r.triangles = kind == Bc0Kind::greedy ? greedy_bc0(dt, r.spanning) : local_bc0(dt, r.spanning);
  timer.start("classification");
  r.classes = classify_bc0(dt, r.triangles);
  timer.stop();
  return r;
}

}  // namespace ishape
