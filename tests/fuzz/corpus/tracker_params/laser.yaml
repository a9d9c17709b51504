sigma: 0.01
angle_tolerance_deg: 5
min_points: 6
max_hypotheses: 200
segmenter: {jump_min: 0.08, split_threshold: 0.02, sac_iterations: 200}
