#pragma once
// The options of PA-BDR + FMG + fusion (background_depth_ref.h has the steps they choose between)
// and where its heights came from. Standard library only: the public API (api/pagc.h,
// ModelLoadOptions::background and Result's sources) uses these very types.
namespace pagc::geometry {

enum class HeightEstimator { BoundaryPixel /*E1, default*/, Horizon /*E2*/ };
enum class HeightAggregate { Mean /*paper, default*/, TrimmedMean /*TM₂₅,₇₅*/ };
enum class CeilingMode { Kappa /*default*/, DepthBased /*paper-literal*/, PerColumn /*HorizonNet eval*/ };
enum class WallRangeSource { Ceiling /*default*/, Floor };

enum class HeightSource { Fused, PoseOnly, GeometryOnly, None };
enum class CeilingSource { Kappa, Depth, Pose, None };

struct BackgroundDepthOptions {
  HeightEstimator estimator = HeightEstimator::BoundaryPixel;
  HeightAggregate aggregate = HeightAggregate::Mean;
  int min_valid_columns = 16;  // N_min
  CeilingMode ceiling = CeilingMode::Kappa;
  WallRangeSource wall_range = WallRangeSource::Ceiling;  // raw mode only
  double height_min = 0.3, height_max = 5.0;  // sanity clamp of h_c and h_u, metres
  double rho_max = 50.0;                      // metres; beyond it the column is unusable
  double depth_max = 20.0;                    // D_B_MAX, metres
  double w_max = 1.0;                         // RGCNet's tester effectively uses 0.5
};

}  // namespace pagc::geometry
