stations:
  - name: room1
    pose: [2.0, 2.0, 0]
    area: [[0, 0], [4, 0], [4, 4], [0, 4]]
  - name: room2
    pose: [4.1, 2.0, 90]
