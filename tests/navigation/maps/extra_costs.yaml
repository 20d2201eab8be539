# A random scene whose robots list more action costs than services (the authors' 4r_16t
# does this): the extra costs are ignored, with a warning.
random:
  bounds: -5, -5, 5, 5
  number_of_samples: 500
  max_num_goals: 2
  max_num_obstacles: 2
  max_polygon: 6
  diameter: 1.0
robots:
  num_of_robot: 2
  robot:
    robot0000:
      robot_radius: 0.3 # [m]
      service: taska, taskb
      action_cost: [1.0, 15.0, 30.0, 60.0]
    robot0001:
      robot_radius: 0.3 # [m]
      service: taska, taskb
      action_cost: [60.0, 1.0, 15.0, 30.0]
