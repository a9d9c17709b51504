min_log_likelihood_ratio: 15
matcher: {shortlist: 8, min_correlation: 0.6}
heading_search_deg: 30
guided_matching: true
