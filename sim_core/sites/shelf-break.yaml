# A continental shelf break for yo-yo and route demos: 80 m shelf, 1200 m slope foot, a layered
# along-slope current. Synthetic: no survey behind it.
name: shelf-break
description: 80 m shelf dropping to 1200 m across a 3 km wide break to the east; layered current
source: "synthetic: tanh profile across east; the current is a typical slope jet, estimated"
seabed:
  shape: shelf_slope
  north_m: {start: -20000, stop: 20000, count: 41}
  east_m: {start: -10000, stop: 30000, count: 81}
  shelf_depth_m: 80
  deep_depth_m: 1200
  break_east_m: 5000
  width_m: 3000
environment:
  density:
    model: teos10
    depth_m: [0, 50, 200, 1000, 1200]
    practical_salinity: [35.0, 35.1, 35.3, 34.9, 34.9]
    temperature_c: [18.0, 15.0, 11.0, 5.0, 4.5]
    latitude_deg: 42.0
  current:
    depths_m: [0, 100, 500, 1200]
    velocity_ned_mps: [[[0.20, 0.02, 0.0], [0.12, 0.01, 0.0], [0.05, 0.0, 0.0], [0.0, 0.0, 0.0]]]
