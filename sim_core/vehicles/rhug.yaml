schema: glidestation.vehicle/1
name: rhug
title: Ray-type hybrid underwater glider with a dual-buoyancy engine (RHUG, KMOU/KIOST)
description: >
  A flat-fish (ray) hull carrying two piston buoyancy engines (left and right), a 1.5 kg moving
  mass for pitch and two rear thrusters for heading. The vertical-plane hydrodynamics are the
  paper's CFD derivatives (Table 2) as printed, made dimensional with ½ρL^n and an assumed
  reference length of 1.2 m. The paper's specification table did not survive, so mass, size,
  volume, inertia, centre of gravity, piston bore, actuator rates and travel, and all lateral,
  yaw and roll terms are estimates (each source says how). Piston level = bore area × stroke:
  with the estimated 60 mm bore one engine moves 2.827e-6 m^3 per mm, so ±60 mm on both engines
  gives ±339 cm^3, a net buoyancy of ±0.348 kg at 1025 kg/m^3, and −45 mm gives −0.261 kg.
references:
  - id: rhug2020
    citation: "N.-D. Nguyen, H.-S. Choi, S.-W. Lee, W.-H. Hsieh, S.-K. Jeong, D.-H. Ji, Dynamic Modelling and Experimental Results of a Ray-Type Hybrid Underwater Glider with a Dual-buoyancy Engine (accepted 2020)"
geometry:
  shape: ray
  length_m: {value: 1.2, source: "estimated: not in the surviving text (Table 1 lost); a flat-fish hull long enough for two buoyancy-engine blocks, the mass-shifter block and three battery places (RHUG paper, Sec. II.1, Fig. 1)"}
  diameter_m: {value: 0.2, source: "estimated: maximum thickness of the centre body of the ray hull, for display"}
  span_m: {value: 1.0, source: "estimated: ray planform slightly narrower than long, for display"}
hull:
  mass_kg: {value: 58.5, source: "estimated: displaced mass minus the 1.5 kg moving mass, so the vehicle is neutral with both pistons at 0 mm"}
  displaced_mass_kg: {value: 60.0, source: "estimated: elliptic 1.2 m x 1.0 m planform (0.94 m^2) at a mean thickness of about 6 cm (0.2 m centre body thinning to the wing edges), 0.0585 m^3"}
  reference_density_kgm3: {value: 1025.0, source: "estimated: seawater of the sea trial (RHUG paper, Sec. III)"}
  cg_m: {value: [0.0, 0.0, 0.017949], source: "estimated: puts the whole-vehicle CG 18 mm below the CB with the moving mass at trim, about the least that keeps the +10 deg, +60 mm climb of Sec. III stable against Table 2's nose-up M_uu (below about 16 mm that climb slowly diverges in speed and pitch)"}
  inertia_kgm2: {value: [3.04, 4.33, 7.14], source: "estimated: solid ellipsoid of the 58.5 kg hull with semi-axes 0.6 m (x), 0.5 m (y), 0.1 m (z), I = m(b^2+c^2)/5 etc."}
  compressibility_per_pa: {value: 0.0, source: "estimated: not given; the paper's model treats the hull as rigid"}
  hotel_power_w: {value: 3.0, source: "estimated: control board, AHRS and BLDC/DC motor drivers idle"}
added_mass:
  # dimensional value = -coefficient x ½ρL^n with ρ = 1025 kg/m^3, L = 1.2 m (½ρ = 512.5):
  #   m11 = 0.003013 x 512.5 x 1.2^3 = 2.668 kg        (X_udot, L^3)
  #   m33 = 0.011836 x 512.5 x 1.2^3 = 10.48 kg        (Z_wdot, L^3)
  #   m55 = 0.003823 x 512.5 x 1.2^5 = 4.875 kg m^2    (M_qdot, L^5)
  #   m35 = m53 = 0.004774 x 512.5 x 1.2^4 = 5.073 kg m  (Z_qdot, L^4)
  # M_wdot (-0.022352, i.e. 23.75 kg m) is not used: M_A must be symmetric (potential-flow added
  # mass is, Z_qdot = M_wdot), and 23.75^2 > m33 x m55 = 51.1 would make M_A indefinite
  # (negative kinetic energy), so the smaller Z_qdot entry is used for both off-diagonals.
  matrix:
    value:
      - [2.668, 0.0, 0.0, 0.0, 0.0, 0.0]
      - [0.0, 2.668, 0.0, 0.0, 0.0, 0.0]
      - [0.0, 0.0, 10.48, 0.0, 5.073, 0.0]
      - [0.0, 0.0, 0.0, 2.821, 0.0, 0.0]
      - [0.0, 0.0, 5.073, 0.0, 4.875, 0.0]
      - [0.0, 0.0, 0.0, 0.0, 0.0, 0.25]
    source: "RHUG paper, Table 2: X_udot = -0.003013, Z_wdot = -0.011836, Z_qdot = -0.004774, M_qdot = -0.003823 times ½ρL^n (L = 1.2 m, estimated), Z_qdot used for both heave-pitch entries (see comment); estimated: sway m22 = m11 (edge-on like surge for a near-round planform), roll m44 = m55 x (span/length)^3, yaw m66 = 0.25 kg m^2 (edge-on rotation of a thin body, small)"
