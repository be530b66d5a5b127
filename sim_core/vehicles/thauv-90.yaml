schema: glidestation.vehicle/1
name: thauv-90
title: Twin Hybrid AUV (THAUV), 90 mm aft elevators
description: >
  Twin buoyant hulls joined by a fixed wing, with a piston buoyancy engine in the forward section
  of each hull, two rotary rollers for roll, a left/right pair of thrusters and a pair of aft
  elevators (Case 01 of the THAUV elevator study: 90 mm wide, 350 mm total length). The stored
  paper text keeps the force model but none of its tables or plotted values, so every mass,
  dimension and coefficient below is estimated from the stated elevator geometry and a plausible
  twin-hull layout (see each source). The paper's vertical-plane model pitches the vehicle with the
  longitudinal travel of the pistons; here each piston is a moving mass sliding along x beside its
  buoyancy engine. The 135 mm and 180 mm variants (thauv-135, thauv-180) change only the elevator.
references:
  - id: thauv2025
    citation: "Study on the Effect of Elevators in the Vertical Plane on the Motion Performance of a Twin Hybrid Autonomous Underwater Vehicle by Simulation, J. Mar. Sci. Eng., 2025 (Yangtze Normal University, Korea Maritime & Ocean University, Sejong University)"
geometry:
  shape: twin_hull
  length_m: {value: 1.5, source: "estimated: hull length of the order of four elevator lengths (350 mm, THAUV elevator paper §4); not in the stored text"}
  diameter_m: {value: 0.2, source: "estimated: diameter of each buoyant hull; not in the stored text"}
  span_m: {value: 0.7, source: "estimated: hulls 0.5 m apart centre to centre plus one hull diameter; the 0.3 m gap between them is the fixed wing"}
hull:
  mass_kg: {value: 79.0, source: "estimated: displaced mass 88 kg less the two pistons (3 kg) and two rollers (6 kg)"}
  displaced_mass_kg: {value: 88.0, source: "estimated: two hulls 2 x 1025 x 0.85 x pi x 0.1^2 x 1.5 = 82.1 kg plus the 0.3 m x 0.5 m fixed wing (about 6 kg)"}
  reference_density_kgm3: {value: 1025.0, source: "estimated: seawater; the paper does not state a density"}
  cg_m: {value: [0.0, 0.0, 0.008], source: "estimated: heavy items low in the hulls; with the rollers the whole-vehicle CG is 9.9 mm below the CB, and pistons forward balance rollers aft in x"}
  inertia_kgm2: {value: [5.1, 12.2, 16.5], source: "estimated: 75 kg in two hulls at y = ±0.25 m spread along 1.5 m (0.8 x L^2/12) plus a 4 kg wing centred 0.35 m aft; about the CB"}
  compressibility_per_pa: {value: 0.0, source: "estimated: the paper's model treats the hulls as rigid"}
  hotel_power_w: {value: 8.0, source: "estimated: controller plus CTD, altimeter and communications of the THAUV sensor suite (§2), camera and DVL off"}
added_mass:
  matrix: {value: [6.0, 95.0, 140.0, 6.0, 19.0, 14.5], source: "estimated: THAUV elevator paper §3 takes M_f, J_f diagonal (D_f = 0); m_f2, m_f3 from rho pi r^2 L = 48 kg per hull, plus about 40 kg of heave for the fixed wing; m_f1 about 7 % of the mass; J_f1 from hull heave at ±0.25 m, J_f2 and J_f3 from 0.8 x rho pi r^2 L^3/12 per hull (plus the wing at 0.35 m aft in pitch)"}
