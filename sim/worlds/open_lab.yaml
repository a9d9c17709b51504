# open_lab: a 9.2 m x 8.2 m lab whose open floor of 6 m x 5 m is mapped, 1.6 m clear of every
# wall, with cabinets and desks in the corners and one low table on it (paper
# Experiment 2: "a single large room", "to map a larger open area"). `lab` is the same area
# mapped wall to wall. Format: docs/WORLD_FORMAT.md.
name: open_lab
walls:
  - {a: [0, 0], b: [2.3, 0], height: 2.5, texture: building.jpg, texture_scale: 2}
  - {a: [2.3, 0], b: [4.6, 0], height: 2.5, intensity: 0.649,
     posters: [{at: 0.15, width: 0.9, bottom: 0.1, height: 0.75, texture: text_defocus.jpg},
               {at: 1.25, width: 0.9, bottom: 0.3, height: 0.9, texture: cards.png}]}
  - {a: [4.6, 0], b: [6.9, 0], height: 2.5, texture: squirrel_cls.jpg, texture_scale: 2}
  - {a: [6.9, 0], b: [9.2, 0], height: 2.5, texture: left.jpg, texture_scale: 2.2}
  - {a: [9.2, 0], b: [9.2, 2.05], height: 2.5, texture: stuff.jpg, texture_scale: 2}
  - {a: [9.2, 2.05], b: [9.2, 4.1], height: 2.5, intensity: 0.693,
     posters: [{at: 0.1, width: 0.85, bottom: 0.15, height: 0.8, texture: pic1.png},
               {at: 1.05, width: 0.9, bottom: 0.25, height: 0.85, texture: graf1.png}]}
  - {a: [9.2, 4.1], b: [9.2, 6.15], height: 2.5, texture: home.jpg, texture_scale: 2}
  - {a: [9.2, 6.15], b: [9.2, 8.2], height: 2.5, texture: aero1.jpg, texture_scale: 2}
  - {a: [9.2, 8.2], b: [6.9, 8.2], height: 2.5, texture: imageTextN.png, texture_scale: 2}
  - {a: [6.9, 8.2], b: [4.6, 8.2], height: 2.5, texture: HappyFish.jpg, texture_scale: 2.2}
  - {a: [4.6, 8.2], b: [2.3, 8.2], height: 2.5, intensity: 0.598,
     posters: [{at: 0.1, width: 1.0, bottom: 0.1, height: 0.8, texture: leuvenA.jpg},
               {at: 1.2, width: 0.95, bottom: 0.3, height: 0.85, texture: fruits.jpg}]}
  - {a: [2.3, 8.2], b: [0, 8.2], height: 2.5, texture: butterfly.jpg, texture_scale: 2}
  - {a: [0, 8.2], b: [0, 6.15], height: 2.5, texture: starry_night.jpg, texture_scale: 2}
  - {a: [0, 6.15], b: [0, 4.1], height: 2.5, intensity: 0.634,
     posters: [{at: 0.1, width: 0.9, bottom: 0.15, height: 0.85, texture: board.jpg},
               {at: 1.1, width: 0.85, bottom: 0.2, height: 0.8, texture: baboon.jpg}]}
  - {a: [0, 4.1], b: [0, 2.05], height: 2.5, texture: ellipses.jpg, texture_scale: 2}
  - {a: [0, 2.05], b: [0, 0], height: 2.5, texture: notes.png, texture_scale: 2}
boxes:
  # Corners: outside the open floor's rows and columns, so no view along an axis faces them.
  - {center: [0.7, 0.6], size: [1.2, 0.8], angle_deg: 0, height: 1.6, texture: pca_test1.jpg, texture_scale: 0.4}
  - {center: [8.3, 0.7], size: [1.4, 0.8], angle_deg: 0, height: 0.75, texture: box_in_scene.png, texture_scale: 0.6}
  - {center: [8.5, 7.4], size: [0.9, 1.2], angle_deg: 0, height: 1.6, texture: orange.jpg, texture_scale: 0.6}
  - {center: [0.8, 7.5], size: [1.2, 0.8], angle_deg: 0, height: 0.75, texture: aero3.jpg, texture_scale: 0.6}
  # The open floor: a low table the camera cannot see over, far from the base so that it
  # hides little of the floor from the tracker.
  - {center: [6.5, 5.5], size: [0.6, 0.6], angle_deg: 20, height: 0.5, texture: smarties.png, texture_scale: 0.4}
rooms:
  - name: open_floor
    polygon: [[1.6, 1.6], [7.6, 1.6], [7.6, 6.6], [1.6, 6.6]]
    base_station: [2.2, 2.2, 0]
base:
  start: [2.2, 2.2, 0]
explorer:
  start: [1.75, 1.8, 0]
