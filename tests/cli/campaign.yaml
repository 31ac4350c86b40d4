# A small campaign for the command-line tests: the paper's Scenario 2 for 60 s with jittered
# starts and a random target speed.
name: cli-campaign
seed: 1
duration: 60
uav:
  initial:
    - {position: [0, 0], heading: 0, speed: 3, turn_rate: 0}
    - {position: [0, 25], heading: 0, speed: 3, turn_rate: 0}
    - {position: [0, 50], heading: 0, speed: 3, turn_rate: 0}
target:
  initial: {position: [25, 25], heading: 0, speed: 0, turn_rate: 0}
  commands: [{t: 1, speed: 3}]
variations:
  start_jitter: 5
  heading_jitter: 0.3
  target: {heading: [-0.5, 0.5]}
