schema: glidestation.vehicle/1
name: zju-hybrid
title: Zhejiang University hybrid underwater glider for underwater docking
description: >
  A 2.4 m, 80 kg torpedo-shaped hybrid glider that flies as a buoyancy glider or as a
  propeller-driven AUV. Yaw comes from a stern thruster that swivels ±45° about the body vertical
  axis and acts as the rudder; pitch from a battery pack sliding on a rail; roll, and the balance
  of the propeller torque, from a lateral mass carried on that pack; buoyancy from an oil bladder
  at a fixed point ahead of the centre of buoyancy. The paper gives only the principal
  dimensions, the speed ranges, the thruster deflection and a pool-measured minimum turning
  radius; the mass split, wings, tail and every hydrodynamic coefficient are estimated here from
  geometry and similar gliders and calibrated to those published numbers.
references:
  - id: zju-hybrid
    citation: "A Hybrid Underwater Glider for Underwater Docking, Zhejiang University (hybrid glider design paper)"
  - id: graver2005
    citation: "J. G. Graver, Underwater Gliders: Dynamics, Control and Design, PhD thesis, Princeton University, 2005"
geometry:
  shape: torpedo
  length_m: {value: 2.4, source: "Hybrid glider for underwater docking paper, Table I: length 2.4 m"}
  diameter_m: {value: 0.22, source: "Hybrid glider for underwater docking paper, Table I: diameter 220 mm"}
  span_m: {value: 1.0, source: "estimated: wings not dimensioned in the paper; 1.0 m tip to tip, like the Slocum wing (slocum preset), for display"}
hull:
  mass_kg: {value: 69.0, source: "estimated: 80 kg weight in air (Table I) less the 8 kg pitch mass and 3 kg roll mass below; includes the fixed ballast-system mass m_b of Sec. III"}
  displaced_mass_kg: {value: 80.0, source: "Hybrid glider for underwater docking paper, Table I and Sec. III (W = -rho g V_b): neutral with the bladder at its mid level, so rho V = 80 kg"}
  reference_density_kgm3: {value: 1025.0, source: "estimated: standard seawater density for the displaced mass"}
  cg_m: {value: [0.0, 0.0, 0.0067], source: "Hybrid glider for underwater docking paper, Sec. III: r_rb = [0, 0, r_rb], CG on b3 under the CB; 6.7 mm estimated so the whole vehicle's CG is 12 mm below the CB (glider-class roll and pitch stiffness)"}
  inertia_kgm2: {value: [0.7, 27.0, 27.0], source: "estimated: 69 kg with pitch/yaw radius of gyration 0.26 L (mass concentrated mid-body, below the 0.29 L of a uniform rod); roll from a 0.11 m radius hull partly shell, partly solid, plus the wings"}
  compressibility_per_pa: {value: 0.0, source: "estimated: not given in the paper; the hull is treated as incompressible"}
  hotel_power_w: {value: 3.0, source: "estimated: TMS320F28335 controller, compass, CTD, depth sensor and altimeter (Sec. IV-D), a few watts"}
added_mass:
  matrix: {value: [1.5, 78.0, 89.0, 0.9, 22.0, 22.0], source: "estimated: slender body of the neutral volume (78 L, L/D 11, Lamb k1 0.018, k2 0.965, k' 0.9) plus strip-theory added mass of 0.12 m chord wings (heave, roll) and tail fins (sway)"}