hydrodynamics:
  model: derivatives
  dimensionless: true
  reference_length_m: {value: 1.2, source: "estimated: the paper does not state its reference; taken as the estimated hull length (SNAME ½ρL^n non-dimensionalisation)"}
  coefficients:
    X_uu: {value: -0.001812, source: "RHUG paper, Table 2"}
    X_ww: {value: 0.02244, source: "RHUG paper, Table 2"}
    X_qq: {value: -0.00292, source: "RHUG paper, Table 2"}
    X_wq: {value: -0.043862, source: "RHUG paper, Table 2 (printed X_wa)"}
    Z_uu: {value: 0.019815, source: "RHUG paper, Table 2"}
    Z_w: {value: -0.484655, source: "RHUG paper, Table 2"}
    Z_q: {value: -0.087055, source: "RHUG paper, Table 2"}
    Z_w|w|: {value: -0.584865, source: "RHUG paper, Table 2"}
    M_uu: {value: 0.002994, source: "RHUG paper, Table 2"}
    M_w: {value: 0.024439, source: "RHUG paper, Table 2"}
    M_q: {value: -0.04598, source: "RHUG paper, Table 2"}
    M_w|w|: {value: -0.213197, source: "RHUG paper, Table 2"}
    M_q|q|: {value: -0.19927, source: "RHUG paper, Table 2"}
    Y_v: {value: -0.1, source: "estimated: not in the paper (vertical plane only); Z_w scaled by the side-to-plan projected area of the hull, about 0.2"}
    Y_v|v|: {value: -0.12, source: "estimated: Z_w|w| scaled by the same area ratio, 0.2"}
    N_v: {value: 0.01, source: "estimated: side force of the rear thruster pods and trailing edge acting 0.1 L aft of the CB, weathercock-stable sign"}
    N_r: {value: -0.01, source: "estimated: M_q scaled by the side-to-plan area ratio, 0.2"}
    N_r|r|: {value: -0.04, source: "estimated: M_q|q| scaled by the side-to-plan area ratio, 0.2"}
    K_p: {value: -0.02, source: "estimated: M_q scaled by (span/length)^4 for the wing rolling about x"}
    K_p|p|: {value: -0.08, source: "estimated: M_q|q| scaled by (span/length)^5"}
moving_masses:
  - name: shifter
    mass_kg: {value: 1.5, source: "RHUG paper, Sec. II.3: the CG is moved by a 1.5 kg moving mass"}
    origin_m: {value: [0.0, 0.0, 0.02], source: "estimated: mass-shifter rail in the middle block (Sec. II.1), 2 cm below the CB"}
    translation:
      axis: {value: [1.0, 0.0, 0.0], source: "RHUG paper, Sec. II.3-4: the mass shifts fore and aft to pitch the vehicle"}
      travel_m: {value: [-0.1, 0.3], source: "estimated: not given; Table 2's nose-up M_uu makes dives need the mass far forward (0.245 m for the -10 deg, -60 mm dive of Sec. III; 0.206 m holds the -16 deg tank pitch of Sec. II.4 at rest), so the rail reaches 0.3 m forward and 0.1 m aft"}
      trim_m: {value: 0.0, source: "RHUG paper, Sec. III: moving mass at 0 mm at the surface with zero pitch"}
      max_rate_mps: {value: 0.01, source: "estimated: DC-motor lead-screw mass shifter (Sec. II.4), about 10 mm/s"}
      power_w: {value: 3.0, source: "estimated: small DC gear motor"}
buoyancy_engines:
  - name: piston_left
    kind: displacement
    position_m: {value: [0.0, -0.3, 0.0], source: "estimated: left buoyancy-engine block beside the middle block (RHUG paper, Fig. 1, Fig. 5)"}
    range: {value: [-1.69646e-4, 1.69646e-4], source: "RHUG paper, Sec. III: piston stroke -60 to +60 mm; estimated bore 60 mm (area 2.8274e-3 m^2): a cylinder that fits the 0.2 m centre body, giving ±170 cm^3 per engine and ±339 cm^3 together, in keeping with the paper's aim of a larger buoyancy capacity than torpedo gliders (Abstract)"}
    neutral_level: {value: 0.0, source: "RHUG paper, Sec. III: pistons at 0 mm at the surface, vehicle neutral"}
    rate:
      model: constant
      up: {value: 8.4823e-6, source: "estimated: BLDC lead-screw piston at 3 mm/s times the 60 mm bore area"}
      down: {value: 8.4823e-6, source: "estimated: BLDC lead-screw piston at 3 mm/s times the 60 mm bore area"}
    resolution: {value: 2.8e-7, source: "estimated: 0.1 mm of piston position"}
    efficiency: {value: 0.5, source: "estimated: BLDC motor and lead screw"}
    move_power_w: {value: 10.0, source: "estimated: BLDC motor at shallow depth"}
  - name: piston_right
    kind: displacement
    position_m: {value: [0.0, 0.3, 0.0], source: "estimated: right buoyancy-engine block beside the middle block (RHUG paper, Fig. 1, Fig. 5)"}
    range: {value: [-1.69646e-4, 1.69646e-4], source: "RHUG paper, Sec. III: piston stroke -60 to +60 mm; estimated bore 60 mm (area 2.8274e-3 m^2), as the left engine"}
    neutral_level: {value: 0.0, source: "RHUG paper, Sec. III: pistons at 0 mm at the surface, vehicle neutral"}
    rate:
      model: constant
      up: {value: 8.4823e-6, source: "estimated: BLDC lead-screw piston at 3 mm/s times the 60 mm bore area"}
      down: {value: 8.4823e-6, source: "estimated: BLDC lead-screw piston at 3 mm/s times the 60 mm bore area"}
    resolution: {value: 2.8e-7, source: "estimated: 0.1 mm of piston position"}
    efficiency: {value: 0.5, source: "estimated: BLDC motor and lead screw"}
    move_power_w: {value: 10.0, source: "estimated: BLDC motor at shallow depth"}
