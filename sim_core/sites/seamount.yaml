# A seamount on a 2000 m abyssal plain: altitude-keeping yo-yos and seabed avoidance demos.
name: seamount
description: a 1500 m high, 4 km wide Gaussian seamount rising to 500 m from a 2000 m plain
source: "synthetic: Gaussian mound; uniform 0.1 m/s eastward current, estimated"
seabed:
  shape: seamount
  north_m: {start: -15000, stop: 15000, count: 61}
  east_m: {start: -15000, stop: 15000, count: 61}
  plain_depth_m: 2000
  summit_depth_m: 500
  radius_m: 4000
environment:
  density: {model: teos10, depth_m: [0, 2000], practical_salinity: [35.0, 34.9],
            temperature_c: [16.0, 2.5], latitude_deg: 30.0}
  current:
    velocity_ned_mps: [[[0.0, 0.1, 0.0]]]
