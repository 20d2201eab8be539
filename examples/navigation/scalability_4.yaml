# Scalability run (paper, Fig. 5): 4 robots start in the left room, 4 weld-bolt goals split between the rooms,
# costly unskilled work (a plan using unskilled work counts as a failure).
robots:
  num_of_robot: 4
  robot:
    robot0000:
      state: [-4.0, -4.0, 90, 0, 0]
      robot_radius: 0.3
      service: bolt, weld
      action_cost: [5, 50]
      ctr_parameter: [1.0, 0.0, 90.0, 2.5, 90.0]
    robot0001:
      state: [-2.5, -4.0, 90, 0, 0]
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [5, 50]
      ctr_parameter: [1.0, 0.0, 90.0, 2.5, 90.0]
    robot0002:
      state: [-4.0, -2.5, 90, 0, 0]
      robot_radius: 0.3
      service: bolt, weld
      action_cost: [5, 50]
      ctr_parameter: [1.0, 0.0, 90.0, 2.5, 90.0]
    robot0003:
      state: [-2.5, -2.5, 90, 0, 0]
      robot_radius: 0.3
      service: weld, bolt
      action_cost: [5, 50]
      ctr_parameter: [1.0, 0.0, 90.0, 2.5, 90.0]
goals:
  num_of_goals: 4
  goal:
    goal0000:
      corners: [[3.0, 3.0], [3.0, 4.0], [4.0, 4.0], [4.0, 3.0], [3.0, 3.0]]
      based: region
      shape: polygon
      service: weld, bolt
      service_type: single_task, single_task
    goal0001:
      corners: [[1.0, 3.3], [1.0, 4.3], [2.0, 4.3], [2.0, 3.3], [1.0, 3.3]]
      based: region
      shape: polygon
      service: weld, bolt
      service_type: single_task, single_task
    goal0002:
      corners: [[-4.0, 3.0], [-4.0, 4.0], [-3.0, 4.0], [-3.0, 3.0], [-4.0, 3.0]]
      based: region
      shape: polygon
      service: weld, bolt
      service_type: single_task, single_task
    goal0003:
      corners: [[-2.0, 3.3], [-2.0, 4.3], [-1.0, 4.3], [-1.0, 3.3], [-2.0, 3.3]]
      based: region
      shape: polygon
      service: weld, bolt
      service_type: single_task, single_task
environment:
  num_of_samples: 500
  bounds: -5, -5, 5, 5
  obstacles:
    obstacle0000:
      corners: [[-0.5, -5.0], [-0.5, -0.5], [0.5, -0.5], [0.5, -5.0], [-0.5, -5.0]]
      shape: polygon
    obstacle0001:
      corners: [[-0.5, 0.5], [-0.5, 5.0], [0.5, 5.0], [0.5, 0.5], [-0.5, 0.5]]
      shape: polygon
    obstacle0002:
      corners: [[-2.5, 1.2], [-2.5, 2.0], [-1.8, 2.0], [-1.8, 1.2], [-2.5, 1.2]]
      shape: polygon
    obstacle0003:
      corners: [[1.8, 1.2], [1.8, 2.0], [2.5, 2.0], [2.5, 1.2], [1.8, 1.2]]
      shape: polygon
