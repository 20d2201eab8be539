# A map with an empty obstacle list and goals 'based: obstacle' (as the authors' Trolley maps):
# read as a map without obstacles, with warnings.
robots:
  num_of_robot: 1
  robot:
    robot0000:
      state: [-1.5, -2.5, 90, 0, 0]
      robot_radius: 0.3
      service: weld
      action_cost: [5, 5]
      ctr_parameter: [1.0, 0.0, 90.0, 2.5, 90.0]
goals:
  num_of_goals: 2
  goal:
    goal0000:
      corners:
      - [-2.0, 1.0]
      - [0.0, 1.0]
      - [0.0, 0.0]
      - [-2.0, 0.0]
      - [-2.0, 1.0]
      based: obstacle
      shape: polygon
      service: weld
      service_type: single_task
    goal0001:
      corners:
      - [1.0, 1.0]
      - [3.0, 1.0]
      - [3.0, 0.0]
      - [1.0, 0.0]
      - [1.0, 1.0]
      based: region
      shape: polygon
      service: weld
      service_type: single_task

environment:
  num_of_samples: 300
  bounds: -3, -3, 3, 2
  obstacles:

