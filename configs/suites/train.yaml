# Training suite: same physics as paper.yaml, disjoint seeds (1001 and up), wider spread of geometry,
# light, visibility and target paint. Render: detector simulate --suite configs/suites/train.yaml --out runs/sim/train
defaults:
  camera: {width_px: 1280, height_px: 960, fps: 15.0}
encounters:
  train01:
    own_ship: {heading_deg: 199.5, agl_m: 857.0, roll_turb_deg: 1.0}
    target: {albedo: 0.3}
    scene: {visibility_km: 40.0, sun_elevation_deg: 60.0, sun_azimuth_deg: 280.0, cloud_cover: 0.0, illumination: 1.3}
    encounter: {kind: head-on, seed: 1001, closing_speed_m_s: 100.0, vertical_sep_m: 200.0, miss_distance_m: 200.0, miss_side: left, start_range_m: 4000.0}
  train02:
    own_ship: {heading_deg: 252.2, agl_m: 879.0, roll_turb_deg: 1.0}
    target: {albedo: 0.6}
    scene: {visibility_km: 20.0, sun_elevation_deg: 20.0, sun_azimuth_deg: 202.0, cloud_cover: 0.0, illumination: 1.3}
    encounter: {kind: head-on, seed: 1002, closing_speed_m_s: 100.0, vertical_sep_m: 60.0, miss_distance_m: 120.0, miss_side: right, start_range_m: 5000.0}
  train03:
    own_ship: {heading_deg: 156.0, agl_m: 906.0, roll_turb_deg: 3.0}
    target: {albedo: 0.6}
    scene: {visibility_km: 15.0, sun_elevation_deg: 45.0, sun_azimuth_deg: 125.0, cloud_cover: 0.2, illumination: 0.7}
    encounter: {kind: head-on, seed: 1003, closing_speed_m_s: 130.0, vertical_sep_m: 160.0, miss_distance_m: 15.0, miss_side: left, start_range_m: 4500.0}
  train04:
    own_ship: {heading_deg: 155.5, agl_m: 899.0, roll_turb_deg: 2.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 40.0, sun_elevation_deg: 60.0, sun_azimuth_deg: 355.0, cloud_cover: 0.0, illumination: 1.3}
    encounter: {kind: head-on, seed: 1004, closing_speed_m_s: 110.0, vertical_sep_m: 200.0, miss_distance_m: 0.0, miss_side: left, start_range_m: 4000.0}
  train05:
    own_ship: {heading_deg: 298.8, agl_m: 913.0, roll_turb_deg: 3.0}
    target: {albedo: 0.15}
    scene: {visibility_km: 20.0, sun_elevation_deg: 20.0, sun_azimuth_deg: 221.0, cloud_cover: 0.0, illumination: 1.3}
    encounter: {kind: head-on, seed: 1005, closing_speed_m_s: 100.0, vertical_sep_m: 60.0, miss_distance_m: 30.0, miss_side: right, start_range_m: 4000.0}
  train06:
    own_ship: {heading_deg: 240.7, agl_m: 900.0, roll_turb_deg: 1.0}
    target: {albedo: 0.8}
    scene: {visibility_km: 20.0, sun_elevation_deg: 20.0, sun_azimuth_deg: 259.0, cloud_cover: 0.5, illumination: 1.0}
    encounter: {kind: head-on, seed: 1006, closing_speed_m_s: 140.0, vertical_sep_m: 90.0, miss_distance_m: 50.0, miss_side: left, start_range_m: 5000.0}
  train07:
    own_ship: {heading_deg: 279.8, agl_m: 867.0, roll_turb_deg: 3.0}
    target: {albedo: 0.6}
    scene: {visibility_km: 15.0, sun_elevation_deg: 20.0, sun_azimuth_deg: 219.0, cloud_cover: 0.5, illumination: 1.0}
    encounter: {kind: head-on, seed: 1007, closing_speed_m_s: 120.0, vertical_sep_m: 200.0, miss_distance_m: 0.0, miss_side: left, start_range_m: 4000.0}
  train08:
    own_ship: {heading_deg: 288.1, agl_m: 896.0, roll_turb_deg: 2.0}
    target: {albedo: 0.3}
    scene: {visibility_km: 40.0, sun_elevation_deg: 75.0, sun_azimuth_deg: 119.0, cloud_cover: 0.0, illumination: 0.7}
    encounter: {kind: head-on, seed: 1008, closing_speed_m_s: 130.0, vertical_sep_m: 60.0, miss_distance_m: 200.0, miss_side: right, start_range_m: 4500.0}
  train09:
    own_ship: {heading_deg: 275.9, agl_m: 894.0, roll_turb_deg: 2.0}
    target: {albedo: 0.6}
    scene: {visibility_km: 15.0, sun_elevation_deg: 20.0, sun_azimuth_deg: 41.0, cloud_cover: 0.0, illumination: 0.7}
    encounter: {kind: head-on, seed: 1009, closing_speed_m_s: 120.0, vertical_sep_m: 75.0, miss_distance_m: 80.0, miss_side: left, start_range_m: 4000.0}
  train10:
    own_ship: {heading_deg: 167.6, agl_m: 871.0, roll_turb_deg: 3.0}
    target: {albedo: 0.06}
    scene: {visibility_km: 15.0, sun_elevation_deg: 30.0, sun_azimuth_deg: 320.0, cloud_cover: 0.5, illumination: 1.3}
    encounter: {kind: head-on, seed: 1010, closing_speed_m_s: 110.0, vertical_sep_m: 160.0, miss_distance_m: 0.0, miss_side: left, start_range_m: 5000.0}
  train11:
    own_ship: {heading_deg: 162.5, agl_m: 841.0, roll_turb_deg: 3.0}
    target: {albedo: 0.8}
    scene: {visibility_km: 20.0, sun_elevation_deg: 30.0, sun_azimuth_deg: 214.0, cloud_cover: 0.2, illumination: 1.0}
    encounter: {kind: head-on, seed: 1011, closing_speed_m_s: 100.0, vertical_sep_m: 160.0, miss_distance_m: 200.0, miss_side: left, start_range_m: 4000.0}
  train12:
    own_ship: {heading_deg: 42.1, agl_m: 849.0, roll_turb_deg: 2.0}
    target: {albedo: 0.8}
    scene: {visibility_km: 15.0, sun_elevation_deg: 30.0, sun_azimuth_deg: 157.0, cloud_cover: 0.0, illumination: 1.0}
    encounter: {kind: head-on, seed: 1012, closing_speed_m_s: 140.0, vertical_sep_m: 90.0, miss_distance_m: 50.0, miss_side: left, start_range_m: 4500.0}
  train13:
    own_ship: {heading_deg: 315.7, agl_m: 908.0, roll_turb_deg: 3.0}
    target: {albedo: 0.6}
    scene: {visibility_km: 50.0, sun_elevation_deg: 75.0, sun_azimuth_deg: 277.0, cloud_cover: 0.2, illumination: 1.0}
    encounter: {kind: head-on, seed: 1013, closing_speed_m_s: 140.0, vertical_sep_m: 90.0, miss_distance_m: 120.0, miss_side: left, start_range_m: 4000.0}
  train14:
    own_ship: {heading_deg: 54.3, agl_m: 825.0, roll_turb_deg: 2.0}
    target: {albedo: 0.3}
    scene: {visibility_km: 15.0, sun_elevation_deg: 75.0, sun_azimuth_deg: 312.0, cloud_cover: 0.5, illumination: 1.0}
    encounter: {kind: head-on, seed: 1014, closing_speed_m_s: 110.0, vertical_sep_m: 130.0, miss_distance_m: 15.0, miss_side: left, start_range_m: 5000.0}
  train15:
    own_ship: {heading_deg: 133.3, agl_m: 874.0, roll_turb_deg: 2.0}
    target: {albedo: 0.6}
    scene: {visibility_km: 20.0, sun_elevation_deg: 60.0, sun_azimuth_deg: 103.0, cloud_cover: 0.0, illumination: 0.7}
    encounter: {kind: stationary, seed: 1015, reverse: false, vertical_sep_m: 200.0, bearing_offset_deg: 0.0}
  train16:
    own_ship: {heading_deg: 319.7, agl_m: 890.0, roll_turb_deg: 2.0}
    target: {albedo: 0.3}
    scene: {visibility_km: 40.0, sun_elevation_deg: 20.0, sun_azimuth_deg: 223.0, cloud_cover: 0.0, illumination: 1.0}
    encounter: {kind: stationary, seed: 1016, reverse: true, vertical_sep_m: 200.0, bearing_offset_deg: 0.0}
  train17:
    own_ship: {heading_deg: 42.9, agl_m: 883.0, roll_turb_deg: 2.0}
    target: {albedo: 0.6}
    scene: {visibility_km: 30.0, sun_elevation_deg: 20.0, sun_azimuth_deg: 2.0, cloud_cover: 0.5, illumination: 0.7}
    encounter: {kind: stationary, seed: 1017, reverse: true, vertical_sep_m: 150.0, bearing_offset_deg: 1.0}
  train18:
    own_ship: {heading_deg: 126.9, agl_m: 870.0, roll_turb_deg: 1.0}
    target: {albedo: 0.15}
    scene: {visibility_km: 40.0, sun_elevation_deg: 20.0, sun_azimuth_deg: 199.0, cloud_cover: 0.2, illumination: 1.3}
    encounter: {kind: ground-vehicles, seed: 1018, closing_speed_m_s: 130.0, vertical_sep_m: 60.0, miss_distance_m: 80.0, miss_side: left, start_range_m: 4000.0, n_vehicles: 4}
  train19:
    own_ship: {heading_deg: 317.3, agl_m: 890.0, roll_turb_deg: 1.0}
    target: {albedo: 0.8}
    scene: {visibility_km: 25.0, sun_elevation_deg: 75.0, sun_azimuth_deg: 39.0, cloud_cover: 0.2, illumination: 1.3}
    encounter: {kind: ground-vehicles, seed: 1019, closing_speed_m_s: 100.0, vertical_sep_m: 60.0, miss_distance_m: 120.0, miss_side: left, start_range_m: 4000.0, n_vehicles: 4}
  train20:
    own_ship: {heading_deg: 253.1, agl_m: 880.0, roll_turb_deg: 1.0}
    target: {albedo: 0.3}
    scene: {visibility_km: 40.0, sun_elevation_deg: 20.0, sun_azimuth_deg: 302.0, cloud_cover: 0.0, illumination: 1.3}
    encounter: {kind: ground-vehicles, seed: 1020, closing_speed_m_s: 140.0, vertical_sep_m: 200.0, miss_distance_m: 30.0, miss_side: right, start_range_m: 4500.0, n_vehicles: 12}
  train21:
    own_ship: {heading_deg: 87.2, agl_m: 885.0, roll_turb_deg: 3.0}
    target: {albedo: 0.06}
    scene: {visibility_km: 15.0, sun_elevation_deg: 30.0, sun_azimuth_deg: 297.0, cloud_cover: 0.5, illumination: 1.0}
    encounter: {kind: ground-vehicles, seed: 1021, closing_speed_m_s: 120.0, vertical_sep_m: 130.0, miss_distance_m: 200.0, miss_side: right, start_range_m: 5000.0, n_vehicles: 4}
  # train25-train30: a second aircraft crossing the view (side-on, 600-3000 m away, 40-110 m/s), the aspect
  # the head-on encounters never show. Listed before train22 so that, with data.val_fraction 0.1, the
  # validation encounters stay train22-train24.
  train25:
    own_ship: {heading_deg: 12.0, agl_m: 860.0, roll_turb_deg: 2.0}
    target: {albedo: 0.3}
    scene: {visibility_km: 25.0, sun_elevation_deg: 40.0, sun_azimuth_deg: 150.0, cloud_cover: 0.2, illumination: 1.0}
    encounter: {kind: multiple, seed: 1025, closing_speed_m_s: 110.0, vertical_sep_m: 120.0, miss_distance_m: 50.0, miss_side: left, start_range_m: 4000.0, second_range_m: 900.0, second_speed_m_s: 50.0, second_sep_m: 60.0}
  train26:
    own_ship: {heading_deg: 205.0, agl_m: 890.0, roll_turb_deg: 1.0}
    target: {albedo: 0.8}
    scene: {visibility_km: 40.0, sun_elevation_deg: 60.0, sun_azimuth_deg: 20.0, cloud_cover: 0.0, illumination: 1.3}
    encounter: {kind: multiple, seed: 1026, closing_speed_m_s: 130.0, vertical_sep_m: 60.0, miss_distance_m: 120.0, miss_side: right, start_range_m: 4500.0, second_range_m: 1500.0, second_speed_m_s: 70.0, second_sep_m: 120.0}
  train27:
    own_ship: {heading_deg: 98.0, agl_m: 870.0, roll_turb_deg: 3.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 35.0, sun_elevation_deg: 55.0, sun_azimuth_deg: 240.0, cloud_cover: 0.0, illumination: 1.0}
    encounter: {kind: multiple, seed: 1027, closing_speed_m_s: 120.0, vertical_sep_m: 100.0, miss_distance_m: 0.0, miss_side: left, start_range_m: 4000.0, second_range_m: 2200.0, second_speed_m_s: 60.0, second_sep_m: 100.0}
  train28:
    own_ship: {heading_deg: 300.0, agl_m: 900.0, roll_turb_deg: 2.0}
    target: {albedo: 0.6}
    scene: {visibility_km: 50.0, sun_elevation_deg: 30.0, sun_azimuth_deg: 80.0, cloud_cover: 0.2, illumination: 0.7}
    encounter: {kind: multiple, seed: 1028, closing_speed_m_s: 100.0, vertical_sep_m: 160.0, miss_distance_m: 80.0, miss_side: right, start_range_m: 5000.0, second_range_m: 3000.0, second_speed_m_s: 90.0, second_sep_m: 200.0}
  train29:
    own_ship: {heading_deg: 160.0, agl_m: 850.0, roll_turb_deg: 1.0}
    target: {albedo: 0.15}
    scene: {visibility_km: 20.0, sun_elevation_deg: 20.0, sun_azimuth_deg: 190.0, cloud_cover: 0.5, illumination: 1.0}
    encounter: {kind: multiple, seed: 1029, closing_speed_m_s: 140.0, vertical_sep_m: 90.0, miss_distance_m: 30.0, miss_side: left, start_range_m: 4500.0, second_range_m: 1200.0, second_speed_m_s: 100.0, second_sep_m: 40.0}
  train30:
    own_ship: {heading_deg: 250.0, agl_m: 880.0, roll_turb_deg: 2.0}
    target: {albedo: 0.3}
    scene: {visibility_km: 30.0, sun_elevation_deg: 75.0, sun_azimuth_deg: 300.0, cloud_cover: 0.0, illumination: 1.3}
    encounter: {kind: multiple, seed: 1030, closing_speed_m_s: 110.0, vertical_sep_m: 200.0, miss_distance_m: 200.0, miss_side: right, start_range_m: 4000.0, second_range_m: 2600.0, second_speed_m_s: 45.0, second_sep_m: 250.0}
  train22:
    own_ship: {heading_deg: 316.9, agl_m: 881.0, roll_turb_deg: 1.0}
    target: {albedo: 0.1}
    scene: {visibility_km: 40.0, sun_elevation_deg: 30.0, sun_azimuth_deg: 337.0, cloud_cover: 0.5, illumination: 1.0}
    encounter: {kind: ground-vehicles, seed: 1022, closing_speed_m_s: 140.0, vertical_sep_m: 130.0, miss_distance_m: 80.0, miss_side: left, start_range_m: 4500.0, n_vehicles: 12}
  train23:
    own_ship: {heading_deg: 58.5, agl_m: 903.0, roll_turb_deg: 1.0}
    target: {albedo: 0.06}
    scene: {visibility_km: 40.0, sun_elevation_deg: 75.0, sun_azimuth_deg: 104.0, cloud_cover: 0.0, illumination: 1.0}
    encounter: {kind: multiple, seed: 1023, closing_speed_m_s: 100.0, vertical_sep_m: 130.0, miss_distance_m: 30.0, miss_side: right, start_range_m: 5000.0}
  train24:
    own_ship: {heading_deg: 330.9, agl_m: 847.0, roll_turb_deg: 2.0}
    target: {albedo: 0.6}
    scene: {visibility_km: 15.0, sun_elevation_deg: 60.0, sun_azimuth_deg: 27.0, cloud_cover: 0.5, illumination: 1.0}
    encounter: {kind: multiple, seed: 1024, closing_speed_m_s: 120.0, vertical_sep_m: 90.0, miss_distance_m: 200.0, miss_side: left, start_range_m: 4000.0}
