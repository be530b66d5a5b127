# Perturbations for an ensemble of missions/examples/slocum_route.yaml: how sure is the arrival?
#   glidestation ensemble missions/examples/slocum_route.yaml --members 50 \
#       --perturbations missions/examples/ensembles/slocum_route_uncertainty.yaml --out ens/
current:
  scale: {dist: normal, mean: 1.0, std: 0.3, low: 0.0}
  direction_deg: {dist: normal, mean: 0.0, std: 20.0}
  layer_noise_mps: 0.02
vehicle:
  drag_scale: {dist: normal, mean: 1.0, std: 0.05, low: 0.8, high: 1.2}
  lift_scale: {dist: normal, mean: 1.0, std: 0.05, low: 0.8, high: 1.2}
  mass_kg: {dist: normal, mean: 0.0, std: 0.01}
  buoyancy_rate_scale: {dist: uniform, low: 0.8, high: 1.1}
start:
  north_m: {dist: normal, std: 20.0}
  east_m: {dist: normal, std: 20.0}
  heading_deg: {dist: uniform, low: -180.0, high: 180.0}
faults:
  - {kind: leak, probability: 0.02, t_s: {dist: uniform, low: 0.0, high: 20000.0}}
