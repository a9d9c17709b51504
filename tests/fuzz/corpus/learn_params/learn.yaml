attention: {presmooth_sigma_px: 1.0, max_candidates: 60}
tracking: {patch_half: 7, min_correlation: 0.8}
hyper: {grid_sigma: 4, grid_lambda: 4, max_evals: 40}
min_observations: 6
derotate: true
seed: 3
