schema: glidestation.vehicle/1
name: efolaga
title: eFolaga hybrid AUV/glider (ISME/GraalTech)
description: >
  The enhanced Folaga: a 2.2 m, 155 mm torpedo without wings that pitches and heaves like a
  glider (a 700 g seawater ballast tank in the forward section and an 8.8 kg battery pack moving
  along the surge axis) and drives like an AUV (a stern thruster for surge and eight jet pumps,
  vertical and lateral at bow and stern, for heave, sway, pitch and yaw). Dimensions, masses,
  actuator limits and the identified ballast charge model come from Calabrò's thesis; the
  hydrodynamic coefficients, inertia, added mass and actuator positions are not published and
  are estimated from the hull geometry (see each number).
references:
  - id: calabro2012
    citation: "V. Calabrò, Autonomous Marine Vehicles: Control-Oriented Modeling and Applications, PhD thesis, University of Pisa, 2012"
  - id: alvarez2009
    citation: "A. Alvarez et al., Folaga: a low-cost autonomous underwater vehicle combining glider and AUV capabilities, Ocean Engineering 36(1), 2009 (the thesis' ref. [8], source of its actuator rates)"
geometry:
  shape: torpedo
  length_m: {value: 2.222, source: "calabro2012, Table 1.1: length 2.222 m"}
  diameter_m: {value: 0.155, source: "calabro2012, Table 1.1: diameter 0.155 m"}
hull:
  mass_kg: {value: 23.2, source: "calabro2012, Table 1.1 weight 32 kg (dry, ballast tank empty) less the 8.8 kg moving battery pack of Table 1.2"}
  displaced_mass_kg: {value: 32.5, source: "estimated: not given; neutral with 0.5 kg in the tank, where the thesis' simulated mission settles (Fig. 1.12) and the mass variation of Table 1.1; 32 + 0.5 kg"}
  reference_density_kgm3: {value: 1025.0, source: "estimated: standard seawater density for the displaced mass"}
  cg_m: {value: [0.1767241379310345, 0.0, 0.0013146551724137932], source: "estimated: x puts the whole-vehicle CG under the CB with the battery at -0.5 m (Fig. 1.12) and 0.5 kg in the tank at +0.6 m, (8.8*0.5 - 0.5*0.6)/23.2; a forward-heavy dry hull fits the forward section holding the yaw jets, buoyancy control and a third of the batteries (calabro2012, sec. 1.2); z sets BG = 5 mm with the pack 15 mm below the axis"}
  inertia_kgm2:
    value: [[0.0697, 0.0, -0.0054], [0.0, 10.305, 0.0], [-0.0054, 0.0, 10.305]]
    source: "estimated: 23.2 kg spread as a uniform solid cylinder of 2.222 m x 0.155 m (I_xx = m r^2/2 = 0.0697, I_yy = I_zz = m(3r^2 + L^2)/12 = 9.58 kg m^2), moved to the CB by the parallel-axis terms of cg_m"
  compressibility_per_pa: {value: 0.0, source: "estimated: not given; the thesis' restoring term uses a constant buoyancy, and a filament-wound GRP hull of typical stiffness (about 1e-10 1/Pa) would change the buoyancy by under 3 g at 80 m, below the 10 g ballast resolution"}
  hotel_power_w: {value: 30.0, source: "estimated: 540 Wh (NiMH 12 V, 45 Ah) over 8 h autonomy (Table 1.1) is a 67.5 W mean draw, less about 37 W of propulsion at 2 m/s"}
added_mass:
  matrix:
    value: [1.0, 43.0, 43.0, 0.0, 17.7, 17.7]
    source: "estimated: strip theory on a 2.222 m x 0.155 m cylinder, m22 = m33 = rho pi r^2 L = 43.0 kg, m55 = m66 = rho pi r^2 L^3/12 = 17.7 kg m^2; m11 about 3 % of the displaced mass for a slender body (L/D = 14) with blunt wet cones; no roll added inertia for a circular section"