hydrodynamics:
  model: lift_drag
  stall_angle_deg: {value: 15.0, source: "estimated: linear lift range of a moderate-aspect-ratio wing at low Reynolds number"}
  coefficients:
    K_L0: {value: 0.0, source: "estimated: symmetric wings and hull, no lift at zero incidence"}
    K_L_alpha: {value: 220.0, source: "estimated: 0.094 m^2 of exposed wing (1.0 m span, 0.12 m chord) with lift slope 4/rad at Re ~ 5e4, plus hull and tail lift"}
    K_D0: {value: 5.0, source: "estimated: ITTC-57 friction on ~1.4 m^2 hull wetted area with form factor 1.05 (3.7), wings (0.9) and thruster housing (0.4); the Slocum K_D0 = 2.15 of graver2005 scaled by wetted area gives 3.5 for the bare hull"}
    K_D_alpha2: {value: 40.0, source: "estimated: induced drag of the wing (aspect ratio ~8, span efficiency 0.8) plus hull cross-flow"}
    K_Y_beta: {value: -120.0, source: "estimated: hull side-force slope and a vertical tail fin, opposing sideslip"}
    K_roll_beta: {value: -3.0, source: "estimated: side force of the vertical fin acting about 0.1 m above the CB"}
    K_M0: {value: 0.0, source: "estimated: symmetric vehicle, no pitching moment at zero incidence"}
    K_M_alpha: {value: -130.0, source: "estimated: wing and horizontal tail aft of the CB; with the Munk moment of the added mass (89 - 1.5 kg) the net static stability is about -42 N m/(m/s)^2/rad, near the -35 of graver2005's Slocum"}
    K_N_beta: {value: 125.0, source: "estimated: vertical tail fin and thruster housing at the stern (not dimensioned in the paper), sized so the 45 deg thruster turn has the 9 m minimum radius of the pool tests (Sec. V); net of the yaw Munk moment (78 - 1.5 kg) the weathercock stiffness is +48"}
    K_p: {value: -40.0, source: "estimated: strip-theory roll damping of the wings, about -24 V N m s, taken at 0.6 m/s"}
    K_q: {value: -60.0, source: "estimated: horizontal tail at 1.1 m behind the CB plus hull, about -45 V N m s, taken at 0.8 m/s"}
    K_r: {value: -5.0, source: "estimated: small linear yaw damping; this K_r r V^2 form grows as V^3 in a steady turn and would make the turning radius depend on speed, so the turn damping is carried by the rr cross-flow term"}
  damping:
    vv: {value: 300.0, source: "estimated: cross-flow drag of the hull side (Cd 1.1 on 2.4 m x 0.22 m, 0.5 rho Cd L D), which the lift_drag side force lacks beyond stall"}
    ww: {value: 300.0, source: "estimated: cross-flow drag of the hull (Cd 1.1 on 2.4 m x 0.22 m, 0.5 rho Cd L D)"}
    pp: {value: 2.3, source: "estimated: cross-flow drag (Cd 1.2) of the 0.12 m chord wings rolling"}
    qq: {value: 130.0, source: "estimated: cross-flow drag (Cd 1.1) of the 2.4 m x 0.22 m hull pitching about the CB"}
    rr: {value: 130.0, source: "estimated: cross-flow drag (Cd 1.1) of the 2.4 m x 0.22 m hull yawing about the CB"}
moving_masses:
  - name: pitch_mass
    mass_kg: {value: 8.0, source: "estimated: lithium pack of 2.5 MJ (Table I, 694 Wh at ~150 Wh/kg is 4.6 kg of cells) with housing, carriage and screw nut (Sec. IV-B)"}
    origin_m: {value: [0.0, 0.0, 0.04], source: "estimated: pack on a guide rail below the hull axis in the Main section (Sec. IV-B)"}
    translation:
      axis: {value: [1.0, 0.0, 0.0], source: "Hybrid glider for underwater docking paper, Sec. III: m_px moves along b1"}
      travel_m: {value: [-0.08, 0.08], source: "estimated: screw-nut travel between the limit switches (Sec. IV-B), ±80 mm"}
      trim_m: {value: 0.0, source: "estimated: the hull CG is placed so the vehicle trims level at mid-travel"}
      max_rate_mps: {value: 0.003, source: "estimated: screw-nut drive through a self-locking worm gearbox (Sec. IV-B), a few mm/s"}
      power_w: {value: 3.0, source: "estimated: small DC gear motor"}
  - name: roll_mass
    mass_kg: {value: 3.0, source: "estimated: lateral slider of a pinion-and-rack roll mechanism (Sec. IV-B)"}
    origin_m: {value: [0.0, 0.0, 0.06], source: "estimated: slider beneath the battery pack on the same carriage"}
    rides_on: pitch_mass
    translation:
      axis: {value: [0.0, 1.0, 0.0], source: "Hybrid glider for underwater docking paper, Sec. III: m_pxy moves along b2 and with m_px along b1"}
      travel_m: {value: [-0.05, 0.05], source: "estimated: rack travel inside the 220 mm hull"}
      trim_m: {value: 0.0, source: "estimated: centred for zero roll with the thruster off"}
      max_rate_mps: {value: 0.005, source: "estimated: pinion-and-rack drive"}
      power_w: {value: 2.0, source: "estimated: small DC gear motor"}
