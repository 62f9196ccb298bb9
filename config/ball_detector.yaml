# msl_ball_detector parameters (defaults and docs: components/ball_detector/include/msl/ball_detector/ball_detector.hpp;
# `msl_ball_detector --help` lists every key).
camera_id: cam0
publish_debug_image: false
use_camera_info: true        # calibrated (cone) fit once /camera/camera_info arrived; uncalibrated until then
hsv: {h_min: 0, h_max: 22, s_min: 110, s_max: 255, v_min: 60, v_max: 255}
morphology: {open_kernel_px: 3, close_kernel_px: 3}
blob: {min_area_px: 10.0, max_area_px: 150000.0}
max_candidates: 24           # best score first; a crowd in ball-coloured shirts gives 10-20
min_score: 0.05
fit:
  min_radius_px: 1.5
  max_radius_px: 240.0
  ransac_iterations: 96
  inlier_threshold_px: 0.8
  inlier_threshold_frac: 0.08
  min_inlier_fraction: 0.3
  sigma_floor_px: 0.08         # model error added in quadrature; below ~0.08 px the estimator over-trusts blurred lob frames (keeper_lob track breaks at 0.025)
  cone_fit_views: 3            # calibrated fit: re-centred virtual views
  outline_points: 32           # calibrated fit: cone outline points projected for the reported circle