hydrodynamics:
  model: derivatives
  dimensionless: false
  coefficients:
    "X_u|u|": {value: -2.0825, source: "estimated: calibrated so the 8.33 N thruster (Table 1.2) balances drag at the 2 m/s top speed (Table 1.1), 8.33/2^2; C_D = 0.215 on the frontal area, plausible for a finless hull with jet-pump openings"}
    Y_v: {value: -8.05, source: "estimated: slender-body normal force of the truncated stern around a 0.1 m propeller, rho S_base U v with S_base = pi 0.05^2 m^2; a torpedo without wings has little linear lift"}
    Z_w: {value: -8.05, source: "estimated: as Y_v, axisymmetric hull"}
    Y_r: {value: 8.45, source: "estimated: the stern normal force at x = -1.05 m seen by the local sideslip v - 1.05 r, 8.05 * 1.05"}
    Z_q: {value: -8.45, source: "estimated: the stern normal force at x = -1.05 m seen by the local incidence w + 1.05 q, -8.05 * 1.05"}
    N_v: {value: 8.45, source: "estimated: moment of the stern normal force about the CB, stabilising against the Munk moment that the added mass carries"}
    M_w: {value: -8.45, source: "estimated: moment of the stern normal force about the CB, stabilising against the Munk moment that the added mass carries"}
    N_r: {value: -8.87, source: "estimated: damping of the stern normal force, 8.05 * 1.05^2"}
    M_q: {value: -8.87, source: "estimated: damping of the stern normal force, 8.05 * 1.05^2"}
    "Y_v|v|": {value: -194.2, source: "estimated: viscous cross-flow drag, C_Dc = 1.1 on the side area D L = 0.344 m^2, 0.5 rho C_Dc D L; this is what holds a lift-free hull when it hovers, sinks broadside or is pushed sideways by its jets"}
    "Z_w|w|": {value: -194.2, source: "estimated: as Y_v|v|, axisymmetric hull"}
    "N_r|r|": {value: -66.6, source: "estimated: cross-flow drag of the spinning hull, 0.5 rho C_Dc D L^4/32 with C_Dc = 1.1"}
    "M_q|q|": {value: -66.6, source: "estimated: as N_r|r|"}
    "K_p|p|": {value: -0.01, source: "estimated: skin friction and appendages on a circular section, small"}
    K_p_linear: {value: -0.05, source: "estimated: light roll damping (damping ratio about 0.07 against the 5 mm BG) of a smooth circular hull at rest"}
moving_masses:
  - name: battery
    mass_kg: {value: 8.8, source: "calabro2012, Table 1.2: movable weight 8.8 kg"}
    origin_m: {value: [-0.5, 0.0, 0.015], source: "estimated: x from the thesis' mission, where the pack holds near -0.5 m in body axes (Fig. 1.12), taken as mid-stroke; z assumes the pack rides 15 mm below the hull axis"}
    translation:
      axis: {value: [1.0, 0.0, 0.0], source: "calabro2012, sec. 1.3.2: the pack moves along surge only"}
      travel_m: {value: [-0.04, 0.04], source: "calabro2012, Table 1.2: maximum displacement 80 mm at 1 mm resolution, centred on the trim position; chosen over the 0.05 m of Table 1.1 because Table 1.2 is the dedicated actuator specification (stroke and resolution together), while Table 1.1 is a whole-vehicle summary"}
      trim_m: {value: 0.0, source: "estimated: hull cg_m is placed so that the CG is under the CB here with the trim ballast"}
      max_rate_mps: {value: 0.0007, source: "calabro2012, sec. 1.3 (after alvarez2009): maximum pack speed 0.0007 m/s; Table 1.5's identified 7.921e-6 would need about 10^4 s for the stroke while Fig. 1.9 shows the pack moving centimetres within 140 s, so that value is taken as mis-scaled"}
      power_w: {value: 3.0, source: "estimated: small DC motor on the worm-screw drive that Folaga III used (calabro2012, sec. 1.2)"}
