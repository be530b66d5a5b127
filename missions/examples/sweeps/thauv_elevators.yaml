# THAUV paper (effect of elevators), Figs. 13-18: glide speed, pitch and depth of a glide for
# the three elevator widths (90, 135, 180 mm) at zero and at non-zero elevator deflection.
# Each point flies 240 s from rest at the surface on a fixed buoyancy with the elevator held.
#   glidestation sweep missions/examples/sweeps/thauv_elevators.yaml --out figures/
schema: glidestation.sweep/1
name: thauv-elevators
title: "THAUV glide after 240 s: elevator width and deflection (THAUV paper Figs. 13-18)"
evaluate: simulate
fixed:
  net_buoyancy_kg: -0.5
  duration_s: 240
  water_density_kgm3: 1025
grid:
  elevator_deg: [0, 5, 10]
  vehicle: [thauv-90, thauv-135, thauv-180]
outputs: [speed_mps, pitch_deg, depth_m, glide_angle_deg]
plots:
  - file: thauv_elevators.png
    x: vehicle
    y: [speed_mps, pitch_deg, depth_m]
    series: elevator_deg
    labels:
      vehicle: "elevator width (preset)"
      speed_mps: "glide speed (m/s)"
      pitch_deg: "pitch (deg)"
      depth_m: "depth after 240 s (m)"
      elevator_deg: "elevator (deg)"