hydrodynamics:
  model: lift_drag
  stall_angle_deg: {value: 20.0, source: "THAUV elevator paper §4: lift and moment linear in the CFD sweep of alpha to ±20°"}
  coefficients:
    K_L0: {value: 0.0, source: "estimated: symmetric wing section and hulls; the paper's K_L0 term (§4) has no value in the stored text"}
    K_L_alpha: {value: 195.0, source: "estimated: fixed wing 134 (0.15 m^2, hull end plates, effective aspect ratio 1.2, C_La = 1.74/rad) + hull crossflow 30 + 90 mm elevators 30 (C_La = 3.83/rad, wake factor 0.8, downwash factor 0.6), all x 0.5 x 1025 x area"}
    K_D0: {value: 7.0, source: "estimated: two hulls at C_D = 0.15 on 0.031 m^2 frontal area (4.8) + wing and elevator skin friction (1.1) + sensors and thrusters (1.1)"}
    K_D_alpha2: {value: 70.0, source: "estimated: induced drag K_La^2 / (0.5 rho pi b^2 e) = 60 with b = 0.7 m, e = 0.8, plus 10 for hull crossflow"}
    K_Y_beta: {value: -60.0, source: "estimated: viscous crossflow side force of the two hulls; no fin; not in the paper"}
    K_roll_beta: {value: 0.0, source: "estimated: flat wing without dihedral, hulls level with the CB; not in the paper"}
    K_M0: {value: 0.0, source: "estimated: symmetric section, so no moment at zero incidence; the paper's K_M0 (§4) has no value in the stored text"}
    K_M_alpha: {value: -153.5, source: "estimated: -(m_f3 - m_f1) - 0.10 m x K_L_alpha; the core adds the added-mass Munk moment (m_f3 - m_f1) u w, so the whole pitch slope is -19.5 N m/rad per (m/s)^2 (neutral point 0.10 m aft of the CB), as the linear moment of the paper's Fig. 9 and its stable glides (Figs. 13-18) need"}
    K_N_beta: {value: 110.0, source: "estimated: cancels the added-mass Munk yaw moment (m_f2 - m_f1 = 89) and leaves weak weathercock stability from the aft hull crossflow; the vehicle has no vertical fin"}
    K_p: {value: -20.0, source: "estimated: strip-theory roll damping of the 0.7 m lifting span, K_La b^2/12 per unit speed, referred to 0.5 m/s"}
    K_q: {value: -75.0, source: "estimated: tail (30 x 0.74^2), wing (134 x 0.35^2) and hull (30 x 0.4^2) lift at their pitch rates, 38 N m s/m, referred to 0.5 m/s"}
    K_r: {value: -20.0, source: "estimated: hull crossflow (60 x 0.4^2) and differential hull drag in yaw, referred to 0.5 m/s"}
moving_masses:
  - name: piston_left
    mass_kg: {value: 1.5, source: "estimated: piston, rod and nut of one buoyancy engine"}
    origin_m: {value: [0.55, -0.25, 0.0], source: "THAUV elevator paper §2: engines in the forward section of each hull; estimated 0.55 m ahead of the CB on the left hull axis"}
    translation:
      axis: {value: [1.0, 0.0, 0.0], source: "THAUV elevator paper eqs. (100)-(104): the piston is the movable mass, travelling along body x"}
      travel_m: {value: [-0.05, 0.05], source: "estimated: ±50 mm piston stroke"}
      trim_m: {value: 0.0, source: "estimated: mid-stroke; pistons forward balance rollers aft, so the CG is under the CB"}
      max_rate_mps: {value: 0.002, source: "estimated: lead-screw piston drive"}
      power_w: {value: 3.0, source: "estimated: small DC gear motor"}
  - name: piston_right
    mass_kg: {value: 1.5, source: "estimated: piston, rod and nut of one buoyancy engine"}
    origin_m: {value: [0.55, 0.25, 0.0], source: "THAUV elevator paper §2: engines in the forward section of each hull; estimated 0.55 m ahead of the CB on the right hull axis"}
    translation:
      axis: {value: [1.0, 0.0, 0.0], source: "THAUV elevator paper eqs. (100)-(104): the piston is the movable mass, travelling along body x"}
      travel_m: {value: [-0.05, 0.05], source: "estimated: ±50 mm piston stroke"}
      trim_m: {value: 0.0, source: "estimated: mid-stroke; pistons forward balance rollers aft, so the CG is under the CB"}
      max_rate_mps: {value: 0.002, source: "estimated: lead-screw piston drive"}
      power_w: {value: 3.0, source: "estimated: small DC gear motor"}
  - name: roller_left
    mass_kg: {value: 3.0, source: "estimated: eccentric battery roller"}
    origin_m: {value: [-0.275, -0.25, 0.0], source: "estimated: on the left hull axis, 0.275 m aft so that pistons (3 kg at +0.55 m) and rollers (6 kg) balance about the CB"}
    rotation:
      offset_m: {value: [0.0, 0.0, 0.04], source: "THAUV elevator paper §3: rotary rollers turn about the long axis; estimated 40 mm eccentricity below it"}
      travel_deg: {value: [-90.0, 90.0], source: "estimated"}
      max_rate_dps: {value: 10.0, source: "estimated"}
      power_w: {value: 3.0, source: "estimated: small DC gear motor"}
  - name: roller_right
    mass_kg: {value: 3.0, source: "estimated: eccentric battery roller"}
    origin_m: {value: [-0.275, 0.25, 0.0], source: "estimated: on the right hull axis, 0.275 m aft so that pistons (3 kg at +0.55 m) and rollers (6 kg) balance about the CB"}
    rotation:
      offset_m: {value: [0.0, 0.0, 0.04], source: "THAUV elevator paper §3: rotary rollers turn about the long axis; estimated 40 mm eccentricity below it"}
      travel_deg: {value: [-90.0, 90.0], source: "estimated"}
      max_rate_dps: {value: 10.0, source: "estimated"}
      power_w: {value: 3.0, source: "estimated: small DC gear motor"}