buoyancy_engines:
  - name: ballast
    kind: ballast
    position_m: {value: [0.6, 0.0, 0.0], source: "estimated: in the forward section, which holds the buoyancy control (calabro2012, sec. 1.2), about halfway along the forward half of the hull"}
    range: {value: [0.0, 0.7], source: "calabro2012, Table 1.2: ballast tank capacity 700 g"}
    neutral_level: {value: 0.5, source: "calabro2012, Fig. 1.12: the simulated mission holds the tank near 0.5 kg; hull displaced_mass_kg makes it neutral there"}
    rate:
      model: depth_table
      depth_m: [0.0, 0.1, 0.5, 1.0, 2.5, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0]
      up: [0.0186, 0.023102, 0.028612, 0.0327, 0.04071, 0.049576, 0.061821, 0.078552, 0.090924, 0.101041, 0.109716, 0.117367]
      up_per_level: [0.0, -0.0001, -0.0005, -0.001, -0.0025, -0.005, -0.01, -0.02, -0.03, -0.04, -0.05, -0.06]
      down: [0.0047, 0.0047, 0.0047, 0.0047, 0.0047, 0.0047, 0.0047, 0.0047, 0.0047, 0.0047, 0.0047, 0.0047]
      source: >
        charge (up): calabro2012, eq. 1.10 with Table 1.3 in continuous time, dy/dt = (beta0 +
        beta1 z + beta2 sqrt(z)) + (alpha z / Ts) y, sampled in depth. Table 1.3 is read as
        (beta0, beta1, beta2, alpha) = (0.0186, -0.0002, 0.0143, -0.0001), Ts = 0.1 s: the
        printed order (alpha first) gives alpha > 0, which breaks the paper's own constraint
        |1 + alpha z| <= 1 and diverges, while this order meets it and gives the 0.0186 kg/s
        surface rate that matches the 0.020 kg/s maximum of sec. 1.3; the sqrt(z) growth is that
        of flow through an orifice under the sea's head. Discharge (down): estimated, 0.7 kg over
        about 150 s, the time scale of the discharge data of Fig. 1.7, held at every depth.
        Table 1.4 cannot be used as printed: in its literal order the discharge runs the wrong
        way at the surface and settles in under 1 s at depth, and read beta-first like Table
        1.3 it breaks constraint 1.12 deeper than 16 m and never empties the tank deeper than 30 m.
        Deeper than the 60 m ballast limit of Table 1.2 the 60 m rates hold.
    resolution: {value: 0.01, source: "calabro2012, Table 1.2: ballast resolution 10 g"}
    efficiency: {value: 0.3, source: "estimated: small gear pump emptying the tank"}
    move_power_w: {value: 10.0, source: "estimated: pump and valve overhead"}
