# two_rooms: a lab split into two 4 m x 4 m rooms by room dividers with an open doorway,
# and a cable on the floor of the second room (paper Experiment 1, Fig. 1.7). The base maps
# room 1 from its centre, then moves to the doorway threshold to map room 2.
# Format: sim/worlds/README.md.
name: two_rooms
walls:
  - {a: [0, 0], b: [2, 0], height: 2.5, intensity: 0.777,
     posters: [{at: 0.24, width: 0.705, bottom: 0.407, height: 0.673, texture: left.jpg},
               {at: 1.308, width: 0.642, bottom: 0.63, height: 0.452, texture: messi5.jpg}]}
  - {a: [2, 0], b: [4, 0], height: 2.5, intensity: 0.708,
     posters: [{at: 0.113, width: 0.989, bottom: 0.806, height: 0.881, texture: pca_test1.jpg}]}
  - {a: [4, 0], b: [6, 0], height: 2.5, intensity: 0.519,
     posters: [{at: 0.111, width: 0.928, bottom: 0.911, height: 0.68, texture: basketball1.png},
               {at: 1.387, width: 0.563, bottom: 0.794, height: 0.636, texture: aloeL.jpg}]}
  - {a: [6, 0], b: [8, 0], height: 2.5, texture: box_in_scene.png, texture_scale: 2.5}
  - {a: [8, 0], b: [8, 2], height: 2.5, intensity: 0.752,
     posters: [{at: 0.312, width: 0.589, bottom: 0.496, height: 0.476, texture: baboon.jpg},
               {at: 1.305, width: 0.465, bottom: 0.497, height: 0.409, texture: baboon.jpg}]}
  - {a: [8, 2], b: [8, 4], height: 2.5, intensity: 0.5,
     posters: [{at: 0.163, width: 0.946, bottom: 1.083, height: 0.608, texture: Blender_Suzanne1.jpg},
               {at: 1.448, width: 0.502, bottom: 0.824, height: 0.459, texture: rubberwhale1.png}]}
  - {a: [8, 4], b: [6.4, 4], height: 2.5, intensity: 0.727,
     posters: [{at: 0.135, width: 0.548, bottom: 0.301, height: 0.406, texture: aloeL.jpg},
               {at: 0.913, width: 0.637, bottom: 0.412, height: 0.596, texture: leuvenA.jpg}]}
  - {a: [6.4, 4], b: [4.8, 4], height: 2.5, intensity: 0.618,
     posters: [{at: 0.397, width: 0.4, bottom: 1.079, height: 0.825, texture: pic3.png},
               {at: 1.084, width: 0.466, bottom: 0.585, height: 0.466, texture: digits.png}]}
  - {a: [4.8, 4], b: [3.2, 4], height: 2.5, texture: messi5.jpg, texture_scale: 2.5}
  - {a: [3.2, 4], b: [1.6, 4], height: 2.5, intensity: 0.503,
     posters: [{at: 0.283, width: 0.898, bottom: 0.313, height: 0.562, texture: text_defocus.jpg}]}
  - {a: [1.6, 4], b: [0, 4], height: 2.5, texture: digits.png, texture_scale: 2.5}
  - {a: [0, 4], b: [0, 2], height: 2.5, intensity: 0.788,
     posters: [{at: 0.245, width: 0.745, bottom: 0.405, height: 0.827, texture: messi5.jpg},
               {at: 1.28, width: 0.537, bottom: 0.867, height: 0.686, texture: pca_test1.jpg}]}
  - {a: [0, 2], b: [0, 0], height: 2.5, intensity: 0.559,
     posters: [{at: 0.385, width: 0.929, bottom: 0.608, height: 0.682, texture: aero3.jpg}]}
  # Room dividers with the open doorway at y in [1.5, 2.5].
  - {a: [4, 0], b: [4, 1.5], height: 1.8, texture: Blender_Suzanne1.jpg, texture_scale: 1.8}
  - {a: [4, 2.5], b: [4, 4], height: 1.8, intensity: 0.647,
     posters: [{at: 0.256, width: 0.958, bottom: 0.327, height: 0.887, texture: ela_original.jpg}]}
boxes:
  - {center: [0.5, 3.4], size: [0.8, 0.5], angle_deg: 0, height: 0.75, texture: baboon.jpg, texture_scale: 0.6}
  - {center: [3.3, 0.4], size: [1, 0.5], angle_deg: 0, height: 0.75, texture: text_defocus.jpg, texture_scale: 0.4}
  - {center: [7.5, 3.2], size: [0.6, 1.2], angle_deg: 0, height: 1.2, texture: fruits.jpg, texture_scale: 0.4}
  - {center: [6.6, 0.35], size: [0.7, 0.45], angle_deg: 0, height: 0.6, texture: box_in_scene.png, texture_scale: 0.6}
hazards:
  - {a: [5.6, 0.3], b: [6.2, 3.7], heading_jolt_deg: 4}
doorways:
  - {center: [4, 2], width: 1.0}
rooms:
  - name: room1
    polygon: [[0, 0], [4, 0], [4, 4], [0, 4]]
    base_station: [2.0, 2.0, 0]
  - name: room2
    polygon: [[4, 0], [8, 0], [8, 4], [4, 4]]
    base_station: [4.1, 2.0, 0]
base:
  start: [2.0, 2.0, 0]
explorer:
  start: [1.0, 1.0, 0]
