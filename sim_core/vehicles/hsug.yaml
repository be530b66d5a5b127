schema: glidestation.vehicle/1
name: hsug
title: High-speed unmanned underwater glider (HSUG, 2.5 kn)
description: >
  A 58 kg, 200 mm diameter, 3.1 m long glider built for a horizontal speed of 2.5 kn. A seawater
  piston buoyancy engine in the hull sets both net buoyancy and, through its offset from the
  centre of buoyancy, pitch (the HSUG paper's eq. 2); a battery mass shifter translates for pitch
  and rotates an eccentric pack for roll (eqs. 3–6); the engine rate is the paper's piston-pump
  law (eq. 7) and the hydrodynamics are the dimensional derivative form of eq. 8.
  The paper gives no coefficient, mass split, pump or wing data; everything below that is not a
  stated dimension is estimated or calibrated, and says how.
  Volume: the paper calls 3 L "7 % of the volume", which implies 42.9 L, but a 58 kg vehicle that
  is neutral in seawater must displace 56.6 L. The stated mass is taken as authoritative, so the
  hull displaces 58 kg of seawater (56.6 L at 1025 kg/m³) and 3 L is 5.3 % of it.
  Buoyancy: the paper's speed figures are read as net buoyancy, ±(ρ · volume) about neutral: the
  design case is 3 L (3.075 kg) and the sea test 1000 mL (1.025 kg). This is how eq. 8 uses
  W − B and how Fig. 8 sweeps "buoyancy", and with one drag law it makes the 3 L / 35° / 2.5 kn
  case and the 1000 mL / 20° / 0.23 m/s sea dive consistent. The engine therefore spans ±3 L about
  neutral; the paper's "capacity of 3 L" is read as this design buoyancy, not as a 3 L swing.
  Hydrodynamics: eq. 8 terms map onto the core's features as X_u|u| → X_u|u|, Z_uw → Z_w (U·w),
  M_uw → M_w, Z_uq → Z_q (U·q), M_uq → M_q; Z_w|w|, M_q|q| carry over. The added-mass terms X_u̇,
  Z_ẇ, M_q̇ are the added-mass matrix, and the core adds their Coriolis parts (the added-mass
  share of X_wq and Z_uq, and the Munk moment inside M_uw) itself, so the coefficients below
  exclude them. X_qq, X_vr, X_rr, Z_q|q|, Z_vp, Z_rp, M_w|w|, M_vp and M_rp are second order or
  vanish for a hull symmetric about the CB and are left at zero. The hydrostatic terms of eq. 8
  come from the mass layout, so its printed sign slip does not matter. Y, K and N are not in the
  paper and are estimated from the same assumed wing, cruciform tail and hull.
  Eq. 2 moves the engine's centroid with the piston (x_p/2); here it is fixed at position_m.
references:
  - id: hsug
    citation: "Design and Control of High Speed Unmanned Underwater Glider (HSUG paper)"
geometry:
  shape: torpedo
  length_m: {value: 3.1, source: "HSUG paper §2.1: total length 3100 mm (§4.1: over 3 m including the rear antenna)"}
  diameter_m: {value: 0.2, source: "HSUG paper §2.1: hull diameter 200 mm"}
  span_m: {value: 0.9, source: "estimated: wing pair assumed 0.9 m tip to tip, 0.25 m chord; the text describes no wings (only Fig. 1 shows the vehicle) but a glide at the reported speeds needs a lifting surface"}
hull:
  mass_kg: {value: 46.0, source: "estimated: HSUG paper §2.1 total weight about 58 kg, less the 12 kg battery on the mass shifter (eq. 3: m_h + m_s, the fixed parts)"}
  displaced_mass_kg: {value: 58.0, source: "estimated: neutral at the reference density with the piston at mid-stroke, i.e. equal to the 58 kg total weight of §2.1 (56.6 L); the 42.9 L implied by '3 L = 7 %' (§2.3) cannot float 58 kg and is not used"}
  reference_density_kgm3: {value: 1025.0, source: "estimated: standard seawater; the paper states no density"}
  cg_m: {value: [0.0, 0.0, 0.015], source: "estimated: fixed masses centred over the CB and 15 mm below it, which with the battery puts the CG 20 mm below the CB (eq. 4), a typical glider metacentric height"}
  inertia_kgm2: {value: [0.3, 15.0, 15.0], source: "estimated: 46 kg as a thick cylinder of radii 0.06–0.09 m (½m(r1²+r2²) ≈ 0.27 kg m²) and spread over about 1.9 m of pressure hull plus light fairings (mL²/12 ≈ 14 kg m², +1 for bow, stern and antenna); includes the battery's own centroidal inertia I_m of eq. 6, whose m r² terms the core adds"}
  compressibility_per_pa: {value: 0.0, source: "estimated: not given; the paper's simulation treats the hull as rigid (§2.3, ideal fluid)"}
  hotel_power_w: {value: 5.0, source: "estimated: HSUG paper §3 lists an ARM Cortex-A8 embedded PC, AHRS, GPS, depth and pressure sensors, RF and CDMA modems and an ATmega128 motion board; about 5 W together"}
added_mass:
  matrix: {value: [3.0, 88.0, 123.0, 4.1, 66.0, 64.0], source: "estimated (the paper's X_u̇, Z_ẇ, M_q̇ are PMM values it does not print): strip theory ρπR² over a 2.6 m hull with tapered ends (0.9 ρπR²L = 75 kg, 0.9 ρπR²L³/12 = 42 kg m²), plus ρπ(c/2)² per unit span of the assumed wing (35 kg in heave, 3.0 kg m² in roll) and of the four 0.2 × 0.2 m tail fins (13 kg per pair, 22 kg m² in pitch and yaw at 1.3 m aft, 1.1 kg m² in roll); surge about 5 % of the displaced mass; fore-aft couplings neglected"}
hydrodynamics:
  model: derivatives
  dimensionless: false
  coefficients:
    X_u|u|: {value: -5.93, source: "calibrated: total axial drag 6.85 kg/m at the 1.59 m/s design glide (C_D ≈ 0.43 on the 0.0314 m² frontal area) so that 3 L at 35° pitch flies at 2.5 kn (HSUG paper §2.3, §4.1); split with X_u_linear so the drag follows the ITTC-57 friction line in Reynolds number (hull length 2.7 m, ν = 1.19e-6 m²/s), exact at the design and sea-test speeds"}
    X_u_linear: {value: -1.47, source: "estimated: the linear part of the friction-law split of X_u|u| (drag per U² is 19.5 % higher at the 0.65 m/s sea-test glide than at 1.59 m/s, the ITTC-57 C_f ratio)"}
    Z_w: {value: -540.0, source: "estimated: paper's Z_uw (lift), as ½ρ S C_Lα summed over the assumed wing (S = 0.225 m², AR 3.6, Helmbold C_Lα = 3.7/rad: 420 kg/m), a cruciform tail pair (0.08 m², C_Lα ≈ 2.4: 100 kg/m) and viscous hull lift (½ρd² c_ydβ, c_ydβ ≈ 1: 20 kg/m)"}
    Z_w|w|: {value: -300.0, source: "estimated: hull cross-flow drag ½ρ C_dc d L with C_dc = 1.1, d = 0.2 m, L = 2.6 m"}
    Z_q: {value: -206.0, source: "estimated: paper's Z_uq without its added-mass part, Σ λ_i x_i over the lifting parts above (wing at x = -0.2 m, tail at -1.3 m, hull lift centre at +0.4 m)"}
    M_w: {value: -206.0, source: "estimated: paper's M_uw without the Munk moment (the core adds (Z_ẇ - X_u̇)-type terms from the added mass), Σ λ_i x_i as for Z_q; net of the core's Munk moment (123 - 3 kg) the vehicle is statically stable with a margin of about 0.16 m"}
    M_q: {value: -189.0, source: "estimated: paper's M_uq without its added-mass part, -Σ λ_i x_i² over the lifting parts (pitch damping, tail dominated)"}
    M_q|q|: {value: -160.0, source: "estimated: hull cross-flow ½ρ C_dc d ∫|x|³dx over ±1.3 m with C_dc = 1.1"}
    Y_v: {value: -120.0, source: "estimated: not in the paper (only X, Z, M are modelled); vertical tail pair (100 kg/m) plus hull lift (20 kg/m)"}
    Y_v|v|: {value: -300.0, source: "estimated: hull cross-flow drag, as Z_w|w|"}
    Y_r: {value: 122.0, source: "estimated: -Σ λ_i x_i for the vertical tail pair at -1.3 m and the hull lift centre at +0.4 m"}
    N_v: {value: 122.0, source: "estimated: -Σ λ_i x_i as Y_r; net of the core's Munk yaw moment the vehicle is weakly weathercock-stable"}
    N_r: {value: -172.0, source: "estimated: -Σ λ_i x_i² over the vertical tail pair and hull lift centre"}
    N_r|r|: {value: -160.0, source: "estimated: hull cross-flow, as M_q|q|"}
    K_p: {value: -45.0, source: "estimated: strip-theory roll damping of the assumed wing (lift per unit span 600 kg/m² over |y| = 0.1–0.45 m: 36 kg m) and the four tail fins (9 kg m)"}
    K_p|p|: {value: -1.0, source: "estimated: small cross-flow roll damping of wings and fins at low speed"}
moving_masses:
  - name: battery
    mass_kg: {value: 12.0, source: "estimated: battery pack mass not given (HSUG paper §2.2 eq. 3 m_m); about a fifth of the vehicle, typical of glider mass shifters"}
    origin_m: {value: [0.0, 0.0, 0.0], source: "estimated: HSUG paper eq. 5 with l_a = 0, the shifter centred on the CB"}
    translation:
      axis: {value: [1.0, 0.0, 0.0], source: "HSUG paper eq. 5: translation l_m changes x_m"}
      travel_m: {value: [-0.1, 0.1], source: "estimated: not given; ±0.1 m covers the steady glides from 20° to 55° pitch at full buoyancy"}
      trim_m: {value: 0.0, source: "estimated: with l_m = 0 the CG is directly below the CB (hull CG on the CB axis)"}
      max_rate_mps: {value: 0.01, source: "estimated: shifter speed not given; lead-screw drive of about 10 mm/s"}
      power_w: {value: 5.0, source: "estimated: one channel of the motion board's DC motor driver (HSUG paper §3)"}
    rotation:
      offset_m: {value: [0.0, 0.0, 0.04], source: "estimated: eccentric radius h_m of eq. 5 not given; pack centroid 40 mm below the axis of a 200 mm hull, so r_m = [l_m, -h_m sin φ_m, h_m cos φ_m]"}
      travel_deg: {value: [-90.0, 90.0], source: "estimated: rotation range not given"}
      max_rate_dps: {value: 20.0, source: "estimated: not given"}
      power_w: {value: 5.0, source: "estimated: second channel of the motion board's DC motor driver (HSUG paper §3)"}
buoyancy_engines:
  - name: piston
    kind: displacement
    position_m: {value: [0.11, 0.0, 0.0], source: "estimated: cylinder centroid 0.11 m ahead of the CB, placed so that with the battery at trim the full 3 L alone pitches the vehicle to about 35°, the pairing of HSUG paper §2.3; the paper sets pitch through the piston amount (§2.1, §4.1)"}
    range: {value: [-0.003, 0.003], source: "HSUG paper §2.3, §4.1: 3 L of buoyancy, read as ±3 L about neutral (see description)"}
    neutral_level: {value: 0.0, source: "estimated: neutral at mid-stroke (the hull's displaced mass is given there)"}
    rate:
      model: piston_pump
      displacement_m3_per_rev: {value: 2.78e-6, source: "calibrated: HSUG paper eq. 7, D chosen so D ω_nom η_v = 125 mL/s, which moves the ~1000 mL test stroke (§4.1, 25 mm ≈ 1000 mL) in the eight seconds the piston lags its command in the pool test (§4.1)"}
      nominal_speed_rps: {value: 50.0, source: "estimated: ω_nom of eq. 7 not given; 3000 rpm, a typical small DC pump motor"}
      volumetric_efficiency: {value: 0.9, source: "estimated: η_v of eq. 7 not given; typical small gear/piston pump at low pressure"}
      piston_area_m2: {value: 0.0227, source: "estimated: A of eq. 7 for a 170 mm bore inside the 200 mm hull; the paper's 25 mm ≈ 1000 mL would need 0.04 m² (226 mm bore, wider than the hull), so the volume is kept and the stroke is 44 mm per litre here"}
    resolution: {value: 2.0e-6, source: "estimated: linear-scale piston sensor (HSUG paper §2.1) at about 0.1 mm, 2 mL on this bore"}
    efficiency: {value: 0.5, source: "estimated: pump and motor"}
    move_power_w: {value: 15.0, source: "estimated: DC pump motor overhead at nominal speed, driven by the motion board's FET (HSUG paper §3)"}
battery:
  capacity_j: {value: 3.6e6, source: "estimated: capacity not given; 1 kWh, a 12 kg pack at about 80 Wh/kg"}
limits:
  max_depth_m: {value: 100.0, source: "estimated: no rating stated; the paper's speed simulation is for 100 m depth (§2.3)"}
  glide_speed_mps: {value: [0.3, 1.3], source: "estimated: horizontal speeds of this model from small buoyancy up to the 3 L design case"}
control:
  period_s: {value: 1.0, source: "estimated: a 1 s cycle, short against the pool test's 8 s piston lag (seed 003)"}
  physics_dt_s: {value: 0.1, source: "estimated: the small hull's pitch and roll respond within seconds in the 2.7 m pool"}
  pitch_kp: {value: 0.5, source: "estimated: the controller's normalised pitch gains (1 = the steady glide's own dx/dθ), tuned in simulation on the reference missions"}
  pitch_ki: {value: 0.02, source: "estimated: as pitch_kp"}
  pitch_kd: {value: 4.0, source: "estimated: as pitch_kp; damps the pitch swing at inflections"}
  speed_rate_per_s: {value: 0.2, source: "estimated: propelled speed errors close in about 5 s"}
headline: >
  With 3 L of net buoyancy the horizontal speed peaks at about 36° pitch and is 1.285 m/s at 35°
  (the paper's 2.5 kn at 35°, §2.3, §4.1). 1000 mL at 20° pitch descends at 0.246 m/s against
  the sea test's 0.23 m/s (§4.1), 7 % high: the model flies that dive at α ≈ 2.3°, so the path is
  steeper than the pitch, and the paper's figure comes from a short, unsteady dive in 7 m of
  water. The eq. 7 pump moves the 1000 mL test stroke in 8 s, the piston lag of the pool test.