buoyancy_engines:
  - name: engine_left
    kind: displacement
    position_m: {value: [0.55, -0.25, 0.0], source: "THAUV elevator paper §2: sealed compartment in the forward section of the left hull; estimated 0.55 m ahead of the CB"}
    range: {value: [-0.0005, 0.0005], source: "estimated: ±0.5 L per engine, ±1.0 kg of net buoyancy for the pair"}
    neutral_level: {value: 0.0, source: "estimated: the hull displaced mass is the vehicle mass with the pistons at mid-stroke"}
    rate:
      model: constant
      up: {value: 5.0e-6, source: "estimated: 5 cc/s piston pump"}
      down: {value: 5.0e-6, source: "estimated: 5 cc/s piston pump"}
    resolution: {value: 1.0e-6, source: "estimated: 1 cc"}
    efficiency: {value: 0.5, source: "estimated: screw and motor"}
    move_power_w: {value: 10.0, source: "estimated: piston drive at shallow depth"}
  - name: engine_right
    kind: displacement
    position_m: {value: [0.55, 0.25, 0.0], source: "THAUV elevator paper §2: sealed compartment in the forward section of the right hull; estimated 0.55 m ahead of the CB"}
    range: {value: [-0.0005, 0.0005], source: "estimated: ±0.5 L per engine, ±1.0 kg of net buoyancy for the pair"}
    neutral_level: {value: 0.0, source: "estimated: the hull displaced mass is the vehicle mass with the pistons at mid-stroke"}
    rate:
      model: constant
      up: {value: 5.0e-6, source: "estimated: 5 cc/s piston pump"}
      down: {value: 5.0e-6, source: "estimated: 5 cc/s piston pump"}
    resolution: {value: 1.0e-6, source: "estimated: 1 cc"}
    efficiency: {value: 0.5, source: "estimated: screw and motor"}
    move_power_w: {value: 10.0, source: "estimated: piston drive at shallow depth"}
