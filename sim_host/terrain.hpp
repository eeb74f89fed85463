// sim_host — terrains for the MuJoCo world: parsing, MJCF generation, height queries.
//
// Host only (std library OK). Units: m, rad. Terrain heights are z in the
// inertial frame W of the simulator (z up, origin where the robot spawns).
//
// Spec syntax (--terrain, scenario `terrain` key):
//   flat                          infinite plane z = 0
//   slope:DEG                     plane through the origin rising along +x by DEG degrees
//   heightfield:AMP,RES[,SEED]    random heightfield, heights uniform in [0, AMP] m on a
//                                 RES m grid, 20 m x 20 m, flattened within 0.8 m of the
//                                 spawn point; SEED defaults to the run's --seed
//   steps:H,W[,N]                 N (default 8) stairs of rise H m and tread W m going up
//                                 along +x from x = 1 m, then a 3 m landing
//   boxes:HMAX[,SIZE[,SEED]]      field of square tiles (side SIZE m, default 0.25) of random
//                                 height in [0, HMAX] m over x in [1, 9] m, |y| < 2 m
//                                 (cobblestones / ruins); SEED defaults to --seed
//   step:H[,X0]                   one step of rise H m at x = X0 m (default 1): H > 0 up from
//                                 z = 0, H < 0 down (the robot starts on a platform of |H|)
//   ramp:DEG[,X0[,LEN]]           flat to x = X0 (default 0.8 m), then a slope of DEG degrees
//                                 (> 0 up, < 0 down: start on a platform) for LEN m (default
//                                 4) of horizontal run, then flat again
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wbc::sim {

enum class TerrainType { kFlat, kSlope, kHeightfield, kSteps, kBoxes, kStep, kRamp };

struct TerrainSpec {
  TerrainType type = TerrainType::kFlat;
  double slope_rad = 0;      ///< slope angle [rad]
  double amplitude = 0;      ///< heightfield max height [m] / boxes max height [m]
  double resolution = 0.05;  ///< heightfield grid spacing [m]
  double step_height = 0;    ///< stair rise [m]
  double step_width = 0;     ///< stair tread [m]
  int step_count = 8;        ///< number of stairs [-]
  double box_size = 0.25;    ///< tile side [m]
  double x0 = 1.0;           ///< step / ramp start along x [m]
  double run = 4.0;          ///< ramp horizontal length [m]
  bool has_seed = false;     ///< seed given in the spec (else the run seed is used)
  std::uint64_t seed = 0;    ///< terrain RNG seed
  std::string text;          ///< the spec as given (for logs)
};

/// Parses a terrain spec. On failure returns false and writes a message naming the problem.
bool parseTerrain(const std::string& text, TerrainSpec& out, std::string& error);

/// A built terrain: MJCF snippets plus the data needed to answer height queries.
class Terrain {
 public:
  /// Builds the terrain geometry (random parts drawn from `seed` unless the spec has one).
  Terrain(const TerrainSpec& spec, std::uint64_t run_seed, double friction);

  /// MJCF for <asset> (may be empty).
  std::string assetXml() const;
  /// MJCF for <worldbody> geoms (contype 1, conaffinity 2: collide with the robot only).
  std::string worldXml() const;
  /// Copies the heightfield elevation into the compiled model's hfield_data (normalised 0..1).
  bool hasHeightfield() const { return spec_.type == TerrainType::kHeightfield; }
  int hfieldRows() const { return n_; }
  const std::vector<float>& hfieldData() const { return hdata_; }

  /// Terrain height z [m] at (x, y) [m] in W.
  double height(double x, double y) const;
  const TerrainSpec& spec() const { return spec_; }

 private:
  TerrainSpec spec_;
  double friction_;
  // heightfield: n_ x n_ grid over [-half_, half_]^2, row index along y, column along x
  int n_ = 0;
  double half_ = 10.0;
  std::vector<float> hdata_;  ///< normalised elevation (0..1), row-major
  // boxes: tile heights over the field
  int bx_ = 0, by_ = 0;
  std::vector<double> box_h_;  ///< tile heights [m], row-major (y then x)
};

}  // namespace wbc::sim
