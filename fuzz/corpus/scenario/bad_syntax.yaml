name: x
seed: 1
uav: [
