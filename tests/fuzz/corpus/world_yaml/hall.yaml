# hall: an open area of 15 m x 15 m (the 225 m² a 12 m laser tracker covers, paper 1.4.3),
# with four pillars and some furniture. Format: sim/worlds/README.md.
name: hall
appearance: {ceiling_height: 3.5}
walls:
  - {a: [0, 0], b: [3, 0], height: 3.5, texture: left.jpg, texture_scale: 3.5}
  - {a: [3, 0], b: [6, 0], height: 3.5, intensity: 0.611,
     posters: [{at: 0.258, width: 0.465, bottom: 0.761, height: 0.726, texture: graf1.png},
               {at: 1.289, width: 0.984, bottom: 0.373, height: 0.583, texture: starry_night.jpg},
               {at: 2.464, width: 0.445, bottom: 0.557, height: 0.509, texture: chicky_512.png}]}
  - {a: [6, 0], b: [9, 0], height: 3.5, intensity: 0.692,
     posters: [{at: 0.272, width: 0.42, bottom: 0.431, height: 0.64, texture: HappyFish.jpg},
               {at: 0.871, width: 0.405, bottom: 0.557, height: 0.631, texture: pic3.png},
               {at: 1.526, width: 0.594, bottom: 0.948, height: 0.64, texture: fruits.jpg}]}
  - {a: [9, 0], b: [12, 0], height: 3.5, intensity: 0.565,
     posters: [{at: 0.316, width: 0.82, bottom: 1.029, height: 0.631, texture: board.jpg},
               {at: 1.413, width: 0.83, bottom: 0.431, height: 0.615, texture: starry_night.jpg}]}
  - {a: [12, 0], b: [15, 0], height: 3.5, texture: building.jpg, texture_scale: 3.5}
  - {a: [15, 0], b: [15, 3], height: 3.5, texture: leuvenA.jpg, texture_scale: 3.5}
  - {a: [15, 3], b: [15, 6], height: 3.5, texture: aero3.jpg, texture_scale: 3.5}
  - {a: [15, 6], b: [15, 9], height: 3.5, texture: pca_test1.jpg, texture_scale: 2.8}
  - {a: [15, 9], b: [15, 12], height: 3.5, intensity: 0.574,
     posters: [{at: 0.259, width: 0.684, bottom: 0.712, height: 0.667, texture: graf1.png},
               {at: 1.155, width: 0.467, bottom: 0.743, height: 0.441, texture: notes.png},
               {at: 2.184, width: 0.405, bottom: 0.729, height: 0.503, texture: starry_night.jpg}]}
  - {a: [15, 12], b: [15, 15], height: 3.5, texture: imageTextN.png, texture_scale: 3.5}
  - {a: [15, 15], b: [12.857, 15], height: 3.5, texture: smarties.png, texture_scale: 3.5}
  - {a: [12.857, 15], b: [10.714, 15], height: 3.5, texture: orange.jpg, texture_scale: 2.8}
  - {a: [10.714, 15], b: [8.571, 15], height: 3.5, texture: pic1.png, texture_scale: 2.8}
  - {a: [8.571, 15], b: [6.429, 15], height: 3.5, intensity: 0.727,
     posters: [{at: 0.184, width: 0.759, bottom: 0.712, height: 0.815, texture: stuff.jpg},
               {at: 1.417, width: 0.676, bottom: 1.059, height: 0.702, texture: pic3.png}]}
  - {a: [6.429, 15], b: [4.286, 15], height: 3.5, texture: pic3.png, texture_scale: 3.5}
  - {a: [4.286, 15], b: [2.143, 15], height: 3.5, texture: sudoku.png, texture_scale: 3.5}
  - {a: [2.143, 15], b: [0, 15], height: 3.5, intensity: 0.758,
     posters: [{at: 0.38, width: 0.91, bottom: 0.308, height: 0.618, texture: imageTextN.png}]}
  - {a: [0, 15], b: [0, 12.5], height: 3.5, texture: pic1.png, texture_scale: 2.8}
  - {a: [0, 12.5], b: [0, 10], height: 3.5, texture: basketball1.png, texture_scale: 3.5}
  - {a: [0, 10], b: [0, 7.5], height: 3.5, intensity: 0.763,
     posters: [{at: 0.32, width: 0.588, bottom: 0.739, height: 0.601, texture: aloeL.jpg},
               {at: 1.391, width: 0.505, bottom: 0.825, height: 0.74, texture: stuff.jpg}]}
  - {a: [0, 7.5], b: [0, 5], height: 3.5, texture: basketball1.png, texture_scale: 3.5}
  - {a: [0, 5], b: [0, 2.5], height: 3.5, texture: aero3.jpg, texture_scale: 3.5}
  - {a: [0, 2.5], b: [0, 0], height: 3.5, intensity: 0.53,
     posters: [{at: 0.389, width: 0.616, bottom: 0.879, height: 0.351, texture: rubberwhale1.png},
               {at: 1.549, width: 0.687, bottom: 0.816, height: 0.647, texture: baboon.jpg}]}
boxes:
  - {center: [5, 5], size: [0.5, 0.5], angle_deg: 0, height: 3.5, texture: butterfly.jpg, texture_scale: 0.6}
  - {center: [10, 5], size: [0.5, 0.5], angle_deg: 0, height: 3.5, texture: orange.jpg, texture_scale: 3.5}
  - {center: [5, 10], size: [0.5, 0.5], angle_deg: 0, height: 3.5, texture: pic1.png, texture_scale: 0.4}
  - {center: [10, 10], size: [0.5, 0.5], angle_deg: 0, height: 3.5, texture: HappyFish.jpg, texture_scale: 0.6}
  - {center: [1, 13.8], size: [1.6, 0.7], angle_deg: 0, height: 0.8, texture: box_in_scene.png, texture_scale: 0.4}
  - {center: [13.5, 1], size: [1.8, 0.8], angle_deg: 0, height: 1.1, texture: ellipses.jpg, texture_scale: 1.1}
  - {center: [12.8, 13.2], size: [1, 1], angle_deg: 45, height: 0.9, texture: fruits.jpg, texture_scale: 0.6}
  - {center: [2.5, 2], size: [1.2, 0.6], angle_deg: -30, height: 0.75, texture: notes.png, texture_scale: 0.75}
  - {center: [7.5, 12], size: [2, 0.6], angle_deg: 0, height: 0.8, texture: text_defocus.jpg, texture_scale: 0.4}
rooms:
  - name: hall
    polygon: [[0, 0], [15, 0], [15, 15], [0, 15]]
    base_station: [7.5, 7.5, 0]
base:
  start: [7.5, 7.5, 0]
explorer:
  start: [8.5, 7.5, 0]