thrusters:
  - name: thruster
    position_m: {value: [-1.08, 0.0, 0.0], source: "estimated: on the axis in the stern wet cone, near the tail of the 2.222 m hull"}
    direction: {value: [1.0, 0.0, 0.0], source: "calabro2012, sec. 1.4: the thruster controls the surge speed"}
    thrust_n: {value: [0.0, 8.33], source: "calabro2012, Table 1.2: thruster maximum thrust 8.33 N; astern thrust not given, taken as none"}
    time_constant_s: {value: 0.3, source: "estimated: small brushless propeller motor"}
    torque_per_thrust_m: {value: 0.01, source: "estimated: K_Q/K_T of about 0.1 times a 0.1 m propeller"}
    disk_diameter_m: {value: 0.1, source: "estimated: propeller inside the 0.155 m hull outline"}
    efficiency: {value: 0.5, source: "estimated: motor and propeller losses over the ideal actuator disk"}
  - name: bow_jet_up
    position_m: {value: [0.9, 0.0, 0.0], source: "estimated: vertical jet tunnel in the bow wet cone (Folaga III carried its jet pumps in the wet ends, calabro2012, sec. 1.2)"}
    direction: {value: [0.0, 0.0, -1.0], source: "calabro2012, sec. 1.4: eight jet pumps for sway, heave, pitch and yaw; modelled as one-way pumps, an up and a down one in each vertical tunnel and a port and a starboard one in each lateral tunnel"}
    thrust_n: {value: [0.0, 3.43], source: "calabro2012, Table 1.2: jet pump maximum thrust 3.43 N"}
    time_constant_s: {value: 0.3, source: "estimated: small pump motor"}
    torque_per_thrust_m: {value: 0.003, source: "estimated: impeller reaction, K_Q/K_T of about 0.1 times a 0.03 m impeller"}
    disk_diameter_m: {value: 0.03, source: "estimated: jet tunnel inside the 0.155 m hull"}
    efficiency: {value: 0.3, source: "estimated: small jet pump"}
  - name: bow_jet_down
    position_m: {value: [0.9, 0.0, 0.0], source: "estimated: as bow_jet_up"}
    direction: {value: [0.0, 0.0, 1.0], source: "calabro2012, sec. 1.4: heave and pitch jets, the downward-pushing one"}
    thrust_n: {value: [0.0, 3.43], source: "calabro2012, Table 1.2: jet pump maximum thrust 3.43 N"}
    time_constant_s: {value: 0.3, source: "estimated: small pump motor"}
    torque_per_thrust_m: {value: 0.003, source: "estimated: as bow_jet_up"}
    disk_diameter_m: {value: 0.03, source: "estimated: as bow_jet_up"}
    efficiency: {value: 0.3, source: "estimated: small jet pump"}
  - name: bow_jet_port
    position_m: {value: [0.85, 0.0, 0.0], source: "estimated: lateral jet tunnel in the bow (lateral thrusters added at bow and stern, calabro2012, sec. 1.1), just aft of the vertical one"}
    direction: {value: [0.0, -1.0, 0.0], source: "calabro2012, sec. 1.4: sway and yaw jets, the port-pushing one"}
    thrust_n: {value: [0.0, 3.43], source: "calabro2012, Table 1.2: jet pump maximum thrust 3.43 N"}
    time_constant_s: {value: 0.3, source: "estimated: small pump motor"}
    torque_per_thrust_m: {value: 0.003, source: "estimated: as bow_jet_up"}
    disk_diameter_m: {value: 0.03, source: "estimated: as bow_jet_up"}
    efficiency: {value: 0.3, source: "estimated: small jet pump"}
  - name: bow_jet_starboard
    position_m: {value: [0.85, 0.0, 0.0], source: "estimated: as bow_jet_port"}
    direction: {value: [0.0, 1.0, 0.0], source: "calabro2012, sec. 1.4: sway and yaw jets, the starboard-pushing one"}
    thrust_n: {value: [0.0, 3.43], source: "calabro2012, Table 1.2: jet pump maximum thrust 3.43 N"}
    time_constant_s: {value: 0.3, source: "estimated: small pump motor"}
    torque_per_thrust_m: {value: 0.003, source: "estimated: as bow_jet_up"}
    disk_diameter_m: {value: 0.03, source: "estimated: as bow_jet_up"}
    efficiency: {value: 0.3, source: "estimated: small jet pump"}
  - name: stern_jet_up
    position_m: {value: [-0.9, 0.0, 0.0], source: "estimated: vertical jet tunnel in the stern wet cone, ahead of the propeller"}
    direction: {value: [0.0, 0.0, -1.0], source: "calabro2012, sec. 1.4: heave and pitch jets, the upward-pushing one"}
    thrust_n: {value: [0.0, 3.43], source: "calabro2012, Table 1.2: jet pump maximum thrust 3.43 N"}
    time_constant_s: {value: 0.3, source: "estimated: small pump motor"}
    torque_per_thrust_m: {value: 0.003, source: "estimated: as bow_jet_up"}
    disk_diameter_m: {value: 0.03, source: "estimated: as bow_jet_up"}
    efficiency: {value: 0.3, source: "estimated: small jet pump"}
  - name: stern_jet_down
    position_m: {value: [-0.9, 0.0, 0.0], source: "estimated: as stern_jet_up"}
    direction: {value: [0.0, 0.0, 1.0], source: "calabro2012, sec. 1.4: heave and pitch jets, the downward-pushing one"}
    thrust_n: {value: [0.0, 3.43], source: "calabro2012, Table 1.2: jet pump maximum thrust 3.43 N"}
    time_constant_s: {value: 0.3, source: "estimated: small pump motor"}
    torque_per_thrust_m: {value: 0.003, source: "estimated: as bow_jet_up"}
    disk_diameter_m: {value: 0.03, source: "estimated: as bow_jet_up"}
    efficiency: {value: 0.3, source: "estimated: small jet pump"}
  - name: stern_jet_port
    position_m: {value: [-0.85, 0.0, 0.0], source: "estimated: lateral jet tunnel in the stern (calabro2012, sec. 1.1), just ahead of the vertical one"}
    direction: {value: [0.0, -1.0, 0.0], source: "calabro2012, sec. 1.4: sway and yaw jets, the port-pushing one"}
    thrust_n: {value: [0.0, 3.43], source: "calabro2012, Table 1.2: jet pump maximum thrust 3.43 N"}
    time_constant_s: {value: 0.3, source: "estimated: small pump motor"}
    torque_per_thrust_m: {value: 0.003, source: "estimated: as bow_jet_up"}
    disk_diameter_m: {value: 0.03, source: "estimated: as bow_jet_up"}
    efficiency: {value: 0.3, source: "estimated: small jet pump"}
  - name: stern_jet_starboard
    position_m: {value: [-0.85, 0.0, 0.0], source: "estimated: as stern_jet_port"}
    direction: {value: [0.0, 1.0, 0.0], source: "calabro2012, sec. 1.4: sway and yaw jets, the starboard-pushing one"}
    thrust_n: {value: [0.0, 3.43], source: "calabro2012, Table 1.2: jet pump maximum thrust 3.43 N"}
    time_constant_s: {value: 0.3, source: "estimated: small pump motor"}
    torque_per_thrust_m: {value: 0.003, source: "estimated: as bow_jet_up"}
    disk_diameter_m: {value: 0.03, source: "estimated: as bow_jet_up"}
    efficiency: {value: 0.3, source: "estimated: small jet pump"}
