# A sheltered coastal basin for docking demos: gentle slope from 20 m to 60 m, weak tidal flow.
name: dock-basin
description: basin sloping from 20 m (south) to 60 m (north) over 4 km, weak tidal current
source: "synthetic: planar slope; a 0.05 m/s current reversing over a 12.42 h M2 tide, estimated"
seabed:
  shape: plane
  north_m: {start: -2000, stop: 2000, count: 21}
  east_m: {start: -2000, stop: 2000, count: 21}
  depth_at_origin_m: 40
  slope_north: 0.01
  slope_east: 0.0
environment:
  density: {model: constant, density_kgm3: 1024.0}
  current:
    times_s: [0, 11178, 22356, 33534, 44712]
    velocity_ned_mps: [[[0.05, 0.0, 0.0]], [[0.0, 0.0, 0.0]], [[-0.05, 0.0, 0.0]],
                       [[0.0, 0.0, 0.0]], [[0.05, 0.0, 0.0]]]
