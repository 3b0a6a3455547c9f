# Frontal sled, generic 50 km/h half-sine pulse, the F05 with a three-point belt
# (lap-sash, retractor with pretensioner and 4 kN load limiter), unaware occupant.
name: sled_halfsine_3pt_f05_unaware
description: "F05, three-point belt, 50 km/h half-sine, unaware"
sim:
  duration_s: 0.2
  settle_s: 6.0         # longest settle; it ends once the occupant is at rest (sim.settle_*)
  dt_s: 0.00025       # the chin meets the chest at about 2.5 m/s: at 0.5 ms its first touch put the head peak 6.9 % below h/2's (README Results)
  iterations: 30      # QuickStep
materials: ../configs/materials.yaml
restraint_data: ../configs/restraints/belt_webbing.yaml
environment: ../configs/environments/rigid_seat_f05.yaml
vehicle: {name: sled, mass_kg: 40, com_m: [0, 0, 0.3], inertia_kg_m2: [5, 5, 5]}
motion:
  mode: sled
  drive: kinematic
  velocity_m_s: [13.889, 0, 0]
  pulse: ../configs/pulses/halfsine_50kmh.yaml
occupants:
  - name: f05
    body: ../configs/bodies/f05.yaml
    joint_model: ../configs/joints/m50.yaml
    mesh_geoms: head_only   # fitted primitives elsewhere: about 5x faster collision against the seat
    # relaxed, not limp: the neck, trunk and hips keep their postural tone (awareness.h
    # relaxed_tone; README "What is modelled": relaxed postural tone); without it the F05 slumped 0.24 m sideways in
    # the settle and its head swung into the seat back, a glancing strike that did not converge
    awareness: {initial: unaware, relaxed_tone: 2}
    seat: driver
    posture: {hip_l: [90, 0, 0], hip_r: [90, 0, 0], knee_l: [90], knee_r: [90], shoulder_l: [20, 5, 0], shoulder_r: [20, 5, 0], elbow_l: [60], elbow_r: [60]}
belts:
  - name: belt3
    webbing: polyester_standard
    retractor: pretensioner_2kN_limiter_4kN
    preload_N: 20
    path:
      - {anchor: [-0.20, 0.27, 0.42]}
      - {occupant: asis_l}
      - {occupant: asis_r}
      - {ring: [-0.15, -0.22, 0.47], friction: buckle_tongue}
      - {occupant: sternum}
      - {occupant: clavicle_l}
      - {ring: [-0.30, 0.26, 1.15], friction: d_ring}
      - {anchor: [-0.30, 0.28, 0.55]}
cameras:
  - {name: side, mount: vehicle, position_m: [0.15, -3.0, 0.75], look_at_m: [0.1, 0, 0.7], fps: 500}
