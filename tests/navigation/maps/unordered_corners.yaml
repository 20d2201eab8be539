# Polygons whose corners are not listed in order around them (the authors' loader tries
# orderings until the polygon is valid), and a rectangle obstacle.
robots:
  num_of_robot: 2
  robot:
    robot0000:
      state: [-4.0, -4.0, 90, 0, 0]
      robot_radius: 0.3
      service: weld
      action_cost: [5]
    robot0001:
      state: [4.0, -4.0, 90, 0, 0]
      robot_radius: 0.3
      service: weld
      action_cost: [5]
goals:
  num_of_goals: 1
  goal:
    goal0000:
      corners:  # a bow tie in this order
      - [3.5, 2.5]
      - [4.5, 4.5]
      - [3.5, 4.5]
      - [4.5, 2.5]
      - [3.5, 2.5]
      based: region
      shape: polygon
      service: weld
      service_type: single_task
environment:
  num_of_samples: 400
  bounds: -5, -5, 5, 5
  obstacles:
    obstacle0000:  # a square listed across its diagonals
      shape: polygon
      corners:
      - [-1.0, -1.0]
      - [1.0, 1.0]
      - [1.0, -1.0]
      - [-1.0, 1.0]
    obstacle0001:
      shape: rectangle
      center: [-3.0, 2.0]
      length: 2.0
      width: 0.5
      rotation: 90