thrusters:
  - name: thruster_left
    position_m: {value: [-0.55, -0.2, 0.0], source: "estimated: rear left of the hull (RHUG paper, Sec. II.3, Fig. 1)"}
    direction: {value: [1.0, 0.0, 0.0], source: "estimated: thrust along the body x axis"}
    thrust_n: {value: [-10.0, 10.0], source: "estimated: small underwater thruster of about 1 kgf each way"}
    time_constant_s: {value: 0.3, source: "estimated: small brushless thruster spin-up"}
    torque_per_thrust_m: {value: 0.0, source: "estimated: counter-rotating left/right propellers cancel the reaction torque"}
    disk_diameter_m: {value: 0.07, source: "estimated: small thruster propeller"}
    efficiency: {value: 0.3, source: "estimated: small thruster, propulsive times electrical"}
  - name: thruster_right
    position_m: {value: [-0.55, 0.2, 0.0], source: "estimated: rear right of the hull (RHUG paper, Sec. II.3, Fig. 1)"}
    direction: {value: [1.0, 0.0, 0.0], source: "estimated: thrust along the body x axis"}
    thrust_n: {value: [-10.0, 10.0], source: "estimated: small underwater thruster of about 1 kgf each way"}
    time_constant_s: {value: 0.3, source: "estimated: small brushless thruster spin-up"}
    torque_per_thrust_m: {value: 0.0, source: "estimated: counter-rotating left/right propellers cancel the reaction torque"}
    disk_diameter_m: {value: 0.07, source: "estimated: small thruster propeller"}
    efficiency: {value: 0.3, source: "estimated: small thruster, propulsive times electrical"}
battery:
  capacity_j: {value: 2.16e6, source: "estimated: three battery places (RHUG paper, Sec. II.1) of about 200 Wh each"}
limits:
  max_depth_m: {value: 100.0, source: "estimated: not given; a shallow coastal class assumed (the sea trial of Sec. III switched from dive to climb at 2 m)"}
control:
  period_s: {value: 1.0, source: "estimated: a 1 s cycle, short against the sea trial's piston stroke and the pitch swing through -5° (seed 001)"}
  physics_dt_s: {value: 0.1, source: "estimated: the ray-type hull's pitch mode responds within a few seconds"}
  pitch_kp: {value: 0.5, source: "estimated: the controller's normalised pitch gains (1 = the steady glide's own dx/dθ), tuned in simulation on the reference missions"}
  pitch_ki: {value: 0.02, source: "estimated: as pitch_kp"}
  pitch_kd: {value: 4.0, source: "estimated: as pitch_kp; damps the pitch swing at inflections"}
  speed_rate_per_s: {value: 0.2, source: "estimated: propelled speed errors close in about 5 s"}
headline: >
  Tank descent (Fig. 6): with the mass set to hold -16 deg at rest and both pistons driven 0 to
  -45 mm from t = 5 s, the model sinks as soon as the net buoyancy goes negative, moves forward,
  keeps its pitch within 2 deg of -16 deg and reaches about 2.3 m by t = 40 s, sinking at
  0.1 m/s (the paper gives no depth or rate values, only a sim/experiment gap under 10 deg and
  0.5 m). Held much longer the same settings level out to -9.6 deg: Table 2's zero-incidence
  nose-up M_uu grows with speed. Sea-trial yo-yo (Fig. 8): with pistons at -60/+60 mm, steady
  glides at -10/+10 deg pitch exist at nearly equal speeds (0.68/0.67 m/s), but the paths are
  -13.3 deg down and +8.9 deg up and the dive needs the mass 0.25 m forward: Table 2's Z_uu and
  M_uu (downward force and nose-up moment at zero incidence) break the up/down symmetry, a
  property of the published coefficients that the model keeps. The same M_uu pitches the
  hull up under thrust (+19 deg at 1.1 m/s on 3 N), so thrusted runs need the mass forward.
