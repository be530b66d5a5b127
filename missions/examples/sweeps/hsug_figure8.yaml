# HSUG paper, Fig. 8: horizontal and vertical speed of the high-speed glider against pitch for a
# buoyancy of 1 % to 7 % of its volume. The paper's 7 % is its 3 L design buoyancy, so 1 % is
# 0.43 L (of the 42.9 L the paper's percentages imply); signed negative: diving.
#   glidestation sweep missions/examples/sweeps/hsug_figure8.yaml --out figures/
schema: glidestation.sweep/1
name: hsug-figure-8
title: "HSUG steady dives: speed against pitch, buoyancy 1-7 % of volume (HSUG paper Fig. 8)"
evaluate: steady_glide
vehicle: hsug
grid:
  buoyancy_volume_l: [-0.43, -0.86, -1.29, -1.71, -2.14, -2.57, -3.0]
  pitch_deg: [-10, -15, -20, -25, -30, -35, -40, -45, -50, -55, -60]
outputs: [horizontal_speed_mps, vertical_speed_mps, speed_mps, glide_angle_deg]
plots:
  - file: hsug_figure8.png
    x: pitch_deg
    y: [horizontal_speed_mps, vertical_speed_mps]
    series: buoyancy_volume_l
    labels:
      pitch_deg: "pitch (deg)"
      horizontal_speed_mps: "horizontal speed (m/s)"
      vertical_speed_mps: "vertical speed (m/s, + up)"
      buoyancy_volume_l: "buoyancy (L)"
