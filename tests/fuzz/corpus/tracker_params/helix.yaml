threshold_half_window: 12
min_contrast: 20
min_width_ratio: 0.5
max_width_ratio: 2.0
max_tilt: 0.1
