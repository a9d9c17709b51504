# tiny_field: the tiny room with a radiation field of two sources, for the property mapper.
# Format: docs/WORLD_FORMAT.md.
name: tiny_field
walls:
  - {a: [0, 0], b: [2.5, 0], height: 2.5, texture: building.jpg, texture_scale: 1.2}
  - {a: [2.5, 0], b: [2.5, 2], height: 2.5, texture: fruits.jpg, texture_scale: 0.8}
  - {a: [2.5, 2], b: [0, 2], height: 2.5, intensity: 0.7,
     posters: [{at: 0.4, width: 0.8, bottom: 0.6, height: 0.6, texture: starry_night.jpg},
               {at: 1.5, width: 0.6, bottom: 0.5, height: 0.8, texture: baboon.jpg}]}
  - {a: [0, 2], b: [0, 0], height: 2.5, texture: board.jpg, texture_scale: 0.9}
boxes:
  - {center: [2.1, 1.65], size: [0.5, 0.4], height: 0.7, texture: stuff.jpg}
rooms:
  - name: tiny
    polygon: [[0, 0], [2.5, 0], [2.5, 2], [0, 2]]
    base_station: [0.4, 1.0, 0]
base:
  start: [0.4, 1.0, 0]
explorer:
  start: [1.5, 1.0, 0]
fields:
  - name: radiation_uSv_h
    units: uSv/h
    background: 0.2
    gradient: [0.04, 0.0]
    sources:
      - {position: [0.9, 0.6], amplitude: 1.5, sigma: 0.45}
      - {position: [1.7, 1.2], amplitude: 0.8, sigma: 0.35}
    sensor: {noise_sigma: 0.03, rate_hz: 2}
