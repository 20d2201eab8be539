# Optional keys misspelt: each is ignored with a warning naming the nearest known key.
robots:
  num_of_robot: 2
  robot:
    robot0000:
      state: [-4.0, -4.0, 90, 0, 0]
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [5, 20]
      ctr_paramter: [0.5, 0.0, 90.0, 2.5, 90.0]
    robot0001:
      state: [4.0, -4.0, 90, 0, 0]
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [20, 5]
goals:
  num_of_goals: 1
  goal:
    goal0000:
      corners: [[-0.5, 3.5], [-0.5, 4.5], [0.5, 4.5], [0.5, 3.5], [-0.5, 3.5]]
      based: region
      shape: polygon
      service: weld, bolt
      service_typ: single_task, single_task
      oder: [weld-bolt]
environment:
  num_of_samples: 400
  bounds: -5, -5, 5, 5
