# Spiral radius against the rotation of the moving mass, for the HSUG, whose battery pack turns
# eccentrically about the hull axis (HSUG paper eqs. 3-6), diving at 20 deg pitch.
#   glidestation sweep missions/examples/sweeps/hsug_spiral_radius.yaml --out figures/
schema: glidestation.sweep/1
name: hsug-spiral-radius
title: "HSUG steady spirals: turning radius against moving-mass rotation"
evaluate: steady_spiral
vehicle: hsug
fixed:
  pitch_deg: -20
grid:
  net_buoyancy_kg: [-1.025, -2.05, -3.075]
  moving_mass_roll_deg: [5, 10, 15, 20, 30, 40, 50, 60, 70, 80, 90]
outputs: [turn_radius_m, roll_deg, speed_mps, glide_angle_deg]
plots:
  - file: hsug_spiral_radius.png
    x: moving_mass_roll_deg
    y: [turn_radius_m, roll_deg]
    series: net_buoyancy_kg
    labels:
      moving_mass_roll_deg: "moving-mass rotation (deg)"
      turn_radius_m: "turning radius (m)"
      roll_deg: "roll (deg)"
      net_buoyancy_kg: "net buoyancy (kg)"
