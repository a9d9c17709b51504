# lab: one large room of 6 m x 5 m with desks and cabinets (paper Experiment 2).
# Format: docs/WORLD_FORMAT.md.
name: lab
walls:
  - {a: [0, 0], b: [2, 0], height: 2.5, intensity: 0.768,
     posters: [{at: 0.125, width: 0.755, bottom: 0.701, height: 0.583, texture: leuvenA.jpg},
               {at: 1.357, width: 0.56, bottom: 0.777, height: 0.358, texture: fruits.jpg}]}
  - {a: [2, 0], b: [4, 0], height: 2.5, intensity: 0.649,
     posters: [{at: 0.106, width: 0.777, bottom: 0.905, height: 0.587, texture: text_defocus.jpg},
               {at: 1.385, width: 0.565, bottom: 0.778, height: 0.712, texture: cards.png}]}
  - {a: [4, 0], b: [6, 0], height: 2.5, intensity: 0.791,
     posters: [{at: 0.184, width: 0.985, bottom: 0.942, height: 0.665, texture: squirrel_cls.jpg}]}
  - {a: [6, 0], b: [6, 1.667], height: 2.5, intensity: 0.693,
     posters: [{at: 0.155, width: 0.507, bottom: 0.943, height: 0.528, texture: stuff.jpg},
               {at: 1.074, width: 0.449, bottom: 0.733, height: 0.584, texture: pic1.png}]}
  - {a: [6, 1.667], b: [6, 3.333], height: 2.5, intensity: 0.533,
     posters: [{at: 0.37, width: 0.725, bottom: 0.637, height: 0.842, texture: text_defocus.jpg}]}
  - {a: [6, 3.333], b: [6, 5], height: 2.5, texture: home.jpg, texture_scale: 2}
  - {a: [6, 5], b: [4, 5], height: 2.5, intensity: 0.598,
     posters: [{at: 0.143, width: 0.847, bottom: 0.576, height: 0.405, texture: imageTextN.png}]}
  - {a: [4, 5], b: [2, 5], height: 2.5, texture: HappyFish.jpg, texture_scale: 2.5}
  - {a: [2, 5], b: [0, 5], height: 2.5, texture: butterfly.jpg, texture_scale: 2}
  - {a: [0, 5], b: [0, 3.75], height: 2.5, texture: starry_night.jpg, texture_scale: 2}
  - {a: [0, 3.75], b: [0, 2.5], height: 2.5, intensity: 0.634,
     posters: [{at: 0.128, width: 0.41, bottom: 0.667, height: 0.784, texture: board.jpg},
               {at: 0.722, width: 0.478, bottom: 1.044, height: 0.458, texture: graf1.png}]}
  - {a: [0, 2.5], b: [0, 1.25], height: 2.5, texture: ellipses.jpg, texture_scale: 2}
  - {a: [0, 1.25], b: [0, 0], height: 2.5, texture: notes.png, texture_scale: 2}
boxes:
  - {center: [0.45, 4.3], size: [0.9, 0.6], angle_deg: 0, height: 0.75, texture: orange.jpg, texture_scale: 0.6}
  - {center: [5.4, 4.5], size: [1.2, 0.6], angle_deg: 0, height: 0.75, texture: aero3.jpg, texture_scale: 0.6}
  - {center: [5.7, 1.2], size: [0.5, 1.4], angle_deg: 0, height: 1.6, texture: pca_test1.jpg, texture_scale: 0.4}
  - {center: [2.2, 0.3], size: [1.4, 0.5], angle_deg: 0, height: 0.9, texture: imageTextN.png, texture_scale: 0.6}
  - {center: [3.2, 2.9], size: [0.6, 0.6], angle_deg: 20, height: 0.5, texture: HappyFish.jpg, texture_scale: 0.4}
rooms:
  - name: lab
    polygon: [[0, 0], [6, 0], [6, 5], [0, 5]]
    base_station: [1.2, 2.5, 0]
base:
  start: [1.2, 2.5, 0]
explorer:
  start: [2.2, 1.5, 0]
