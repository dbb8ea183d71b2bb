# Evaluation suite: analogues of the paper's test data (Table "Summary of our testing data").
# T1-T10 head-on near-collision (pass directions as in the paper: SW = heading 225, NE = 45),
# S1-S2 stationary tail-chase run as an approaching overtake (reverse: true), G1-G4 head-on with cars and
# trucks on roads in view, M1 a second (unknown) aircraft crossing while the known one approaches.
# Seeds 101-117 are reserved for evaluation; configs/suites/train.yaml uses 1001 and up.
# Render: detector simulate --suite configs/suites/paper.yaml --out runs/sim/paper
defaults:
  camera: {width_px: 1280, height_px: 960, fps: 15.0}
  own_ship: {agl_m: 870.0, speed_m_s: 55.0}
  encounter: {start_range_m: 4500.0}
encounters:
  T1:
    own_ship: {heading_deg: 225.0, agl_m: 850.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 50.0, sun_elevation_deg: 35.0, sun_azimuth_deg: 0.0, cloud_cover: 0.4}
    encounter: {kind: head-on, seed: 101, closing_speed_m_s: 140.0, vertical_sep_m: 120.0, miss_distance_m: 40.0, miss_side: right}
  T2:
    own_ship: {heading_deg: 225.0, agl_m: 910.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 50.0, sun_elevation_deg: 55.0, sun_azimuth_deg: 0.0, cloud_cover: 0.2}
    encounter: {kind: head-on, seed: 102, closing_speed_m_s: 100.0, vertical_sep_m: 150.0, miss_distance_m: 120.0, miss_side: right}
  T3:
    own_ship: {heading_deg: 45.0, agl_m: 910.0}
    target: {albedo: 0.75}
    scene: {visibility_km: 35.0, sun_elevation_deg: 35.0, sun_azimuth_deg: 300.0, cloud_cover: 0.0}
    encounter: {kind: head-on, seed: 103, closing_speed_m_s: 110.0, vertical_sep_m: 80.0, miss_distance_m: 20.0, miss_side: right}
  T4:
    own_ship: {heading_deg: 225.0, agl_m: 890.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 50.0, sun_elevation_deg: 35.0, sun_azimuth_deg: 300.0, cloud_cover: 0.0}
    encounter: {kind: head-on, seed: 104, closing_speed_m_s: 100.0, vertical_sep_m: 80.0, miss_distance_m: 60.0, miss_side: right}
  T5:
    own_ship: {heading_deg: 45.0, agl_m: 890.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 28.0, sun_elevation_deg: 35.0, sun_azimuth_deg: 300.0, cloud_cover: 0.4}
    encounter: {kind: head-on, seed: 105, closing_speed_m_s: 100.0, vertical_sep_m: 150.0, miss_distance_m: 20.0, miss_side: left}
  T6:
    own_ship: {heading_deg: 225.0, agl_m: 890.0}
    target: {albedo: 0.75}
    scene: {visibility_km: 35.0, sun_elevation_deg: 35.0, sun_azimuth_deg: 60.0, cloud_cover: 0.0}
    encounter: {kind: head-on, seed: 106, closing_speed_m_s: 120.0, vertical_sep_m: 100.0, miss_distance_m: 120.0, miss_side: left}
  T7:
    own_ship: {heading_deg: 45.0, agl_m: 830.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 35.0, sun_elevation_deg: 65.0, sun_azimuth_deg: 60.0, cloud_cover: 0.0}
    encounter: {kind: head-on, seed: 107, closing_speed_m_s: 110.0, vertical_sep_m: 120.0, miss_distance_m: 60.0, miss_side: right}
  T8:
    own_ship: {heading_deg: 225.0, agl_m: 850.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 35.0, sun_elevation_deg: 35.0, sun_azimuth_deg: 330.0, cloud_cover: 0.0}
    encounter: {kind: head-on, seed: 108, closing_speed_m_s: 110.0, vertical_sep_m: 150.0, miss_distance_m: 40.0, miss_side: left}
  T9:
    own_ship: {heading_deg: 45.0, agl_m: 870.0}
    target: {albedo: 0.75}
    scene: {visibility_km: 35.0, sun_elevation_deg: 55.0, sun_azimuth_deg: 330.0, cloud_cover: 0.0}
    encounter: {kind: head-on, seed: 109, closing_speed_m_s: 140.0, vertical_sep_m: 150.0, miss_distance_m: 20.0, miss_side: right}
  T10:
    own_ship: {heading_deg: 225.0, agl_m: 870.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 50.0, sun_elevation_deg: 45.0, sun_azimuth_deg: 0.0, cloud_cover: 0.0}
    encounter: {kind: head-on, seed: 110, closing_speed_m_s: 130.0, vertical_sep_m: 120.0, miss_distance_m: 20.0, miss_side: right}
  S1:
    own_ship: {heading_deg: 20.0}
    target: {albedo: 0.12}
    scene: {visibility_km: 30.0, sun_elevation_deg: 25.0}
    encounter: {kind: stationary, seed: 111, reverse: true, vertical_sep_m: 150.0, relative_speed_m_s: 12.0, bearing_offset_deg: -2.0}
  S2:
    own_ship: {heading_deg: 200.0}
    target: {albedo: 0.7}
    scene: {visibility_km: 40.0, sun_elevation_deg: 60.0}
    encounter: {kind: stationary, seed: 112, reverse: true, vertical_sep_m: 150.0, relative_speed_m_s: 12.0, bearing_offset_deg: -2.0}
  G1:
    own_ship: {heading_deg: 225.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 35.0, sun_elevation_deg: 50.0, n_roads: 80}
    encounter: {kind: ground-vehicles, seed: 113, n_vehicles: 12, closing_speed_m_s: 130.0, vertical_sep_m: 80.0}
  G2:
    own_ship: {heading_deg: 45.0}
    target: {albedo: 0.7}
    scene: {visibility_km: 45.0, sun_elevation_deg: 70.0, n_roads: 80}
    encounter: {kind: ground-vehicles, seed: 114, n_vehicles: 6, closing_speed_m_s: 130.0, vertical_sep_m: 100.0}
  G3:
    own_ship: {heading_deg: 135.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 35.0, sun_elevation_deg: 70.0, n_roads: 80}
    encounter: {kind: ground-vehicles, seed: 115, n_vehicles: 6, closing_speed_m_s: 130.0, vertical_sep_m: 100.0}
  G4:
    own_ship: {heading_deg: 315.0}
    target: {albedo: 0.7}
    scene: {visibility_km: 35.0, sun_elevation_deg: 70.0, n_roads: 80}
    encounter: {kind: ground-vehicles, seed: 116, n_vehicles: 6, closing_speed_m_s: 130.0, vertical_sep_m: 100.0}
  M1:
    own_ship: {heading_deg: 45.0}
    target: {albedo: 0.12}
    scene: {visibility_km: 35.0, sun_elevation_deg: 55.0}
    encounter: {kind: multiple, seed: 117, closing_speed_m_s: 120.0, vertical_sep_m: 100.0, second_range_m: 2600.0, second_sep_m: 200.0}
