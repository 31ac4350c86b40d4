name: full
seed: 18446744073709551615
duration: 90
uav:
  initial:
    - {position: [0, 0], heading: 0.5, speed: 3, turn_rate: 0.1}
    - {position: [0, 25], heading: -0.5, speed: 4, turn_rate: 0}
    - {position: [0, 50], heading: 0, speed: 3, turn_rate: -0.1}
  limits: {speed_min: 1, speed_max: 10, turn_rate_max: 0.6, separation_min: 1}
  camera: {half_angle: 0.2}
monitoring: {first_start: 30, window: 10, outer_radius: 75, no_fly_radius: 5,
             monitoring_speed: 3, replan_threshold: 5, min_replan_horizon: 1.5, end_clearance: auto}
target:
  initial: {position: [25, 25], heading: 0, speed: 1, turn_rate: 0}
  commands: [{t: 1, speed: 3}, {t: 40, turn_rate: 0.05}, {t: 60, heading: -1.5}]
  random: {enabled: true, mean_interval: 7.25, speed_min: 0, speed_max: 2.5, turn_rate_max: 0.2,
           stop_probability: 0.125, start: 20}
  measurement: {period: 0.5, position_noise: 0.5, heading_noise: 0.01, speed_noise: 0.1,
                turn_rate_noise: 0.01, latency: 0.25}
  prediction:
    speed: {kind: gaussian, width: 0.3}
    heading: {kind: uniform, width: 0.1}
    correlation: 0
    use_turn_rate: false
    tolerance: 0.0001
    max_degree: 9
    quadrature_nodes: 24
planner: {degree: 9, pieces: 4, clearance_pieces: 8, backend: interior-point,
          backup_backend: none, max_attempts: 5, screening_margin: .inf}
metrics: {sample_period: 0.02}
variations:
  uavs: 3
  start_jitter: 5
  limits: {speed_max: [9, 11]}
  random_target: {probability: 0.5, turn_rate_max: [0, 1]}
