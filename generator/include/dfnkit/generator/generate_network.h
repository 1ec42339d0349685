#pragma once
/// \file generate_network.h
/// The stochastic network generator: fractures drawn family by family from their
/// distributions, optionally filtered by the FRAM-like rule (rejection.h), returned as the
/// model's fracture list.
///
/// Each family draws from its own random stream of the seed (RandomStream(seed, family)), in
/// this order per candidate: centre (x, y, z), pole (two uniforms), rotation about the pole
/// (when not fixed), radius. A candidate is the polygon of its shape in the frame of its pole
/// (plane_axes turned by the rotation), centred at its centre; the corners are rounded doubles
/// and pass the kernel's polygon validation at its default planarity tolerance (they lie on
/// their plane to a few ulps). Polygons are not clipped by the domain: only their centres are
/// in it. Families are generated in the order given; with rejection on, a candidate is compared
/// with every accepted fracture of every family whose box, grown by h, meets its own, found
/// through a uniform grid of boxes: first cheaply on its corners (too_close_across_a_plane),
/// then, once its polygon is built and validated, by judge_pair.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dfnkit/generator/parameters.h"
#include "dfnkit/generator/rejection.h"
#include "dfnkit/mesh/fracture_spec.h"

namespace dfn::generator {

struct FamilyReport {
  std::string name;
  int accepted = 0;
  std::int64_t candidates = 0;
  /// Rejected candidates by reason (index: RejectionReason; None stays 0).
  std::array<std::int64_t, kRejectionReasons> rejected{};
  /// Total area of the accepted polygons, and that over the family domain's volume.
  double area = 0;
  double p32 = 0;
  /// The intensity was reached (count or P32); false when the family stopped after
  /// max_attempts_per_fracture consecutive rejections or at max_fractures.
  bool reached = false;
  std::int64_t rejected_total() const;
};

struct GeneratorReport {
  std::vector<FamilyReport> families;
  int fractures = 0;
  std::int64_t candidates = 0;
  std::int64_t rejected = 0;
  /// Pairs given to judge_pair (after the box prefilter and the cheap pass).
  std::int64_t pair_tests = 0;
  /// Every family reached its intensity.
  bool complete = true;
};

struct GeneratedNetwork {
  /// In generation order, indices 0, 1, ...; each with its validated polygon, the parameters'
  /// limit and the default material id; `file` is "generated:<family name>", `line` the
  /// family's 1-based number. The domain is the parameters' domain.
  FractureList fractures;
  /// For each fracture, its family (index into the parameters' families).
  std::vector<int> family;
  GeneratorReport report;
};

/// Generates the network. Throws kernel::InputError on invalid parameters (validate).
/// Cost: O(candidates x (neighbours within the grown box + large fractures)) contact queries.
GeneratedNetwork generate_network(const GeneratorParameters& parameters);

/// The corners of a fracture of `shape` with radius r, pole `pole` (unit), rotation `beta`
/// (degrees) about it and centre `centre` (the construction generate_network uses).
std::vector<kernel::Point3> fracture_corners(const ShapeSpec& shape, double r, const kernel::Point3& pole,
                                             double beta, const kernel::Point3& centre);

}  // namespace dfn::generator
