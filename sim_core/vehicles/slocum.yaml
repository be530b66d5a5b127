schema: glidestation.vehicle/1
name: slocum
title: Slocum Electric glider (Leonard–Graver model)
description: >
  The classic buoyancy-driven glider model of Leonard and Graver with the parameters commonly
  published from Graver's 2005 thesis: a 40 kg hull, a 9 kg movable battery mass 5 cm below the
  centre of buoyancy and a variable ballast mass at the centre of buoyancy. Lateral terms are not
  in the source and are estimated (see each number).
references:
  - id: graver2005
    citation: "J. G. Graver, Underwater Gliders: Dynamics, Control and Design, PhD thesis, Princeton University, 2005"
  - id: leonard-graver2001
    citation: "N. E. Leonard and J. G. Graver, Model-based feedback control of autonomous underwater gliders, IEEE J. Oceanic Eng. 26(4), 2001"
geometry:
  shape: torpedo
  length_m: {value: 1.5, source: "Slocum Electric hull length (manufacturer data), for display"}
  diameter_m: {value: 0.213, source: "Slocum Electric hull diameter (manufacturer data), for display"}
  span_m: {value: 1.0, source: "Slocum Electric wing span (manufacturer data), for display"}
hull:
  mass_kg: {value: 40.0, source: "graver2005: hull mass m_h = 40 kg"}
  displaced_mass_kg: {value: 50.0, source: "graver2005: displaced fluid mass m = 50 kg"}
  reference_density_kgm3: {value: 1025.0, source: "estimated: standard seawater density for the displaced mass"}
  cg_m: {value: [0.0, 0.0, 0.0], source: "graver2005: uniformly distributed hull mass, centred at the CB"}
  inertia_kgm2: {value: [4.0, 12.0, 11.0], source: "graver2005: J = diag(4, 12, 11) kg m^2; taken as hull + added inertia, so the added inertia below is zero"}
  compressibility_per_pa: {value: 0.0, source: "graver2005: the model treats the hull as incompressible"}
  hotel_power_w: {value: 1.0, source: "estimated: Slocum Electric hotel load without science sensors, about 1 W"}
added_mass:
  matrix: {value: [5.0, 60.0, 70.0, 0.0, 0.0, 0.0], source: "graver2005: m_f1, m_f2, m_f3 = 5, 60, 70 kg; added inertia folded into J"}
hydrodynamics:
  model: lift_drag
  stall_angle_deg: {value: 20.0, source: "estimated: linear lift range of a low-aspect-ratio wing on a slender body"}
  coefficients:
    K_L0: {value: 0.0, source: "graver2005: K_L0 = 0"}
    K_L_alpha: {value: 132.5, source: "graver2005: K_L = 132.5 N/(m/s)^2/rad"}
    K_D0: {value: 2.15, source: "graver2005: K_D0 = 2.15 N/(m/s)^2"}
    K_D_alpha2: {value: 25.0, source: "graver2005: K_D = 25 N/(m/s)^2/rad^2"}
    K_Y_beta: {value: -20.0, source: "estimated: side-force magnitude 20 used in 3-D extensions of Graver's model, sign opposing sideslip"}
    K_roll_beta: {value: -60.0, source: "estimated: roll-from-sideslip magnitude 60 used in 3-D extensions of Graver's model, sign of a dorsal fin above the CB"}
    K_M0: {value: 0.0, source: "graver2005: K_M0 = 0"}
    K_M_alpha: {value: -100.0, source: "graver2005: K_M = -100 N m/(m/s)^2/rad"}
    K_N_beta: {value: 100.0, source: "estimated: yaw-stiffness magnitude 100 used in 3-D extensions of Graver's model, weathercock-stable sign"}
    K_p: {value: -20.0, source: "estimated: roll damping of the order of the pitch damping"}
    K_q: {value: -50.0, source: "graver2005: pitch damping K_Omega2 = -50 N m s/(m/s)^2"}
    K_r: {value: -20.0, source: "estimated: yaw damping of the order of the pitch damping"}
moving_masses:
  - name: battery
    mass_kg: {value: 9.0, source: "graver2005: movable mass m_bar = 9 kg"}
    origin_m: {value: [0.0, 0.0, 0.0], source: "graver2005: the pack slides along the body x axis through the CB"}
    translation:
      axis: {value: [1.0, 0.0, 0.0], source: "graver2005: the movable mass slides along the body x axis"}
      travel_m: {value: [-0.1, 0.1], source: "estimated: ±10 cm, more than the ±4 cm steady glides need"}
      trim_m: {value: 0.0, source: "graver2005: level trim with the mass under the CB"}
      max_rate_mps: {value: 0.005, source: "estimated: Slocum pitch motor moves the pack a few mm per second"}
      power_w: {value: 2.0, source: "estimated: small DC gear motor"}
    rotation:
      offset_m: {value: [0.0, 0.0, 0.05], source: "graver2005: r_P3 = 0.05 m below the CB; rotating the pack about x swings it sideways"}
      travel_deg: {value: [-60.0, 60.0], source: "estimated: roll mechanism travel of a rotating battery pack"}
      max_rate_dps: {value: 10.0, source: "estimated"}
      power_w: {value: 2.0, source: "estimated: small DC gear motor"}
buoyancy_engines:
  - name: ballast
    kind: ballast
    position_m: {value: [0.0, 0.0, 0.0], source: "graver2005: variable ballast mass m_b at the CB"}
    range: {value: [0.75, 1.25], source: "estimated: ±0.25 kg about neutral, the 500 cc class of the Slocum 200 m pump"}
    neutral_level: {value: 1.0, source: "graver2005: m_h + m_bar + m_b = m = 50 kg at neutral"}
    rate:
      model: constant
      up: {value: 0.004, source: "estimated: Slocum 200 m pump moves about 4 cc/s"}
      down: {value: 0.004, source: "estimated: Slocum 200 m pump moves about 4 cc/s"}
    resolution: {value: 0.0005, source: "estimated: 0.5 cc pump resolution"}
    efficiency: {value: 0.5, source: "estimated: pump and motor"}
    move_power_w: {value: 5.0, source: "estimated: pump motor at shallow depth"}
battery:
  capacity_j: {value: 3.6e6, source: "estimated: 1 kWh, order of a Slocum alkaline pack"}
limits:
  max_depth_m: {value: 200.0, source: "estimated: Slocum Electric 200 m rating"}
  glide_speed_mps: {value: [0.2, 0.45], source: "estimated: typical Slocum horizontal speed"}
control:
  period_s: {value: 4.0, source: "estimated: the Slocum's 4 s behaviour/control cycle"}
  physics_dt_s: {value: 0.5, source: "estimated: well inside the pitch mode's ~6 s time scale; the drives' servo poles keep RK4 stable to 0.56 s, and the reference route flies the same at half the step (tests/test_mission_slocum.py)"}
  pitch_kp: {value: 0.3, source: "estimated: tuned in simulation on the reference route at the 4 s cycle"}
  pitch_ki: {value: 0.01, source: "estimated: tuned in simulation on the reference route at the 4 s cycle"}
  pitch_kd: {value: 0.0, source: "estimated: tuned in simulation on the reference route at the 4 s cycle"}
  speed_rate_per_s: {value: 0.2, source: "estimated: unused, the Slocum has no thruster"}
headline: Steady glides between 20° and 40° at 0.2–0.5 m/s; the solver and simulation agree.
