# Scenario IV (paper): a passage wide enough for two robots (2 m), costly unskilled work.
# Predicted: no unskilled work; both robots cross, at the same time (the wide region gets two lanes, one token each).
robots:
  num_of_robot: 2
  robot:
    robot0000:
      state: [-3.0, -4.0, 90, 0, 0]
      robot_radius: 0.3
      service: bolt, weld
      action_cost: [5, 50]
      ctr_parameter: [1.0, 0.0, 90.0, 2.5, 90.0]
    robot0001:
      state: [3.0, -4.0, 90, 0, 0]
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [5, 50]
      ctr_parameter: [1.0, 0.0, 90.0, 2.5, 90.0]
goals:
  num_of_goals: 2
  goal:
    goal0000:
      corners: [[3.0, 3.0], [3.0, 4.0], [4.0, 4.0], [4.0, 3.0], [3.0, 3.0]]
      based: region
      shape: polygon
      service: weld, bolt
      service_type: single_task, single_task
    goal0001:
      corners: [[-4.0, 3.0], [-4.0, 4.0], [-3.0, 4.0], [-3.0, 3.0], [-4.0, 3.0]]
      based: region
      shape: polygon
      service: weld, bolt
      service_type: single_task, single_task
environment:
  num_of_samples: 500
  bounds: -5, -5, 5, 5
  obstacles:
    obstacle0000:
      corners: [[-0.5, -5.0], [-0.5, -1.0], [0.5, -1.0], [0.5, -5.0], [-0.5, -5.0]]
      shape: polygon
    obstacle0001:
      corners: [[-0.5, 1.0], [-0.5, 5.0], [0.5, 5.0], [0.5, 1.0], [-0.5, 1.0]]
      shape: polygon
    obstacle0002:
      corners: [[-2.5, 1.2], [-2.5, 2.0], [-1.8, 2.0], [-1.8, 1.2], [-2.5, 1.2]]
      shape: polygon
    obstacle0003:
      corners: [[1.8, 1.2], [1.8, 2.0], [2.5, 2.0], [2.5, 1.2], [1.8, 1.2]]
      shape: polygon