buoyancy_engines:
  - name: bladder
    kind: displacement
    position_m: {value: [0.65, 0.0, 0.0], source: "Hybrid glider for underwater docking paper, Sec. III: r_b = [r_b, 0, 0]; 0.65 m estimated for the Ballast section behind the flooded Bow section (Sec. IV, Fig. 2)"}
    range: {value: [-3.0e-4, 3.0e-4], source: "estimated: ±300 cc of oil between reservoir and bladder (capacity not given; details in the paper's ref. [14])"}
    neutral_level: {value: 0.0, source: "estimated: neutral at mid level at the reference density"}
    rate:
      model: constant
      up: {value: 3.0e-6, source: "estimated: gear pump (Sec. IV-C), about 3 cc/s outwards"}
      down: {value: 5.0e-6, source: "estimated: about 5 cc/s back into the reservoir"}
    resolution: {value: 1.0e-6, source: "estimated: pull-wire displacement sensor on the piston (Sec. IV-C), about 1 cc"}
    efficiency: {value: 0.4, source: "estimated: gear pump and motor"}
    move_power_w: {value: 15.0, source: "estimated: gear-pump motor at shallow depth"}
thrusters:
  - name: thruster
    position_m: {value: [-1.2, 0.0, 0.0], source: "estimated: propeller at the stern on the hull axis, half the 2.4 m length (Table I) behind the CB"}
    direction: {value: [1.0, 0.0, 0.0], source: "Hybrid glider for underwater docking paper, Sec. IV-A: the thruster pushes along the hull axis at zero deflection"}
    thrust_n: {value: [0.0, 4.1], source: "estimated: calibrated so level flight at full thrust reaches the 0.9 m/s design speed (Sec. II, Table I) against K_D0"}
    time_constant_s: {value: 0.5, source: "estimated: maxon RE 25 with planetary gearbox spinning up a small propeller"}
    torque_per_thrust_m: {value: 0.024, source: "estimated: K_Q D / K_T of a 0.16 m propeller near its design advance ratio (K_T ~ 0.2, K_Q ~ 0.03)"}
    disk_diameter_m: {value: 0.16, source: "estimated: propeller a little smaller than the 220 mm hull (Table I), large for efficiency at low speed"}
    efficiency: {value: 0.55, source: "estimated: GYSIN GPL 26 gearbox 90% (Sec. IV-A) x motor ~80% x propeller ~75% of the actuator-disk ideal"}
    mount:
      travel_deg: {value: [-45.0, 45.0], source: "Hybrid glider for underwater docking paper, Table I: thruster deflection ±45°"}
      max_rate_dps: {value: 30.0, source: "estimated: rotation motor through nylon bevel gears (Sec. IV-A)"}
battery:
  capacity_j: {value: 2.5e6, source: "Hybrid glider for underwater docking paper, Table I: lithium battery, 2.5 MJ"}
limits:
  max_depth_m: {value: 200.0, source: "Hybrid glider for underwater docking paper, Table I: operating depth 0-200 m"}
  glide_speed_mps: {value: [0.25, 0.4], source: "Hybrid glider for underwater docking paper, Table I: glider mode 0.25-0.4 m/s"}
  propelled_speed_mps: {value: [0.3, 0.9], source: "Hybrid glider for underwater docking paper, Table I: AUV mode 0.3-0.9 m/s"}
  min_turn_radius_m: {value: 9.0, source: "Hybrid glider for underwater docking paper, Sec. V: about 9 m from pool turning tests"}
control:
  period_s: {value: 1.0, source: "estimated: a 1 s cycle for the USBL-homing dock approach (fixes at the mission's update rate) and the glide legs"}
  physics_dt_s: {value: 0.1, source: "estimated: the rotatable thruster's mount and the propelled approach at 0.5-0.8 m/s"}
  pitch_kp: {value: 0.5, source: "estimated: the controller's normalised pitch gains (1 = the steady glide's own dx/dθ), tuned in simulation on the reference missions"}
  pitch_ki: {value: 0.02, source: "estimated: as pitch_kp"}
  pitch_kd: {value: 4.0, source: "estimated: as pitch_kp; damps the pitch swing at inflections"}
  speed_rate_per_s: {value: 0.2, source: "estimated: propelled speed errors close in about 5 s"}
headline: >
  Glider mode: steady glides at 20-30 deg pitch with 0.10-0.15 kg net buoyancy (estimated usual
  settings) fly at 0.27-0.39 m/s, inside the published 0.25-0.4 m/s. AUV mode: neutral level
  flight reaches 0.9 m/s at full thrust and 0.3 m/s at a ninth of it (published 0.3-0.9 m/s).
  With the thruster at ±45 deg the settled turn has a 9.0 m radius at full thrust (published
  minimum about 9 m); in this model slower turns are slightly tighter (about 8.5 m at 0.24 m/s).
  The lateral mass 3.3 mm to starboard cancels the 0.6 deg propeller-torque roll at full thrust.
