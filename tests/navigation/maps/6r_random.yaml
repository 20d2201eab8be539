# A random scene of six robots (weld and bolt, each skilled at one), up to 8 goals and 5 obstacles;
# its name starts with a digit (not a PDDL symbol).
random:
  bounds: -5, -5, 6, 6
  number_of_samples: 500
  max_num_goals: 8
  max_num_obstacles: 5
  max_polygon: 6
  diameter: 1.0
robots:
  num_of_robot: 6
  robot:
    robot0000:
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [5.0, 30.0]
    robot0001:
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [30.0, 5.0]
    robot0002:
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [5.0, 30.0]
    robot0003:
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [30.0, 5.0]
    robot0004:
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [5.0, 30.0]
    robot0005:
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [30.0, 5.0]
