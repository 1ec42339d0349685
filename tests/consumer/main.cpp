// Uses the installed kernel the way another mesher would: exits 0 only when the answers are
// the ones geometry dictates.
#include <cstdio>

#include <dfnkit/kernel/fracture_polygon.h>
#include <dfnkit/kernel/segment_polygon.h>

int main() {
  using namespace dfn::kernel;
  const FracturePolygon square({{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}});
  const SegmentCrossing through = segment_crosses_polygon(square, {1, 1, -1}, {1, 1, 1});
  const SegmentCrossing corner = segment_crosses_polygon(square, {2, 2, -1}, {2, 2, 1});
  const SegmentCrossing miss = segment_crosses_polygon(square, {3, 1, -1}, {3, 1, 1});
  const bool ok = through.kind == CrossingKind::Interior && corner.kind == CrossingKind::AtCorner &&
                  corner.index == 2 && miss.kind == CrossingKind::None &&
                  square.side(Point3{0, 0, 1}) == Side::Above;
  std::printf("consumer: %s\n", ok ? "ok" : "WRONG ANSWERS");
  return ok ? 0 : 1;
}
