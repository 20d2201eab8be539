# Scenario III (paper): 20 m x 10 m, a long narrow passage (10 m long, 1 m wide), costly unskilled work.
# Predicted: no unskilled work; each robot crosses once, the crossings sequenced (never both in the passage).
robots:
  num_of_robot: 2
  robot:
    robot0000:
      state: [-8.0, -4.0, 90, 0, 0]
      robot_radius: 0.3
      service: bolt, weld
      action_cost: [5, 100]
      ctr_parameter: [1.0, 0.0, 90.0, 2.5, 90.0]
    robot0001:
      state: [8.0, -4.0, 90, 0, 0]
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [5, 100]
      ctr_parameter: [1.0, 0.0, 90.0, 2.5, 90.0]
goals:
  num_of_goals: 2
  goal:
    goal0000:
      corners: [[8.0, 3.0], [8.0, 4.0], [9.0, 4.0], [9.0, 3.0], [8.0, 3.0]]
      based: region
      shape: polygon
      service: weld, bolt
      service_type: single_task, single_task
    goal0001:
      corners: [[-9.0, 3.0], [-9.0, 4.0], [-8.0, 4.0], [-8.0, 3.0], [-9.0, 3.0]]
      based: region
      shape: polygon
      service: weld, bolt
      service_type: single_task, single_task
environment:
  num_of_samples: 700
  bounds: -10, -5, 10, 5
  obstacles:
    obstacle0000:
      corners: [[-5.0, -5.0], [-5.0, -0.5], [5.0, -0.5], [5.0, -5.0], [-5.0, -5.0]]
      shape: polygon
    obstacle0001:
      corners: [[-5.0, 0.5], [-5.0, 5.0], [5.0, 5.0], [5.0, 0.5], [-5.0, 0.5]]
      shape: polygon
    obstacle0002:
      corners: [[-7.0, 1.2], [-7.0, 2.0], [-6.2, 2.0], [-6.2, 1.2], [-7.0, 1.2]]
      shape: polygon
    obstacle0003:
      corners: [[6.2, 1.2], [6.2, 2.0], [7.0, 2.0], [7.0, 1.2], [6.2, 1.2]]
      shape: polygon
