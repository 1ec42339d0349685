#pragma once
/// \file parameters.h
/// What a stochastic fracture network is made from: families of fractures, each with an
/// orientation distribution, a size distribution, a shape, an intensity and a domain, as
/// dfnWorks, ADFNE and frackit describe them. Lengths are in model units, angles in degrees.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dfnkit/mesh/fracture_spec.h"

namespace dfn::generator {

/// How a family's poles (unit normals of its fractures) are distributed.
enum class OrientationLaw {
  Fisher,   ///< Fisher (von Mises-Fisher on the sphere) about a mean pole, concentration kappa
  Uniform,  ///< uniform on the sphere
};

struct OrientationSpec {
  OrientationLaw law = OrientationLaw::Uniform;
  /// Fisher: the mean pole as trend (azimuth, clockwise from north = +y towards east = +x)
  /// and plunge (downwards from the horizontal, z up), in degrees. The pole is
  /// (cos p sin t, cos p cos t, -sin p).
  double trend = 0;
  double plunge = 90;
  /// Fisher concentration kappa (> 0; dimensionless). Large kappa: poles close to the mean.
  double kappa = 10;
  /// Rotation of each fracture about its pole (degrees), from the pole's reference in-plane
  /// axis (horizontal when the pole is not vertical); nullopt: uniform in [0, 360).
  std::optional<double> beta;
};

/// How a family's fracture radii r are distributed. The radius is half the fracture's extent
/// along its first in-plane axis (the ellipse's semi-axis, half the rectangle's side); along
/// the second axis the half extent is aspect_ratio * r.
enum class SizeLaw {
  PowerLaw,   ///< truncated power law, pdf proportional to r^-(alpha+1) on [r_min, r_max]
  LogNormal,  ///< log r normal with mean log_mean and deviation log_sd, truncated to [r_min, r_max]
  Constant,   ///< every radius is r_min
};

struct SizeSpec {
  SizeLaw law = SizeLaw::Constant;
  double alpha = 2.5;    ///< PowerLaw exponent (> 0)
  double r_min = 1;      ///< PowerLaw: smallest radius (> 0); LogNormal: lower truncation (0: none); Constant: the radius
  double r_max = 1;      ///< PowerLaw: largest radius (>= r_min); LogNormal: upper truncation (infinity: none)
  double log_mean = 0;   ///< LogNormal: mean of ln r
  double log_sd = 1;     ///< LogNormal: standard deviation of ln r (> 0)
};

enum class ShapeKind {
  Rectangle,  ///< four corners (+-r, +-aspect r) in the fracture's frame
  Ellipse,    ///< `vertices` corners on the ellipse of semi-axes r and aspect r, equally spaced in angle
};

struct ShapeSpec {
  ShapeKind kind = ShapeKind::Ellipse;
  /// Ellipse: number of corners, 3 to 64 (dfnWorks' ellipses: number_of_points, often 8).
  int vertices = 8;
  /// Second half extent over the first (> 0).
  double aspect_ratio = 1;
};

/// One fracture family.
struct FamilySpec {
  std::string name;  ///< for reports ("family 0" when empty)
  OrientationSpec orientation;
  SizeSpec size;
  ShapeSpec shape;
  /// Intensity: exactly one of the two. `count`: this many accepted fractures. `p32`: accept
  /// fractures until their total area per volume of the family's domain reaches p32 (area per
  /// volume, 1/length); the last accepted one passes it by less than its own area.
  std::optional<int> count;
  std::optional<double> p32;
  /// Where the fractures' centres are drawn (uniformly); nullopt: the network's domain. The
  /// polygons are not clipped: they may extend beyond it.
  std::optional<Box> domain;
};

/// FRAM-like rejection (Hyman et al. 2014): a candidate is rejected against an accepted
/// fracture it comes closer to than `min_distance` h, so that the network can be meshed at
/// TolDist < h without features below the mesh resolution (see generate_network.h).
struct RejectionSpec {
  /// h (> 0 turns rejection on; 0: off, every candidate is accepted).
  double min_distance = 0;
};

/// Everything the generator takes.
struct GeneratorParameters {
  /// The network's domain (min < max on each axis); families without their own domain draw
  /// centres in it, and the generated list carries it.
  Box domain{{0, 0, 0}, {1, 1, 1}};
  std::vector<FamilySpec> families;
  /// Same seed, same parameters: the same network, to the bit.
  std::uint64_t seed = 1;
  RejectionSpec rejection;
  /// Consecutive rejected candidates after which a family stops short of its intensity (the
  /// report says so). Bounds the work per accepted fracture.
  int max_attempts_per_fracture = 1000;
  /// Largest number of fractures of the whole network (bounds a P32 family).
  int max_fractures = 1000000;
  /// Limit the generated fractures carry (dfnkit/mesh/fracture_spec.h).
  FractureLimit limit = FractureLimit::Recovered;
};

/// Checks the parameters; throws kernel::InputError naming the family and the field.
void validate(const GeneratorParameters& parameters);

}  // namespace dfn::generator