thrusters:
  - name: thruster_left
    position_m: {value: [-0.8, -0.25, 0.0], source: "THAUV elevator paper eq. (67): left thrust F_tl at lateral arm l; estimated at the stern of the left hull, l = 0.25 m"}
    direction: {value: [1.0, 0.0, 0.0], source: "THAUV elevator paper eq. (62): thrust along body x"}
    thrust_n: {value: [0.0, 10.0], source: "estimated: small AUV thruster"}
    time_constant_s: {value: 0.5, source: "estimated"}
    torque_per_thrust_m: {value: -0.01, source: "estimated: counter-rotating pair, 0.01 N m per N"}
    disk_diameter_m: {value: 0.1, source: "estimated"}
    efficiency: {value: 0.4, source: "estimated: propeller and motor"}
  - name: thruster_right
    position_m: {value: [-0.8, 0.25, 0.0], source: "THAUV elevator paper eq. (67): right thrust F_tr at lateral arm l; estimated at the stern of the right hull, l = 0.25 m"}
    direction: {value: [1.0, 0.0, 0.0], source: "THAUV elevator paper eq. (62): thrust along body x"}
    thrust_n: {value: [0.0, 10.0], source: "estimated: small AUV thruster"}
    time_constant_s: {value: 0.5, source: "estimated"}
    torque_per_thrust_m: {value: 0.01, source: "estimated: counter-rotating pair, 0.01 N m per N"}
    disk_diameter_m: {value: 0.1, source: "estimated"}
    efficiency: {value: 0.4, source: "estimated: propeller and motor"}
control_surfaces:
  - name: elevators
    kind: elevator
    travel_deg: {value: [-20.0, 20.0], source: "THAUV elevator paper §4: CFD deflection sweep -20° to +20°"}
    max_rate_dps: {value: 10.0, source: "estimated: servo"}
    coefficients:
      lift: {value: 49.5, source: "estimated: Case 01 (90 mm x 350 mm, THAUV elevator paper §4): 0.8 x 0.5 x 1025 x 0.0315 m^2 x 3.83/rad (lifting line, aspect ratio 3.89; 0.8 for the fixed-wing wake)"}
      drag: {value: 4.0, source: "estimated: induced drag linearised at 10° (C_La^2 x 0.175 / (pi AR 0.8) = 0.26/rad) plus 0.05/rad profile drag, same area and wake factor as the lift"}
      side: {value: 0.0, source: "estimated: horizontal surfaces"}
      roll: {value: 0.0, source: "estimated: both elevators move together"}
      pitch: {value: -36.8, source: "estimated: -lift x arm, arm 0.7425 m from the CB to the elevator quarter chord (leading edge 0.72 m aft + width/4); positive deflection (trailing edge down) pitches nose down, as in the dive (THAUV elevator paper §2, §4)"}
      yaw: {value: 0.0, source: "estimated: both elevators move together"}
battery:
  capacity_j: {value: 7.2e6, source: "estimated: 2 kWh, room for it in two hulls"}
limits:
  max_depth_m: {value: 200.0, source: "estimated"}
  glide_speed_mps: {value: [0.2, 0.8], source: "estimated"}
  propelled_speed_mps: {value: [0.5, 1.5], source: "estimated: two 10 N thrusters against K_D0 = 7"}
control:
  period_s: {value: 1.0, source: "estimated: a 1 s cycle for depth keeping on the elevators and the spirals of the four-stage mission (seed 002)"}
  physics_dt_s: {value: 0.1, source: "estimated: the elevators' and thrusters' fast response at cruise speed"}
  pitch_kp: {value: 0.5, source: "estimated: the controller's normalised pitch gains (1 = the steady glide's own dx/dθ), tuned in simulation on the reference missions"}
  pitch_ki: {value: 0.02, source: "estimated: as pitch_kp"}
  pitch_kd: {value: 4.0, source: "estimated: as pitch_kp; damps the pitch swing at inflections"}
  speed_rate_per_s: {value: 0.2, source: "estimated: propelled speed errors close in about 5 s"}
headline: >
  Paper: with the same buoyancy and elevator deflection, the wider elevator gives the larger pitch,
  glide speed and depth; doubling the deflection raises all three. Model (net buoyancy -0.5 kg):
  at +10° the 90/135/180 mm elevators glide at 0.594/0.601/0.604 m/s and -33.7/-36.3/-38.0°; at
  +20° the wider elevator is still steeper but its extra drag makes it slightly slower. At zero
  deflection the three variants glide identically, since the elevators' area enters only through
  the deflection terms (the paper calls the zero-deflection CFD differences insignificant).