battery:
  capacity_j: {value: 1.944e6, source: "calabro2012, Table 1.1: NiMH 12 V, 45 Ah = 540 Wh"}
limits:
  max_depth_m: {value: 80.0, source: "calabro2012, Table 1.1: diving scope 0-80 m (break point 100 m; ballast rated to 60 m, Table 1.2)"}
  propelled_speed_mps: {value: [1.0, 2.0], source: "calabro2012, sec. 1.3 (1-2 m/s) and Table 1.1 (2 m/s)"}
control:
  period_s: {value: 1.0, source: "estimated: a 1 s autopilot cycle over the jets and ballast; the thesis commands its actuators bang-bang at Ts = 0.1 s (calabro2012, sec. 1.2), which the actuator models here smooth"}
  physics_dt_s: {value: 0.1, source: "estimated: the jets' 0.3 s time constant and the finless hull's Munk instability (about 0.8 1/s at 2 m/s) want a short step"}
  pitch_kp: {value: 0.5, source: "estimated: the controller's normalised pitch gains (1 = the steady glide's own dx/dθ), tuned in simulation on the reference missions"}
  pitch_ki: {value: 0.02, source: "estimated: as pitch_kp"}
  pitch_kd: {value: 4.0, source: "estimated: as pitch_kp; damps the pitch swing at inflections"}
  speed_rate_per_s: {value: 0.2, source: "estimated: propelled speed errors close in about 5 s"}
headline: >
  Full thrust (8.33 N) drives the trimmed vehicle level at 2 m/s (Table 1.1) with the jets
  holding pitch and heading: the finless hull is unstable in both at speed (Munk moment, about
  0.8 1/s at 2 m/s), as the thesis' jet-controlled pitch and yaw imply. The ballast fills
  700 g in about 37 s at the surface (0.0186 kg/s, the identified charge model of eq. 1.10) and
  several times faster at depth, empties on the roughly 150 s time scale of Fig. 1.7 (an
  estimate: the printed discharge coefficients of Table 1.4 are not self-consistent) and stops
  within its 10 g resolution; the battery crosses its 80 mm in about 114 s at 0.0007 m/s; with
  0.5 kg in the tank (Fig. 1.12) the vehicle is neutral and hovers with its jets off. No speed,
  hover or depth-control trial results are in the thesis text, so the hydrodynamics are
  estimated from the geometry and calibrated only to the 2 m/s top speed.
