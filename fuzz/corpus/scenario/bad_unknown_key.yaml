# Scenario 2 of the paper (Kielas-Jensen et al., Section 4): the target starts moving.
#
# Three fixed-wing UAVs start at (0, 0), (0, 25) and (0, 50) m, heading 0 rad at 3 m/s, not
# turning. From t_1 = 30 s they take turns monitoring the target for T_Δ = 10 s each (UAV 0:
# 30-40 s, 60-70 s, 90-100 s; UAV 1: 40-50 s, ...; UAV 2: 50-60 s, ...) for 120 s. The target
# waits at (25, 25) m heading 0 rad and drives off east at 3 m/s from t = 1 s. The UAVs measure
# it once per second: as soon as a measurement shows it moving, the predicted target leaves the
# ε = 5 m replanning radius and the flights are replanned with their original hand-off times (the
# paper's Fig. 3). (The paper's text lists an initial speed of 3 m/s that the target "starts
# moving with" at t = 1 s; here it is at rest until then, and the command starts it.)
# Keys and defaults: docs/scenario.md. Run it with `vigil run examples/scenarios/scenario2.yaml
# --out out/scenario2`.
name: scenario2
seed: 1              # entry angles on the outer circle are drawn from this seed
duration: 120        # T, s

uav:
  initial:           # position m, heading rad, speed m/s, turn rate rad/s (Eq. 6)
    - {position: [0, 0], heading: 0, speed: 3, turn_rate: 0}
    - {position: [0, 25], heading: 0, speed: 3, turn_rate: 0}
    - {position: [0, 50], heading: 0, speed: 3, turn_rate: 0}
  limits:
    speed_min: 1         # v_min, m/s (Eq. 7)
    speed_mx: 10        # v_max, m/s (Eq. 7)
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
  measurement:
    period: 1            # the UAVs measure the target once per second
  prediction: point      # point-mass density of speed and heading (the measured values)
