# The paper's straight-section experiment (section 4, Fig. 4): a 10 m x 2 m
# aisle along x, obstacles of radius 0.5 m at (3, -0.58) and (6.5, 0.7).
# The AGV starts on the path at the aisle start; the local target is 9 m
# ahead, so the run passes both obstacles.
name: paper-straight
aisle_width: 2.0
path:
  - [0.0, 0.0]
  - [10.0, 0.0]
start: {x: 0.0, y: 0.0, theta: 0.0}
obstacles:
  - {x: 3.0, y: -0.58, r: 0.5}
  - {x: 6.5, y: 0.7, r: 0.5}
goal_distance: 9.0
seed: 1
