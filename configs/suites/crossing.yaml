# Crossing traffic: the head-on threat of M1 plus a second aircraft crossing the view close enough that it
# moves 9-13 px per 15 Hz frame, more than half the paper's 10 px region (tracker.max_rate_px_s). Seeds
# 121-123 are reserved for this suite.
# Evaluate (docs/results-crossing.md): detector evaluate --suite configs/suites/crossing.yaml
#   --weights detector/weights/segnet16.pt --config configs/detector-openvino.yaml --methods segnet --bands 6
#   --tracker-from configs/companion.yaml --coast 0,5 --stabilised --also-fixed-region --out reports/crossing
#   --write-docs docs/results-crossing.md
defaults:
  camera: {width_px: 1280, height_px: 960, fps: 15.0}
  own_ship: {agl_m: 870.0, speed_m_s: 55.0}
  encounter: {start_range_m: 3000.0}
encounters:
  X1:
    own_ship: {heading_deg: 45.0}
    target: {albedo: 0.12}
    scene: {visibility_km: 35.0, sun_elevation_deg: 55.0}
    encounter: {kind: multiple, seed: 121, closing_speed_m_s: 120.0, vertical_sep_m: 100.0, second_range_m: 1200.0, second_speed_m_s: 60.0, second_sep_m: 80.0}
  X2:
    own_ship: {heading_deg: 225.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 50.0, sun_elevation_deg: 35.0, cloud_cover: 0.2}
    encounter: {kind: multiple, seed: 122, closing_speed_m_s: 110.0, vertical_sep_m: 120.0, second_range_m: 800.0, second_speed_m_s: 50.0, second_sep_m: 60.0}
  X3:
    own_ship: {heading_deg: 135.0}
    target: {albedo: 0.3}
    scene: {visibility_km: 35.0, sun_elevation_deg: 45.0}
    encounter: {kind: multiple, seed: 123, closing_speed_m_s: 130.0, vertical_sep_m: 90.0, second_range_m: 1800.0, second_speed_m_s: 80.0, second_sep_m: 150.0}
