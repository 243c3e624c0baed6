# The paper's turning-section experiment (section 4, Fig. 5), obstacles of
# radius 0.5 m at (3, 0.5) and (4.9, 1.8). The paper does not give the turn's
# geometry; this reconstruction is consistent with those points:
# straight along x to x = 3.5, a 90-degree left arc of radius 2 m (centre
# (3.5, 2)), then straight up along x = 5.5. The first obstacle sits 0.5 m left
# of the straight; the second 0.59 m inside the arc (1.41 m from its centre).
name: paper-turn
aisle_width: 2.0
path:
  - [0.0, 0.0]
  - [3.5, 0.0]
  - {arc: {radius: 2.0, angle_deg: 90}}
  - [5.5, 6.0]
start: {x: 0.0, y: 0.0, theta: 0.0}
obstacles:
  - {x: 3.0, y: 0.5, r: 0.5}
  - {x: 4.9, y: 1.8, r: 0.5}
goal_distance: 8.0
seed: 2
