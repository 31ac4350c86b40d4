# A randomised campaign around the paper's Scenario 2 (docs/campaign.md): every seed flies a
# different mission — 2 to 8 UAVs with jittered starts, random limits and window, a target that
# starts at a random speed and heading and (with probability 0.8) makes random manoeuvres, some
# turning faster than the UAVs can (up to 1.5 rad/s against turn_rate_max 0.4-0.9), and noisy,
# delayed measurements.
#   vigil campaign examples/scenarios/campaign.yaml --seeds 1:100 --out out/campaign.jsonl
#   vigil run examples/scenarios/campaign.yaml --seed 17 --out out/seed17   # one of them again
name: campaign
seed: 1
duration: 120

uav:
  initial:
    - {position: [0, 0], heading: 0, speed: 3, turn_rate: 0}
    - {position: [0, 25], heading: 0, speed: 3, turn_rate: 0}
    - {position: [0, 50], heading: 0, speed: 3, turn_rate: 0}
  limits: {speed_min: 1, speed_max: 10, turn_rate_max: 0.6, separation_min: 1}

monitoring: {first_start: 30, window: 10, outer_radius: 75, no_fly_radius: 5,
             monitoring_speed: 3, replan_threshold: 5}

target:
  initial: {position: [25, 25], heading: 0, speed: 0, turn_rate: 0}
  random: {start: 2, mean_interval: 10, speed_max: 3, turn_rate_max: 0.2}
  measurement: {period: 1}
  prediction: point

variations:
  uavs: [2, 8]
  start_jitter: 20
  heading_jitter: 3.14159
  limits: {speed_min: [0.8, 1.5], speed_max: [8, 12], turn_rate_max: [0.4, 0.9],
           separation_min: [0.5, 2]}
  monitoring: {window: [10, 20]}
  target: {speed: [0, 3], heading: [-3.14159, 3.14159]}
  random_target: {probability: 0.8, mean_interval: [4, 20], speed_max: [0, 5],
                  turn_rate_max: [0, 1.5], stop_probability: [0, 0.3]}
  measurement: {position_noise: [0, 1], heading_noise: [0, 0.05], speed_noise: [0, 0.2],
                turn_rate_noise: [0, 0.05], latency: [0, 0.5]}
