# Scenario 2 of the paper with injected faults (docs/mission.md, "Faults"): what is flown must stay
# certified and the mission must recover.
#  - UAV 1's plans at 40 s fail (solver): it flies the certified safe piece in its 40-50 s window.
#  - No measurement taken in 60-75 s arrives, and the target turns north at 62 s unseen.
#  - UAV 0 never hears UAV 2; UAV 1 does not hear UAV 2 in 20-90 s.
#  - The target jumps 15 m east, 10 m north at 100 s (a tracking glitch).
# Run it with `vigil run examples/scenarios/faults.yaml --out out/faults`.
name: faults
seed: 1              # entry angles on the outer circle are drawn from this seed
duration: 120        # T, s

uav:
  initial:           # position m, heading rad, speed m/s, turn rate rad/s (Eq. 6)
    - {position: [0, 0], heading: 0, speed: 3, turn_rate: 0}
    - {position: [0, 25], heading: 0, speed: 3, turn_rate: 0}
    - {position: [0, 50], heading: 0, speed: 3, turn_rate: 0}
  limits:
    speed_min: 1         # v_min, m/s (Eq. 7)
    speed_max: 10        # v_max, m/s (Eq. 7)
    turn_rate_max: 0.6   # ω_max, rad/s (Eq. 8)
    separation_min: 1    # D_s, m (Eq. 9)
  camera:
    half_angle: 0.17453292519943295   # β = 10° (≈ 0.1745 rad): the target stays in this cone
                                      # while a UAV monitors

monitoring:
  first_start: 30        # t_1, s
  window: 10             # T_Δ, s
  outer_radius: 75       # R_O, m
  no_fly_radius: 5       # R_T, m (Eq. 10)
  monitoring_speed: 3    # v_m, m/s
  replan_threshold: 5    # ε, m

target:
  initial: {position: [25, 25], heading: 0, speed: 0, turn_rate: 0}
  commands:
    - {t: 1, speed: 3}   # from t = 1 s on: 3 m/s, heading unchanged (0 rad, east)
    - {t: 62, heading: 1.5707963267948966}   # turns north while no measurement arrives
    - {t: 100, jump: [15, 10]}               # a jump: 15 m east, 10 m north
  measurement:
    period: 1            # the UAVs measure the target once per second
  prediction: point      # point-mass density of speed and heading (the measured values)

faults:
  - {kind: solver_failure, uav: 1, from: 40, to: 40.5}
  - {kind: measurement_loss, from: 60, to: 75}
  - {kind: broadcast_loss, uav: 0, sender: 2, from: 0, to: 120}
  - {kind: broadcast_loss, uav: 1, sender: 2, from: 20, to: 90}
